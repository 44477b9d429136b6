// Database: the raw motion database of mocapdb, one memory-mapped file in the
// format of spec/format.md. This header is the facade; the read vocabulary it takes and
// gives is in motion_ref.h (MotionRef), read_request.h (GetRequest, PoseBuffer) and
// motion_view.h (zero-copy views).
//
// Reading: Find() a motion by key (a hash probe in the mapped directory; no
// allocation), then take zero-copy views (Rotations, Translations) or
// materialize any frame range and joint subset into caller-owned buffers
// (Get), which verifies checksums. Reads see the committed state as of Open()
// or the last Refresh()/Commit(); a reader never sees a half-applied commit.
//
// Snapshots (database_snapshot.h, spec/format.md 6.2): every MotionRef, view
// and Sampler holds the committed state it came from, and GetSnapshot() holds
// one explicitly; reads through them see that state, whatever has been
// committed or refreshed since. A state no one holds (neither this Database as
// its current one, nor a snapshot, ref, view or Sampler) is freed at once, and
// its mapping unmapped when no state uses it, so a reader that refreshes every
// frame for hours holds only what it still uses.
//
// Writing: open with read_only = false (one writer per file at a time, across
// processes: a second writer gets Status::Busy). Put, Delete, Relayout and
// PutSection stage changes; Commit() makes all staged changes durable and
// visible at once. A crash at any point leaves the previous committed state or
// the new one. Staged changes not committed when the Database is closed are
// discarded.
//
// Thread safety: all const methods may be called from any number of threads at
// once. Mutating methods (Put, Delete, Relayout, PutSection, Commit, Compact,
// Refresh) must not run concurrently with each other or with the reads of the
// current state on the same object: Find(key), ForEachMotion(fn), Keys, Stats,
// Section(name), GetSnapshot and Check. Reads through a holder (Get, Rotations,
// Translations, Sample, GetSkeleton, Warnings, ReadMotion given a MotionRef;
// Find, ForEachMotion and Section given a DatabaseSnapshot; a Sampler; reading
// a view) read only the state held and MAY run on other threads while one
// thread refreshes or commits; so may copying and dropping holders. A reader
// thread that must not wait for the refreshing one takes its refs through a
// DatabaseSnapshot handed over by that thread. Many processes may read one
// file while one process writes it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/database_snapshot.h"
#include "mocapdb/layout.h"
#include "mocapdb/motion.h"
#include "mocapdb/motion_ref.h"
#include "mocapdb/motion_view.h"
#include "mocapdb/read_request.h"
#include "mocapdb/skeleton.h"
#include "mocapdb/status.h"

namespace mocapdb {

struct SampleOptions;  // sample.h
class Sampler;         // sample.h

// Reading a database by URL (spec/remote.md). Database::Open takes an
// http:// or https:// URL wherever it takes a path, read-only.
struct RemoteOptions {
  // Bytes of fetched 16 KiB blocks kept; beyond it the oldest fetched are
  // dropped (and fetched again when touched).
  uint64_t cache_bytes = uint64_t{256} << 20;
  // Attempts after the first for a connection error, timeout, 5xx answer or
  // short body, waiting 50 ms, 100 ms, 200 ms ... between them.
  uint32_t retries = 4;
  // The most one batch of requests (its retries included) may take.
  uint32_t deadline_ms = 30'000;
  // The most connecting may take.
  uint32_t connect_timeout_ms = 5'000;
};

struct OpenOptions {
  bool read_only = true;
  bool create_if_missing = false;  // only with read_only = false
  RemoteOptions remote = {};       // for a URL
};

// What reading by URL has cost so far (all zero for a local file).
struct RemoteReadStats {
  uint64_t requests = 0;     // HTTP requests sent, retries included
  uint64_t bytes = 0;        // body bytes received
  uint64_t round_trips = 0;  // batches waited on (a batch's requests go together)
  uint64_t retries = 0;      // requests sent again after a transient failure
};

struct DatabaseStats {
  uint64_t motion_count = 0;          // entries in the committed state, damaged ones included
  uint64_t damaged_motion_count = 0;  // entries that fail their checks (not in Keys())
  uint64_t skeleton_count = 0;
  uint64_t fragment_count = 0;
  uint64_t file_bytes = 0;
  uint64_t live_bytes = 0;  // bytes the committed state references; the rest is reclaimable
  uint64_t generation = 0;  // commit counter
};

class Database {
 public:
  // Opens (or with create_if_missing creates) the database at `path`. An open
  // reads the superblocks and the skeleton and section tables, and nothing in
  // proportion to the number of motions: a Find reads the one directory page
  // and the one entry page it probes (a few pages when cold, at any size).
  // Each entry's checksum is verified the first time it is found.
  static Result<std::unique_ptr<Database>> Open(const std::string& path,
                                                const OpenOptions& options = {});
  // A writer refuses (Corruption) a file whose newer superblock is damaged:
  // writing would cut that commit off for good. RepairSuperblocks is the
  // explicit way on: it takes the write lock and, if a superblock slot is
  // damaged or names a state the file cannot back, gives that commit up by
  // writing the intact state, one generation on, over it (spec/format.md
  // 6.1). Appends one line per repaired slot (what was lost) to *repaired;
  // Ok with nothing appended when both slots were sound.
  static Status RepairSuperblocks(const std::string& path, std::vector<std::string>* repaired);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  const std::string& path() const;
  bool read_only() const;

