// The lossy encoding's numbers (issue 27; spec/format.md 5.3), one run each,
// printed as the tables of bench/REPORT.md "Lossy encoding":
//   1. size and error on the shared CMU files (the classic 31-joint rig at
//      120 fps, unit cmu; the 99-joint Character Creator rig of subject 6 at
//      60 fps, centimetres) and on the same resampled to 24 fps (slerp, as
//      Sampler interpolates): bits per joint-sample (every stored byte of the
//      motion: header, tables, fragments), ratio to ACL's raw (10 float32 per
//      joint-sample) and to mocapdb's float32 raw (16 B per rotation, 12 per
//      translation), max and p99 error, encode speed (MB/s of ACL raw, CPU).
//   2. Sampler::Sample of the classic rig lossy against uncompressed, forward,
//      backward and random t, interpolated (CPU ns per call).
//   3. Whole-motion cold Get, lossy 0.01 cm against bdb-btree-64k and
//      uncompressed mocapdb, median of 5 (page cache dropped before each).
// Usage: lossy_bench [DATA_DIR] [SCRATCH_DIR on a real disk]
#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "bench/baselines/engines.h"
#include "bench/baselines/page_cache.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/database.h"
#include "mocapdb/sample.h"

namespace mocapdb::bench {
namespace {

double CpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}
double WallSeconds() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

template <typename T>
T OrDie(Result<T> result, const char* what) {
  if (!result.ok()) {
    std::fprintf(stderr, "lossy_bench: %s: %s\n", what, result.status().ToString().c_str());
    std::exit(1);
  }
  return std::move(*result);
}
void OrDie(const Status& status, const char* what) {
  if (!status.ok()) {
    std::fprintf(stderr, "lossy_bench: %s: %s\n", what, status.ToString().c_str());
    std::exit(1);
  }
}

std::string KeyOf(size_t i) {
  std::string key = "m";
  key += std::to_string(i);
  return key;
}

struct RigSet {
  std::string name;
  std::vector<Motion> motions;
  double metres_per_unit = 0.0;
};

std::vector<Motion> ReadAll(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".bvh") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Motion> motions;
  for (const auto& file : files)
    motions.push_back(OrDie(ReadBvhFile(file.string()), "read").motion);
  return motions;
}

// The motion at `fps` by Sampler's interpolation (slerp, lerp).
Motion Resampled(const Motion& motion, double fps, const std::filesystem::path& scratch) {
  std::filesystem::remove(scratch);
  auto db = OrDie(Database::Open(scratch.string(), {.read_only = false, .create_if_missing = true}),
                  "open");
  OrDie(db->Put("m", motion, Layout{}), "put");
  OrDie(db->Commit(), "commit");
  MotionRef ref = OrDie(db->Find("m"), "find");
  Sampler sampler = OrDie(Sampler::Create(*db, ref), "sampler");
  Motion out;
  out.skeleton = motion.skeleton;
  out.frame_time = 1.0 / fps;
  const double duration = (motion.frame_count - 1) * motion.frame_time;
  out.frame_count = static_cast<uint32_t>(duration * fps) + 1;
  out.rotations.resize(size_t{out.frame_count} * motion.joint_count());
  out.translations.resize(size_t{out.frame_count} * motion.translated_count());
  for (uint32_t f = 0; f < out.frame_count; ++f) {
    PoseBuffer pose;
    pose.rotations =
        std::span<Quat>(out.rotations).subspan(f * motion.joint_count(), motion.joint_count());
    pose.translations = std::span<Vec3>(out.translations)
                            .subspan(f * motion.translated_count(), motion.translated_count());
    OrDie(sampler.Sample(f / fps, SampleOptions{}, pose), "sample");
  }
  return out;
}

