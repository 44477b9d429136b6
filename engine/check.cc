// Database::Check: verifies every checksum and cross-reference of the
// committed state (spec/format.md section 4.4), reporting every problem.
#include <set>

#include "engine/database_impl.h"
#include "engine/motion_verify.h"
#include "mocapdb/database.h"

namespace mocapdb {

Status Database::Check(std::vector<std::string>* problems) const {
  const internal::Snapshot& snapshot = *impl_->current();
  Status first;
  auto note = [&](const Status& status) {
    if (status.ok()) return;
    if (first.ok()) first = status;
    if (problems != nullptr) problems->push_back(std::string(status.message()));
  };
  // A slot that held something and was not used is damage, whether or not a
  // newer commit went with it (each note says which).
  for (const std::string& reason : snapshot.superblock_notes()) note(Status::Corruption(reason));
  std::vector<std::string> directory_problems;
  Status directory = snapshot.CheckDirectory(&directory_problems);
  for (const std::string& problem : directory_problems) note(Status::Corruption(problem));

  std::set<uint32_t> checked_skeletons;
  for (uint64_t i = 0; i < snapshot.motion_count(); ++i) {
    auto index = static_cast<uint32_t>(i);
    auto access = snapshot.Access(index, /*verify_checksum=*/true);
    if (!access.ok()) {
      note(access.status());
      continue;
    }
    auto found = snapshot.Find(access->key);
    if (!found.ok()) {
      note(found.status().WithContext("motion '" + std::string(access->key) +
                                      "' is not reachable through the directory"));
    } else if (found->entry_index != index) {
      note(Status::Corruption(impl_->path + ": motion '" + std::string(access->key) +
                              "' is stored twice (entries " + std::to_string(found->entry_index) +
                              " and " + std::to_string(index) + ")"));
    }
    if (checked_skeletons.insert(access->entry.skeleton_id).second) {
      note(snapshot.GetSkeleton(access->entry.skeleton_id).status());
    }
    std::vector<std::string> data_problems;
    internal::VerifyMotionData(*access, &data_problems);
    for (const std::string& problem : data_problems) note(Status::Corruption(problem));
  }
  for (uint32_t id = 0; id < snapshot.skeletons().size(); ++id) {
    if (checked_skeletons.insert(id).second) note(snapshot.GetSkeleton(id).status());
  }
  for (size_t i = 0; i < snapshot.sections().size(); ++i) note(snapshot.VerifySection(i));
  return first;
}

}  // namespace mocapdb
