#include "interchange/npz_writer.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "interchange/zip_writer.h"
#include "mocapdb/kinematics.h"

namespace mocapdb::interchange {
namespace {

static_assert(std::endian::native == std::endian::little, "npy arrays are written as '<'");

template <typename T>
std::string_view BytesOf(const std::vector<T>& values) {
  return {reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T)};
}

// The code points of UTF-8 text; a byte that does not start a valid sequence is U+FFFD.
std::u32string CodePoints(std::string_view text) {
  std::u32string out;
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const int length = c < 0x80         ? 1
                       : (c >> 5) == 6  ? 2
                       : (c >> 4) == 14 ? 3
                       : (c >> 3) == 30 ? 4
                                        : 0;
    char32_t code = length == 1 ? c : length == 2 ? c & 0x1F : length == 3 ? c & 0x0F : c & 0x07;
    bool valid = length > 0 && i + length <= text.size();
    for (int k = 1; valid && k < length; ++k) {
      const unsigned char next = static_cast<unsigned char>(text[i + k]);
      valid = (next >> 6) == 2;
      code = (code << 6) | (next & 0x3F);
    }
    static constexpr char32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
    valid =
        valid && code >= kSmallest[length] && code <= 0x10FFFF && (code < 0xD800 || code > 0xDFFF);
    out.push_back(valid ? code : U'\uFFFD');
    i += valid ? length : 1;
  }
  return out;
}

std::vector<float> ScaledFloats(const Vec3* values, size_t count, double scale) {
  std::vector<float> out;
  out.reserve(count * 3);
  for (size_t i = 0; i < count; ++i) {
    out.insert(out.end(),
               {static_cast<float>(values[i].x * scale), static_cast<float>(values[i].y * scale),
                static_cast<float>(values[i].z * scale)});
  }
  return out;
}

}  // namespace

std::string NpyArray(std::string_view descr, const std::vector<size_t>& shape,
                     std::string_view data) {
  std::string dims;  // Python's tuple syntax: "", "3,", "3, 4"
  for (size_t i = 0; i < shape.size(); ++i) dims += (i ? ", " : "") + std::to_string(shape[i]);
  if (shape.size() == 1) dims += ",";
  std::string header =
      "{'descr': '" + std::string(descr) + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  // Magic (6) + version (2) + length (2) + header, padded with spaces and a
  // final newline to a multiple of 64 (numpy's alignment for version 1.0).
  const size_t total = (10 + header.size() + 1 + 63) / 64 * 64;
  header.resize(total - 10 - 1, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xFF);
  out += static_cast<char>(header.size() >> 8);
  out += header;
  out.append(data);
  return out;
}

Result<std::string> EncodeNpz(const Motion& motion, const MotionFileOptions& options,
                              const AppliedUnit& unit) {
  const Skeleton& skeleton = *motion.skeleton;
  const size_t frames = motion.frame_count, joints = skeleton.joint_count();
  const size_t translated = motion.translated_count();
  ZipWriter zip;
  zip.Add("rotations.npy", NpyArray("<f4", {frames, joints, 4}, BytesOf(motion.rotations)));
  std::vector<Vec3> root(frames);
  for (uint32_t f = 0; f < frames; ++f) root[f] = motion.RootPosition(f);
  zip.Add("root_positions.npy",
          NpyArray("<f4", {frames, 3}, BytesOf(ScaledFloats(root.data(), frames, unit.scale))));
  zip.Add(
      "translations.npy",
      NpyArray("<f4", {frames, translated, 3},
               BytesOf(ScaledFloats(motion.translations.data(), frames * translated, unit.scale))));
  std::vector<int32_t> slots(skeleton.translated_joints().begin(),
                             skeleton.translated_joints().end());
  zip.Add("translated_joints.npy", NpyArray("<i4", {translated}, BytesOf(slots)));
  std::vector<Vec3> offsets;
  std::vector<int32_t> parents;
  std::vector<std::u32string> names;
  size_t width = 1;
  for (const Joint& joint : skeleton.joints()) {
    offsets.push_back(joint.offset);
    parents.push_back(joint.parent);
    names.push_back(CodePoints(joint.name));
    width = std::max(width, names.back().size());
  }
  zip.Add("offsets.npy",
          NpyArray("<f4", {joints, 3}, BytesOf(ScaledFloats(offsets.data(), joints, unit.scale))));
  zip.Add("parents.npy", NpyArray("<i4", {joints}, BytesOf(parents)));
  std::vector<char32_t> name_data(joints * width, U'\0');
  for (size_t j = 0; j < joints; ++j) {
    std::copy(names[j].begin(), names[j].end(), name_data.begin() + j * width);
  }
  zip.Add("names.npy", NpyArray("<U" + std::to_string(width), {joints}, BytesOf(name_data)));
  const std::vector<double> frame_time = {motion.frame_time};
  zip.Add("frame_time.npy", NpyArray("<f8", {}, BytesOf(frame_time)));
  const std::vector<double> metres = {unit.metres_per_unit};
  zip.Add("metres_per_unit.npy", NpyArray("<f8", {}, BytesOf(metres)));
  if (options.positions) {
    std::vector<Vec3> positions(frames * joints);
    MOCAPDB_RETURN_IF_ERROR(
        ComputeWorldPoses(motion, {{0, static_cast<uint32_t>(frames)}, {}}, {positions, {}}));
    zip.Add("positions.npy",
            NpyArray("<f4", {frames, joints, 3},
                     BytesOf(ScaledFloats(positions.data(), positions.size(), unit.scale))));
  }
  return zip.Finish();
}

}  // namespace mocapdb::interchange
