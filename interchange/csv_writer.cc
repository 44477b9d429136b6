#include "interchange/csv_writer.h"

#include <charconv>
#include <vector>

#include "mocapdb/kinematics.h"
#include "mocapdb/sample.h"

namespace mocapdb::interchange {
namespace {

// RFC 4180: a field with a comma, a quote, CR or LF is quoted, quotes doubled.
std::string Field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

// Nine significant digits: every float32 reads back as itself.
void Number(double value, std::string* out) {
  char buffer[32];
  auto [end, error] =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 9);
  out->push_back(',');
  out->append(buffer, end);
}

}  // namespace

Result<std::string> EncodeCsv(const Motion& motion, const MotionFileOptions& options,
                              const AppliedUnit& unit) {
  const Skeleton& skeleton = *motion.skeleton;
  const size_t joints = skeleton.joint_count();
  const bool positions = options.csv == CsvContent::kPositions;
  std::string out = "frame,time";
  for (const Joint& joint : skeleton.joints()) {
    for (const char* axis : positions ? std::vector<const char*>{".x", ".y", ".z"}
                                      : std::vector<const char*>{".w", ".x", ".y", ".z"}) {
      out += ',' + Field(joint.name + axis);
    }
  }
  if (!positions) {
    for (uint32_t j : skeleton.translated_joints()) {
      for (const char* axis : {".tx", ".ty", ".tz"})
        out += ',' + Field(skeleton.joint(j).name + axis);
    }
  }
  out += '\n';
  std::vector<Vec3> world(positions ? size_t{motion.frame_count} * joints : 0);
  if (positions) {
    MOCAPDB_RETURN_IF_ERROR(ComputeWorldPoses(motion, {{0, motion.frame_count}, {}}, {world, {}}));
  }
  for (uint32_t f = 0; f < motion.frame_count; ++f) {
    out += std::to_string(f);
    Number(f * NominalFrameTime(motion.frame_time), &out);
    if (positions) {
      for (size_t j = 0; j < joints; ++j) {
        const Vec3& p = world[size_t{f} * joints + j];
        for (float c : {p.x, p.y, p.z}) Number(static_cast<float>(c * unit.scale), &out);
      }
    } else {
      for (size_t j = 0; j < joints; ++j) {
        const Quat& q = motion.rotation(f, static_cast<uint32_t>(j));
        for (float c : {q.w, q.x, q.y, q.z}) Number(c, &out);
      }
      for (size_t s = 0; s < motion.translated_count(); ++s) {
        const Vec3& t = motion.translation(f, static_cast<uint32_t>(s));
        for (float c : {t.x, t.y, t.z}) Number(static_cast<float>(c * unit.scale), &out);
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace mocapdb::interchange
