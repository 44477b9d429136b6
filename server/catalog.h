// Catalog: what the server reads, a database opened read-only and its phase
// index, following the file as other processes commit to it.
//
// Follow() moves to the latest committed state (Database::Refresh) and reopens
// the phase index (and drops the pose index) when the commit generation changed, so a motion
// imported or annotated by another process is served from the next request on.
//
// Thread safety: none; the server calls it from its one I/O thread.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/ground_path.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/pose_index.h"
#include "mocapdb/status.h"
#include "presentation/transitions_sidecar.h"

namespace mocapdb::server {

// A synthesized motion shown beside the database (`serve --result`): its BVH
// and its transitions sidecar, read once.
struct SynthesizedResult {
  std::string name;  // the BVH's file name
  Motion motion;
  cli::TransitionsSidecar sidecar;
  std::optional<GroundPath> path;  // the sidecar's path (path mode)
  PathError path_error;            // of the root to `path`, when there is one
};

class Catalog {
 public:
  static Result<std::unique_ptr<Catalog>> Open(const std::string& path);

  // Refreshes the database and, after a new commit, the phase index. An error
  // (the file replaced by something unreadable) leaves the previous state.
  Status Follow();

  const Database& db() const { return *db_; }
  const PhaseIndex& index() const { return index_; }
  // The pose index of the current state (every motion's stored features),
  // opened on first use and dropped by Follow() after a new commit. NotFound
  // when the database has no features; the error is not remembered.
  Result<const PoseIndex*> Poses();
  uint64_t generation() const { return generation_; }

  // Reads `bvh_path` and its sidecar (spec/http.md, `--result`): InvalidArgument
  // naming the file when either does not parse, they disagree, or a result of
  // that file name is already there.
  Status AddResult(const std::string& bvh_path);
  const std::vector<SynthesizedResult>& results() const { return results_; }
  // The result named `name`, or nullptr.
  const SynthesizedResult* FindResult(std::string_view name) const;

 private:
  Catalog(std::unique_ptr<Database> db, PhaseIndex index, uint64_t generation)
      : db_(std::move(db)), index_(std::move(index)), generation_(generation) {}

  std::unique_ptr<Database> db_;
  PhaseIndex index_;
  std::unique_ptr<PoseIndex> poses_;  // borrows *db_
  uint64_t generation_ = 0;
  std::vector<SynthesizedResult> results_;
};

}  // namespace mocapdb::server