  // --- Reading --------------------------------------------------------------

  // The current committed state, held until the returned handle (and every
  // copy) goes; Refresh, Commit and Compact do not change what it reads.
  DatabaseSnapshot GetSnapshot() const;

  // The motion stored under `key`, or NotFound.
  Result<MotionRef> Find(std::string_view key) const;
  // The same in the state `snapshot` holds (InvalidArgument if it holds none).
  Result<MotionRef> Find(std::string_view key, const DatabaseSnapshot& snapshot) const;
  // Calls `fn` for every motion whose entry is sound, in directory order (not
  // sorted). Damage is never absence: if any entry is damaged, returns
  // Corruption saying how many were skipped and naming the first. The ref
  // passed to `fn` may be copied to keep it.
  Status ForEachMotion(const std::function<void(const MotionRef&)>& fn) const;
  Status ForEachMotion(const std::function<void(const MotionRef&)>& fn,
                       const DatabaseSnapshot& snapshot) const;
  // The keys of the sound entries, sorted (Stats().damaged_motion_count says
  // how many damaged ones there are besides).
  std::vector<std::string> Keys() const;
  DatabaseStats Stats() const;
  // The requests, bytes and round trips reading by URL has made since Open
  // (its Refreshes included; all zero for a local file).
  RemoteReadStats RemoteStats() const;
  // Empty when the state read is the newest the file holds. Otherwise this
  // read-only Database shows an older state than the file may hold (a
  // rollback): one line per superblock slot that held, or may have held, a
  // newer commit and was rejected as damaged, naming its offset and the
  // generation lost (spec/format.md 6.1). A reader reports this as damage.
  std::vector<std::string> RejectedNewerState() const;

  // The skeleton of a stored motion, decoded once per distinct skeleton and cached.
  Result<std::shared_ptr<const Skeleton>> GetSkeleton(const MotionRef& motion) const;

  // Zero-copy view of one joint's rotations over `frames`; see motion_view.h.
  // NotSupported for a compressed motion; InvalidArgument for a bad joint or range.
  Result<RotationView> Rotations(const MotionRef& motion, uint32_t joint, FrameRange frames) const;
  // Zero-copy view of one translated joint's positions (slot as in
  // Skeleton::translated_joints; slot 0 is the root when it has position channels).
  Result<PositionView> Translations(const MotionRef& motion, uint32_t slot,
                                    FrameRange frames) const;

  // Materializes frames and joints into `out`, touching only the fragments that
  // hold them. With verify_checksums, every fragment region read is checked
  // first: damage is Status::Corruption, never numbers (on any error the
  // buffers are overwritten with NaN). Each non-empty span must have exactly
  // the size given in PoseBuffer.
  Status Get(const MotionRef& motion, const GetRequest& request, const PoseBuffer& out) const;

  // The warnings stored with a motion by Put, in order; empty if none. Verifies
  // the motion's header checksum (Corruption on damage).
  Result<std::vector<std::string>> Warnings(const MotionRef& motion) const;

  // The bound and measured error of a lossy motion (spec/format.md 3.4.2);
  // nullopt for a motion that is not lossy. Verifies the motion's header
  // checksum (Corruption on damage).
  Result<std::optional<LossyErrorInfo>> LossyError(const MotionRef& motion) const;

