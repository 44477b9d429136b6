// What a stored motion keeps of its BVH file, measured on the shared files
// (the claim of README, spec/format.md 5.1 and `mocapdb import --help`):
// rotations within 1e-5 rad of the file's Euler angles, positions exactly the
// float32 nearest to the file's decimal text, and export then import gives
// the same float32 positions back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "mocapdb/bvh_reader.h"
#include "mocapdb/bvh_writer.h"
#include "mocapdb/database.h"
#include "motion/euler.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

// The frame values of a BVH text as doubles, by strtod after "Frame Time:",
// nothing shared with the reader's number parser.
std::vector<double> FrameValues(const std::string& text) {
  std::vector<double> values;
  size_t at = text.find("Frame Time:");
  if (at == std::string::npos) return values;
  at = text.find('\n', at);
  const char* p = text.c_str() + (at == std::string::npos ? text.size() : at);
  const char* end = text.c_str() + text.size();
  while (p < end) {
    char* next = nullptr;
    const double value = std::strtod(p, &next);
    if (next == p) {
      ++p;
      continue;
    }
    values.push_back(value);
    p = next;
  }
  return values;
}

// The angle between two rotations, robust near 0: 2 atan2(|vec(r)|, |w(r)|), r = a conj(b).
double AngleBetween(const Quat& a, const QuatD& b) {
  const double w = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  const double x = -a.w * b.x + a.x * b.w - a.y * b.z + a.z * b.y;
  const double y = -a.w * b.y + a.x * b.z + a.y * b.w - a.z * b.x;
  const double z = -a.w * b.z - a.x * b.y + a.y * b.x + a.z * b.w;
  return 2.0 * std::atan2(std::sqrt(x * x + y * y + z * z), std::fabs(w));
}

struct Precision {
  double max_rotation_error = 0;     // rad, stored vs the file's Euler angles in double
  double max_exported_rotation = 0;  // rad, stored, exported and read again vs the file
  uint64_t positions = 0;
  uint64_t positions_not_float32 = 0;  // stored != float32 nearest the file's text
  uint64_t positions_changed_by_export = 0;
  uint64_t positions_differing_from_text = 0;  // the float32 is not the decimal (as rewrite shows)
  double max_position_difference = 0;          // |float32 - decimal|, in the file's units
};

void Measure(const Motion& file_motion, const std::vector<double>& values, const Motion& stored,
             const Motion& exported, Precision* p) {
  const Skeleton& skeleton = *file_motion.skeleton;
  const size_t per_frame = skeleton.channel_count();
  ASSERT_EQ(values.size(), per_frame * file_motion.frame_count);
  for (uint32_t f = 0; f < file_motion.frame_count; ++f) {
    const double* line = values.data() + size_t{f} * per_frame;
    size_t column = 0;
    for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
      const Joint& joint = skeleton.joint(j);
      const RotationOrder order = RotationOrder::Of(joint.channels);
      double degrees[3] = {0, 0, 0};
      int r = 0;
      for (const Channel channel : joint.channels) {
        const double value = line[column++];
        if (IsRotation(channel)) {
          degrees[r++] = value;
          continue;
        }
        const int axis = AxisOf(channel);
        const float kept = (&stored.translation(f, joint.translation_slot).x)[axis];
        const float again = (&exported.translation(f, joint.translation_slot).x)[axis];
        ++p->positions;
        p->positions_not_float32 += kept != static_cast<float>(value);
        p->positions_changed_by_export += again != kept;
        p->positions_differing_from_text += static_cast<double>(kept) != value;
        p->max_position_difference =
            std::max(p->max_position_difference, std::fabs(static_cast<double>(kept) - value));
      }
      const QuatD exact = EulerToQuatD(order, degrees);
      p->max_rotation_error =
          std::max(p->max_rotation_error, AngleBetween(stored.rotation(f, j), exact));
      p->max_exported_rotation =
          std::max(p->max_exported_rotation, AngleBetween(exported.rotation(f, j), exact));
    }
  }
}

TEST(Precision, SharedFilesKeepRotationsWithin1e5RadAndPositionsAsFloat32) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  auto db =
      Database::Open((dir / "db.mocap").string(), {.read_only = false, .create_if_missing = true});
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  std::vector<std::filesystem::path> paths;
  for (const char* set : {"cmu-hahne", "cmu-iclone"}) {
    for (const auto& path : FilesUnder(data / "bvh" / set, ".bvh")) paths.push_back(path);
  }
  // One commit for all (each commit syncs the disk).
  for (size_t i = 0; i < paths.size(); ++i) {
    auto document = ReadBvh(ReadFileOrDie(paths[i]));
    ASSERT_TRUE(document.ok()) << paths[i] << ": " << document.status().ToString();
    ASSERT_TRUE((*db)->Put(std::to_string(i), document->motion, Layout{}).ok());
  }
  ASSERT_TRUE((*db)->Commit().ok());
  Precision precision;
  size_t files = 0;
  for (const auto& path : paths) {
    {
      const std::string text = ReadFileOrDie(path);
      auto document = ReadBvh(text);
      ASSERT_TRUE(document.ok());
      auto ref = (*db)->Find(std::to_string(files++));
      ASSERT_TRUE(ref.ok());
      auto stored = (*db)->ReadMotion(*ref, FrameRange{0, ref->frame_count()});
      ASSERT_TRUE(stored.ok()) << stored.status().ToString();
      std::string exported_text;
      ASSERT_TRUE(WriteBvh(*stored, FrameRange{0, stored->frame_count}, &exported_text).ok());
      auto exported = ReadBvh(exported_text);
      ASSERT_TRUE(exported.ok()) << exported.status().ToString();
      Measure(document->motion, FrameValues(text), *stored, exported->motion, &precision);
    }
  }
  ASSERT_GT(files, 0u);
  RecordProperty("files", static_cast<int>(files));
  RecordProperty("max_rotation_error_nrad", static_cast<int>(precision.max_rotation_error * 1e9));
  RecordProperty("max_exported_rotation_error_nrad",
                 static_cast<int>(precision.max_exported_rotation * 1e9));
  std::printf(
      "precision over %zu files: rotations stored %.3g rad, exported and read %.3g rad; "
      "%llu of %llu positions are not the decimal text exactly (float32), by up to %.3g\n",
      files, precision.max_rotation_error, precision.max_exported_rotation,
      static_cast<unsigned long long>(precision.positions_differing_from_text),
      static_cast<unsigned long long>(precision.positions), precision.max_position_difference);
  EXPECT_LE(precision.max_rotation_error, 1e-5);
  EXPECT_LE(precision.max_exported_rotation, 1e-5);
  EXPECT_GT(precision.positions, 0u);
  EXPECT_EQ(precision.positions_not_float32, 0u);
  EXPECT_EQ(precision.positions_changed_by_export, 0u);
}

}  // namespace
}  // namespace mocapdb::testing