void SizeAndErrorRow(const std::string& name, const std::vector<Motion>& motions,
                     double metres_per_unit, const std::string& compression,
                     const std::filesystem::path& scratch) {
  std::filesystem::remove(scratch);
  auto db = OrDie(Database::Open(scratch.string(), {.read_only = false, .create_if_missing = true}),
                  "open");
  Layout layout;
  layout.lossy.skeleton_metres_per_unit = metres_per_unit;
  OrDie(ParseCompression(compression, &layout), "layout");
  uint64_t samples = 0, acl_raw = 0, float_raw = 0, stored = 0;
  double cpu = 0.0, max_error = 0.0, p99_worst = 0.0, p99_weighted = 0.0;
  for (size_t i = 0; i < motions.size(); ++i) {
    const Motion& motion = motions[i];
    const uint64_t before = db->Stats().live_bytes;
    const double start = CpuSeconds();
    OrDie(db->Put(KeyOf(i), motion, layout), "put");
    OrDie(db->Commit(), "commit");
    cpu += CpuSeconds() - start;
    stored += db->Stats().live_bytes - before;
    const uint64_t n = uint64_t{motion.frame_count} * motion.joint_count();
    samples += n;
    acl_raw += n * 40;
    float_raw += n * 16 + uint64_t{motion.frame_count} * motion.translated_count() * 12;
    auto info = OrDie(db->LossyError(OrDie(db->Find(KeyOf(i)), "find")), "info");
    if (info) {
      max_error = std::max(max_error, info->max_error);
      p99_worst = std::max(p99_worst, info->p99_error);
      p99_weighted += info->p99_error * n;
    }
  }
  const double cm = metres_per_unit * 100;
  std::printf("| %s | %s | %llu | %.2f | %.2f:1 | %.2f:1 | %.4f | %.4f (%.4f) | %.1f |\n",
              name.c_str(), compression.c_str(), static_cast<unsigned long long>(samples),
              8.0 * stored / samples, double(acl_raw) / stored, double(float_raw) / stored,
              max_error * cm, p99_weighted / samples * cm, p99_worst * cm, acl_raw / 1e6 / cpu);
  std::fflush(stdout);
}

void SampleRows(const Motion& motion, const std::filesystem::path& scratch) {
  std::filesystem::remove(scratch);
  auto db = OrDie(Database::Open(scratch.string(), {.read_only = false, .create_if_missing = true}),
                  "open");
  Layout lossy;
  lossy.lossy.skeleton_metres_per_unit = 0.0254 / 0.45;
  OrDie(ParseCompression("lossy:0.01cm", &lossy), "layout");
  OrDie(db->Put("plain", motion, Layout{}), "put");
  OrDie(db->Put("lossy", motion, lossy), "put");
  OrDie(db->Commit(), "commit");
  const double duration = (motion.frame_count - 1) * motion.frame_time;
  std::vector<double> forward, backward, random;
  for (uint32_t i = 0; i < 20000; ++i)
    forward.push_back(std::fmod(i * 0.37 * motion.frame_time, duration));
  for (double t : forward) backward.push_back(duration - t);
  std::mt19937_64 generator(3);
  std::uniform_real_distribution<double> uniform(0, duration);
  for (size_t i = 0; i < forward.size(); ++i) random.push_back(uniform(generator));
  std::vector<Quat> rotations(motion.joint_count());
  Vec3 root;
  PoseBuffer pose{rotations, std::span<Vec3>(&root, 1), {}};
  for (const auto& [order, times] :
       {std::pair{"forward", &forward}, std::pair{"backward", &backward},
        std::pair{"random", &random}}) {
    double ns[2];
    int k = 0;
    for (const char* key : {"plain", "lossy"}) {
      Sampler sampler = OrDie(Sampler::Create(*db, OrDie(db->Find(key), "find")), "sampler");
      double best = 1e30;
      for (int repetition = 0; repetition < 5; ++repetition) {
        const double start = CpuSeconds();
        for (double t : *times) OrDie(sampler.Sample(t, SampleOptions{}, pose), "sample");
        best = std::min(best, (CpuSeconds() - start) / times->size() * 1e9);
      }
      ns[k++] = best;
    }
    std::printf("| %s | %.0f | %.0f | %.2fx |\n", order, ns[0], ns[1], ns[1] / ns[0]);
  }
}