  // The pose at time t seconds (between frames, before 0, past the end, looped:
  // see sample.h, which declares SampleOptions) into `out`, sized for one
  // frame. Uncompressed: straight from the map, no allocation, no lock, no
  // checksum (like a view). Compressed: the one or two frames are decoded
  // through Get (verified) on every call; a Sampler caches decoded blocks.
  Status Sample(const MotionRef& motion, double t, const SampleOptions& options,
                const PoseBuffer& out) const;

  // Convenience: the frames of a motion as a Motion (allocates). A range
  // whose decoded size passes kMaxReadMotionBytes is refused with
  // InvalidArgument before anything is allocated (a file may declare 2^32 - 1
  // frames in a few bytes); read such a motion in ranges, or with Get.
  Result<Motion> ReadMotion(const MotionRef& motion, FrameRange frames) const;

  // A named section (such as the phase index, see query/), 64-byte aligned in
  // the map; NotFound if absent. Its bytes are verified against their checksum
  // when first asked for. The span is valid while its state is held: without
  // a snapshot, until this Database's next Refresh, Commit or Compact (or its
  // close); with one, while that snapshot is held.
  Result<std::span<const std::byte>> Section(std::string_view name) const;
  Result<std::span<const std::byte>> Section(std::string_view name,
                                             const DatabaseSnapshot& snapshot) const;

  // The same without hashing the bytes now, for a section that checks the parts
  // it uses itself (the stored pose index: spec/features.md section 7) and is
  // too large to hash on every open. Check() and Section() still verify it.
  Result<std::span<const std::byte>> SectionUnverified(std::string_view name,
                                                       const DatabaseSnapshot& snapshot) const;

  // A checksum of a motion's content as stored: its entry (but where its
  // extent lies), its header region's checksum and its chunk checksums or
  // fragment table (spec/format.md 3.3-3.7). It reads 8 bytes per chunk
  // stripe, none of the data. Equal for the same stored bytes wherever they lie
  // (Compact keeps it); any Put of the key, and Relayout, change it.
  Result<uint64_t> StoredContentChecksum(const MotionRef& motion) const;

  // The commit generation of the state `snapshot` holds (spec/format.md 3.1):
  // each Commit and Compact raises it.
  Result<uint64_t> Generation(const DatabaseSnapshot& snapshot) const;
  // True when a Put, Delete or Relayout is staged and not yet committed.
  bool HasStagedMotionChanges() const;

  // Verifies every checksum of the committed state; returns the first problem
  // and appends every problem found to *problems (if not null).
  Status Check(std::vector<std::string>* problems = nullptr) const;

  // Moves this reader to the latest committed state (remapping if the file grew
  // or was compacted). Views, MotionRefs and snapshots taken before stay valid
  // and keep reading their state; the state left, if no one holds it, is freed
  // now (with its mapping, when no other state uses it).
  Status Refresh();

  // --- Writing (read_only = false) ------------------------------------------

  // Stages `motion` under `key`. An existing key is refused with
  // InvalidArgument unless replace is true. `warnings` (the BVH reader's, say)
  // are kept with the motion: at most 64 of at most 1024 bytes each, the rest
  // counted in a last one (spec/format.md 3.4.1).
  Status Put(std::string_view key, const Motion& motion, const Layout& layout, bool replace = false,
             std::span<const std::string> warnings = {});
  Status Delete(std::string_view key);
  // Rewrites a stored motion in another layout; readers keep seeing the old
  // one until Commit. The key must have no staged change (InvalidArgument).
  // Relayout to the motion's current layout changes nothing.
  Status Relayout(std::string_view key, const Layout& layout);
  // Stages a named section's new contents (replacing the old).
  Status PutSection(std::string_view name, std::span<const std::byte> bytes);
  Status DeleteSection(std::string_view name);
  // Makes every staged change durable and visible, atomically.
  Status Commit();
  // Rewrites the file with only the live data and atomically replaces it;
  // readers with the old file keep reading it until they Refresh. Commits
  // staged changes first. Fails with Corruption (changing nothing) if a live
  // motion is damaged: Delete it first.
  Status Compact();

 private:
  friend class Sampler;
  struct Impl;
  explicit Database(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mocapdb
