// Fuzzes opening and reading a database file (spec/format.md section 11: the
// file may be hostile). The input bytes become a file; it is opened read-only
// and every motion is found, its skeleton decoded, every frame read with
// verification (frame-major, joint-major and a sub-range), every view walked,
// the phase index opened and queried, and Check run. Nothing may crash, read
// outside the map, hang or allocate without bound. The numbers must agree
// between the paths that read them. If Check passes, everything must read.
// Then, if a writer may open it, a new motion is put and committed and must
// read back bit for bit. scripts/fuzz seeds real small databases made with
// `mocapdb synth`, `import` and `annotate`.
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"

namespace {

using mocapdb::Database;
using mocapdb::MotionRef;

// Values read per motion: a hostile entry may declare four billion frames of
// constant columns (legal, and 16 bytes in the file), so reads are capped.
constexpr uint64_t kMaxValues = uint64_t{1} << 18;

std::string* path = nullptr;

void RemoveFile() {
  unlink(path->c_str());
  unlink((*path + ".compact").c_str());
}

bool WriteInput(const std::string& file, const uint8_t* data, size_t size) {
  const int fd = open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (fd < 0) return false;
  size_t written = 0;
  while (written < size) {
    const ssize_t n = write(fd, data + written, size - written);
    if (n <= 0) break;
    written += static_cast<size_t>(n);
  }
  return close(fd) == 0 && written == size;
}

bool SameBits(const void* a, const void* b, size_t bytes) { return std::memcmp(a, b, bytes) == 0; }

// Reads frames [0, frames) of every joint both ways and one sub-range; the
// three must agree. Returns false if the first read failed (damage).
bool ReadAndCompare(const Database& db, const MotionRef& ref, uint32_t frames) {
  const uint32_t joints = ref.joint_count();
  std::vector<mocapdb::Quat> frame_major(size_t{frames} * joints);
  std::vector<mocapdb::Quat> joint_major(frame_major.size());
  std::vector<mocapdb::Vec3> roots(frames);
  std::vector<mocapdb::Vec3> translations(size_t{frames} * ref.translated_count());
  mocapdb::GetRequest request;
  request.frames = {0, frames};
  const mocapdb::Status first = db.Get(ref, request, {frame_major, roots, translations});
  if (!first.ok()) {
    if (first.message().empty()) __builtin_trap();
    for (const mocapdb::Quat& q : frame_major) {
      if (!std::isnan(q.w)) __builtin_trap();  // the header promises NaN on error
    }
    return false;
  }
  request.order = mocapdb::PoseOrder::kJointMajor;
  if (!db.Get(ref, request, {joint_major, {}, {}}).ok()) __builtin_trap();
  for (uint32_t f = 0; f < frames; ++f) {
    for (uint32_t j = 0; j < joints; ++j) {
      if (!SameBits(&frame_major[size_t{f} * joints + j], &joint_major[size_t{j} * frames + f],
                    sizeof(mocapdb::Quat))) {
        __builtin_trap();
      }
    }
  }
  if (frames >= 2 && joints >= 1) {
    const uint32_t joint = joints - 1;
    mocapdb::GetRequest part;
    part.frames = {frames / 2, frames};
    part.joints = std::span(&joint, 1);
    std::vector<mocapdb::Quat> some(part.frames.size());
    if (!db.Get(ref, part, {some, {}, {}}).ok()) __builtin_trap();
    for (uint32_t i = 0; i < some.size(); ++i) {
      if (!SameBits(&some[i], &frame_major[size_t{part.frames.begin + i} * joints + joint],
                    sizeof(mocapdb::Quat))) {
        __builtin_trap();
      }
    }
  }
  // Views read the same bytes without verification; for an uncompressed motion
  // they must show what Get returned.
  if (ref.layout().compression == mocapdb::Compression::kNone) {
    for (uint32_t j = 0; j < joints; ++j) {
      auto view = db.Rotations(ref, j, {0, frames});
      if (!view.ok()) __builtin_trap();
      for (uint32_t f = 0; f < view->size(); ++f) {
        if (!SameBits(&(*view)[f], &frame_major[size_t{f} * joints + j], sizeof(mocapdb::Quat))) {
          __builtin_trap();
        }
      }
    }
    for (uint32_t s = 0; s < ref.translated_count(); ++s) {
      auto view = db.Translations(ref, s, {0, frames});
      if (!view.ok()) __builtin_trap();
      for (uint32_t f = 0; f < view->size(); ++f) {
        if (!SameBits(&(*view)[f], &translations[size_t{f} * ref.translated_count() + s],
                      sizeof(mocapdb::Vec3))) {
          __builtin_trap();
        }
      }
    }
  }
  return true;
}

// Views of a motion whose verifying read failed: they need not show the right
// numbers, but must stay inside the map.
void WalkViews(const Database& db, const MotionRef& ref, uint32_t frames) {
  volatile float sink = 0;
  for (uint32_t j = 0; j < ref.joint_count(); ++j) {
    auto view = db.Rotations(ref, j, {0, frames});
    if (!view.ok()) continue;
    for (uint32_t f = 0; f < view->size(); ++f) sink = sink + (*view)[f].w;
  }
  for (uint32_t s = 0; s < ref.translated_count(); ++s) {
    auto view = db.Translations(ref, s, {0, frames});
    if (!view.ok()) continue;
    for (uint32_t f = 0; f < view->size(); ++f) sink = sink + (*view)[f].x;
  }
}

void QueryPhases(const Database& db, bool must_open) {
  auto index = mocapdb::PhaseIndex::Open(db);
  if (!index.ok()) {
    if (must_open) __builtin_trap();
    return;
  }
  for (uint32_t label = 0; label < index->label_count() && label < 8; ++label) {
    const auto channel = index->ChannelName(index->LabelChannel(label));
    auto hits = mocapdb::Evaluate(
        *index, mocapdb::PhaseQuery::Phase(channel, index->LabelValue(label)), 1000);
    if (!hits.ok()) __builtin_trap();
  }
}

// Reads everything; returns whether every read succeeded.
bool ReadEverything(const Database& db) {
  bool all_ok = true;
  const mocapdb::Status walked = db.ForEachMotion([&](const MotionRef& ref) {
    auto found = db.Find(ref.key());
    if (!found.ok() || !found->SameEntry(ref)) {
      all_ok = false;  // a damaged directory slot on the probe path
    }
    if (!db.GetSkeleton(ref).ok()) all_ok = false;
    const uint64_t per_frame = uint64_t{ref.joint_count()} + ref.translated_count() + 1;
    const uint32_t frames =
        static_cast<uint32_t>(std::min<uint64_t>(ref.frame_count(), kMaxValues / per_frame));
    if (!ReadAndCompare(db, ref, frames)) {
      all_ok = false;
      WalkViews(db, ref, frames);
    }
  });
  if (!walked.ok()) all_ok = false;  // damaged entries are counted, not skipped
  (void)db.Keys();
  (void)db.Stats();
  return all_ok;
}

void CheckWriter(const std::string& file) {
  auto writer = Database::Open(file, {.read_only = false});
  if (!writer.ok()) return;
  mocapdb::SkeletonBuilder builder;
  builder.AddJoint("root", -1, {0, 0, 0},
                   {mocapdb::Channel::kXposition, mocapdb::Channel::kYposition,
                    mocapdb::Channel::kZposition, mocapdb::Channel::kZrotation});
  builder.AddJoint("arm", 0, {1, 0, 0}, {mocapdb::Channel::kXrotation});
  auto skeleton = builder.Build();
  if (!skeleton.ok()) __builtin_trap();
  mocapdb::Motion motion;
  motion.skeleton = *skeleton;
  motion.frame_time = 0.01;
  motion.frame_count = 5;
  for (uint32_t f = 0; f < 5; ++f) {
    const float c = std::cos(0.1f * f), s = std::sin(0.1f * f);
    motion.rotations.push_back({c, 0, 0, s});
    motion.rotations.push_back({1, 0, 0, 0});
    motion.translations.push_back({float(f), 1, 2});
  }
  const char* key = "fuzz-written-motion";
  mocapdb::Layout layout{mocapdb::AccessMode::kByJointAndFrame, 2};
  if (!(*writer)->Put(key, motion, layout, /*replace=*/true).ok()) return;
  if (!(*writer)->Commit().ok()) return;
  writer->reset();
  auto reader = Database::Open(file);
  if (!reader.ok()) __builtin_trap();  // a commit that succeeded must open
  auto ref = (*reader)->Find(key);
  if (!ref.ok()) __builtin_trap();
  auto back = (*reader)->ReadMotion(*ref, {0, 5});
  if (!back.ok() || back->rotations.size() != motion.rotations.size() ||
      !SameBits(back->rotations.data(), motion.rotations.data(),
                motion.rotations.size() * sizeof(mocapdb::Quat)) ||
      !SameBits(back->translations.data(), motion.translations.data(),
                motion.translations.size() * sizeof(mocapdb::Vec3))) {
    __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::filesystem::path dir =
      std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
  path =
      new std::string((dir / ("database-fuzz-" + std::to_string(getpid()) + ".mocapdb")).string());
  atexit(RemoveFile);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (!WriteInput(*path, data, size)) abort();
  {
    auto db = Database::Open(*path);
    if (!db.ok()) {
      if (db.status().message().empty()) __builtin_trap();
      return 0;
    }
    const bool read_ok = ReadEverything(**db);
    std::vector<std::string> problems;
    const mocapdb::Status check = (*db)->Check(&problems);
    if (check.ok() != problems.empty()) __builtin_trap();
    if (check.ok() && !read_ok) __builtin_trap();  // Check vouched for the file
    QueryPhases(**db, check.ok());
  }
  CheckWriter(*path);
  return 0;
}