void ColdRows(const Motion& motion, const std::filesystem::path& dir) {
  StoreSizing sizing{uint64_t{motion.frame_count} * motion.joint_count() * 16, 1};
  GetRequest request;
  request.frames = {0, motion.frame_count};
  request.verify_checksums = false;
  std::vector<Quat> rotations(size_t{motion.frame_count} * motion.joint_count());
  std::vector<Vec3> roots(motion.frame_count);
  PoseBuffer out{rotations, roots, {}};
  Layout lossy;
  lossy.lossy.skeleton_metres_per_unit = 0.0254 / 0.45;
  OrDie(ParseCompression("lossy:0.01cm", &lossy), "layout");
  struct Case {
    const char* name;
    const char* store;
    Layout layout;
  } cases[] = {{"mocapdb lossy:0.01cm", "mocapdb", lossy},
               {"mocapdb uncompressed", "mocapdb", Layout{}},
               {"bdb-btree-64k", "bdb-btree-64k", Layout{}}};
  for (const Case& c : cases) {
    const std::filesystem::path sub =
        dir /
        (std::string(c.store) + (c.layout.compression == Compression::kLossy ? "-lossy" : ""));
    std::filesystem::remove_all(sub);
    std::filesystem::create_directories(sub);
    auto store = OrDie(CreateStore(c.store, sub.string(), sizing), "store");
    OrDie(store->Put("m", motion, c.layout), "put");
    OrDie(store->Commit(), "commit");
    std::vector<double> times;
    for (int i = 0; i < 5; ++i) {
      OrDie(store->Reopen(), "reopen");
      OrDie(DropPageCache(store->Files()), "drop");
      const double start = WallSeconds();
      OrDie(store->Get("m", request, out), "get");
      times.push_back(WallSeconds() - start);
    }
    std::sort(times.begin(), times.end());
    double warm = 1e30;
    for (int i = 0; i < 5; ++i) {
      const double start = WallSeconds();
      OrDie(store->Get("m", request, out), "get");
      warm = std::min(warm, WallSeconds() - start);
    }
    // The disk's floor for the whole files: one cold pread of each.
    uint64_t bytes = 0;
    OrDie(store->Reopen(), "reopen");
    OrDie(DropPageCache(store->Files()), "drop");
    const double start = WallSeconds();
    for (const std::string& file : store->Files()) {
      const uint64_t size = std::filesystem::file_size(file);
      std::vector<char> buffer(size);
      const int fd = open(file.c_str(), O_RDONLY);
      if (fd < 0 || pread(fd, buffer.data(), size, 0) != static_cast<ssize_t>(size)) {
        std::fprintf(stderr, "lossy_bench: cannot read %s\n", file.c_str());
        std::exit(1);
      }
      close(fd);
      bytes += size;
    }
    const double floor = WallSeconds() - start;
    std::printf("| %s | %.0f | %.0f | %.0f | %llu |\n", c.name, times[2] * 1e6, warm * 1e6,
                floor * 1e6, static_cast<unsigned long long>(bytes));
  }
}

}  // namespace
}  // namespace mocapdb::bench

int main(int argc, char** argv) {
  using namespace mocapdb;
  using namespace mocapdb::bench;
  const std::filesystem::path data = argc > 1 ? argv[1] : MOCAPDB_SHARED_DATA;
  const std::filesystem::path scratch =
      argc > 2 ? argv[2] : std::filesystem::current_path() / "out/lossy_bench";
  std::filesystem::create_directories(scratch);
  const double cmu = 0.0254 / 0.45;
  std::vector<RigSet> sets = {
      {"classic 31 joints, 120 fps", ReadAll(data / "bvh/cmu-hahne"), cmu},
      {"CC 100 joints (subject 6), 60 fps", ReadAll(data / "bvh/cmu-iclone/006"), 0.01}};
  for (size_t s = 0; s < 2; ++s) {
    RigSet resampled{
        sets[s].name.substr(0, sets[s].name.rfind(',')) + ", 24 fps", {}, sets[s].metres_per_unit};
    for (const Motion& motion : sets[s].motions) {
      resampled.motions.push_back(Resampled(motion, 24, scratch / "resample.mocapdb"));
    }
    sets.push_back(std::move(resampled));
  }
  std::printf(
      "| motions | compression | joint-samples | bits / joint-sample | vs ACL raw (40 B) "
      "| vs float32 raw | max error (cm) | p99 (cm): mean (worst motion) | encode MB/s of "
      "ACL raw (CPU) |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const RigSet& set : sets) {
    for (const char* compression : {"lossy:0.01cm", "lossy:0.05cm", "zstd:19"}) {
      SizeAndErrorRow(set.name, set.motions, set.metres_per_unit, compression,
                      scratch / "size.mocapdb");
    }
  }
  const Motion& classic = *std::max_element(
      sets[0].motions.begin(), sets[0].motions.end(),
      [](const Motion& a, const Motion& b) { return a.frame_count < b.frame_count; });
  std::printf(
      "\n| Sampler order (classic rig, %u frames, 31 joints, interpolated) | uncompressed "
      "ns | lossy:0.01cm ns | ratio |\n|---|---|---|---|\n",
      classic.frame_count);
  SampleRows(classic, scratch / "sample.mocapdb");
  Motion cold = classic;
  if (cold.frame_count > 4000) cold = cold.Slice(FrameRange{0, 4000});
  std::printf(
      "\n| whole-motion Get (%u x %zu) | cold median us | warm us (least) | one cold pread "
      "of the file us | file bytes |\n|---|---|---|---|---|\n",
      cold.frame_count, cold.joint_count());
  Status possible = CheckColdRunsPossible(scratch.string());
  if (possible.ok()) {
    ColdRows(cold, scratch / "cold");
  } else {
    std::printf("| not measured: %s | | | | |\n", std::string(possible.message()).c_str());
  }
  return 0;
}
