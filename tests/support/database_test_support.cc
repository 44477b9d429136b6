#include "tests/support/database_test_support.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

namespace mocapdb::testing {

Motion RandomMotion(uint64_t seed, const RandomMotionOptions& options) {
  std::mt19937_64 rng(seed);
  auto below = [&](uint32_t n) { return static_cast<uint32_t>(rng() % n); };
  auto unit = [&] { return std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng); };
  uint32_t joints = options.min_joints + below(options.max_joints - options.min_joints + 1);
  uint32_t frames = options.min_frames + below(options.max_frames - options.min_frames + 1);
  const std::vector<Channel> kRotation = {Channel::kZrotation, Channel::kYrotation,
                                          Channel::kXrotation};
  const std::vector<Channel> kSix = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                                     Channel::kZrotation, Channel::kYrotation, Channel::kXrotation};
  SkeletonBuilder builder;
  // Depth-first declaration order: a joint's parent is on the path from the
  // root to the joint declared before it.
  std::vector<int32_t> path;
  for (uint32_t j = 0; j < joints; ++j) {
    int32_t parent = -1;
    if (j > 0) {
      path.resize(1 + below(static_cast<uint32_t>(path.size())));
      parent = path.back();
    }
    path.push_back(static_cast<int32_t>(j));
    bool translated = j == 0 ? below(4) != 0 : below(5) == 0;
    builder.AddJoint("joint" + std::to_string(j), parent, Vec3{unit(), unit(), unit()},
                     translated ? kSix : kRotation);
  }
  builder.AddEndSite(static_cast<int32_t>(joints - 1), Vec3{0, 1, 0});
  Motion motion;
  motion.skeleton = *builder.Build();
  motion.frame_count = frames;
  motion.frame_time = 1.0 / (30 + below(100));
  size_t translated = motion.translated_count();
  motion.rotations.resize(size_t{frames} * joints);
  motion.translations.resize(size_t{frames} * translated);
  std::bernoulli_distribution constant(options.constant_chance);
  for (uint32_t j = 0; j < joints; ++j) {
    bool fixed = constant(rng);
    Quat value = Canonical(Normalized(Quat{unit(), unit(), unit(), unit()}));
    for (uint32_t f = 0; f < frames; ++f) {
      if (!fixed) value = Canonical(Normalized(Quat{unit(), unit(), unit(), unit()}));
      motion.rotations[size_t{f} * joints + j] = value;
    }
  }
  for (size_t s = 0; s < translated; ++s) {
    bool fixed = constant(rng);
    Vec3 value{unit() * 100, unit() * 100, unit() * 100};
    for (uint32_t f = 0; f < frames; ++f) {
      if (!fixed) value = Vec3{unit() * 100, unit() * 100, unit() * 100};
      motion.translations[size_t{f} * translated + s] = value;
    }
  }
  return motion;
}

std::shared_ptr<const Skeleton> ThreeJointSkeleton() {
  SkeletonBuilder builder;
  builder.AddJoint("Hips", -1, Vec3{0, 0, 0},
                   {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                    Channel::kZrotation, Channel::kYrotation, Channel::kXrotation});
  builder.AddJoint("Spine", 0, Vec3{0, 10, 0},
                   {Channel::kZrotation, Channel::kYrotation, Channel::kXrotation});
  builder.AddJoint("Head", 1, Vec3{0, 8, 0},
                   {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation});
  builder.AddEndSite(2, Vec3{0, 4, 0});
  return *builder.Build();
}

Layout MakeLayout(const std::string& mode, const std::string& compression) {
  Result<Layout> layout = ParseAccessMode(mode);
  EXPECT_TRUE(layout.ok()) << layout.status().ToString();
  EXPECT_TRUE(ParseCompression(compression, &*layout).ok());
  return *layout;
}

std::vector<Layout> AllLayouts() {
  std::vector<Layout> layouts;
  for (const char* mode :
       {"full", "frame:1", "frame:10", "frame:200", "joint", "joint-frame:1", "joint-frame:10"}) {
    layouts.push_back(MakeLayout(mode));
  }
  for (const char* mode : {"full", "frame:10", "joint", "joint-frame:10"}) {
    layouts.push_back(MakeLayout(mode, "zstd:3"));
  }
  return layouts;
}

bool SameBits(const Quat& a, const Quat& b) { return std::memcmp(&a, &b, sizeof(Quat)) == 0; }
bool SameBits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof(Vec3)) == 0; }

void ExpectSameFrames(const Motion& expected, FrameRange range, const Motion& actual) {
  ASSERT_NE(actual.skeleton, nullptr);
  EXPECT_TRUE(*actual.skeleton == *expected.skeleton);
  EXPECT_EQ(actual.frame_time, expected.frame_time);
  ASSERT_EQ(actual.frame_count, range.size());
  ASSERT_EQ(actual.rotations.size(), size_t{range.size()} * expected.joint_count());
  ASSERT_EQ(actual.translations.size(), size_t{range.size()} * expected.translated_count());
  for (uint32_t f = 0; f < range.size(); ++f) {
    for (uint32_t j = 0; j < expected.joint_count(); ++j) {
      ASSERT_TRUE(SameBits(actual.rotation(f, j), expected.rotation(range.begin + f, j)))
          << "frame " << range.begin + f << " joint " << j;
    }
    for (uint32_t s = 0; s < expected.translated_count(); ++s) {
      ASSERT_TRUE(SameBits(actual.translation(f, s), expected.translation(range.begin + f, s)))
          << "frame " << range.begin + f << " slot " << s;
    }
  }
}

std::string NumberedKey(std::string_view prefix, uint64_t i) {
  std::string key(prefix);
  key += std::to_string(i);
  return key;
}

std::unique_ptr<Database> OpenWriter(const std::filesystem::path& path) {
  OpenOptions options;
  options.read_only = false;
  options.create_if_missing = true;
  auto db = Database::Open(path.string(), options);
  EXPECT_TRUE(db.ok()) << db.status().ToString();
  return db.ok() ? std::move(db).value() : nullptr;
}

std::unique_ptr<Database> OpenReader(const std::filesystem::path& path) {
  auto db = Database::Open(path.string());
  EXPECT_TRUE(db.ok()) << db.status().ToString();
  return db.ok() ? std::move(db).value() : nullptr;
}

FileMappings MappingsOfFile(const std::filesystem::path& path) {
  FileMappings found;
  std::ifstream maps("/proc/self/maps");
  std::string line;
  const std::string name = path.string();
  while (std::getline(maps, line)) {
    std::istringstream fields(line);
    std::string range, perms, offset, device;
    uint64_t inode = 0;
    fields >> range >> perms >> offset >> device >> inode;
    std::string mapped;
    std::getline(fields >> std::ws, mapped);
    if (mapped != name && mapped != name + " (deleted)") continue;
    const size_t dash = range.find('-');
    const uint64_t start = std::stoull(range.substr(0, dash), nullptr, 16);
    const uint64_t end = std::stoull(range.substr(dash + 1), nullptr, 16);
    ++found.count;
    found.bytes += end - start;
    found.inodes.push_back(inode);
  }
  return found;
}

}  // namespace mocapdb::testing
