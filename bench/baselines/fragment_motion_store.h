// FragmentMotionStore: a MotionStore that keeps the paper's fragments (see
// paper_fragments.h) in any FragmentStore. A get fetches the entry under the
// key (header and bind pose; for FullAccess the whole motion), then exactly the
// fragments holding the requested frames and joints, and deserializes them into
// the caller's PoseBuffer.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bench/baselines/fragment_store.h"
#include "bench/baselines/motion_store.h"
#include "bench/baselines/paper_fragments.h"

namespace mocapdb::bench {

class FragmentMotionStore : public MotionStore {
 public:
  explicit FragmentMotionStore(std::unique_ptr<FragmentStore> store) : store_(std::move(store)) {}

  Status Put(std::string_view key, const Motion& motion, const Layout& layout) override;
  Status Commit() override { return store_->Sync(); }
  Status Reopen() override { return store_->Reopen(); }
  Status Get(std::string_view key, const GetRequest& request, const PoseBuffer& out) override;
  std::vector<std::string> Files() const override { return store_->Files(); }
  StoreSettings Settings() const override { return store_->Settings(); }

  // The key-value store underneath, for benchmarks of the engine alone.
  FragmentStore& fragments() { return *store_; }

 private:
  // Fetches fragment (joint_slot, block) and decodes it.
  Status DecodeFrom(std::string_view key, const FragmentHeader& header, uint32_t joint_slot,
                    uint32_t block, const GetRequest& request, std::span<const uint32_t> joints,
                    const PoseBuffer& out);

  std::unique_ptr<FragmentStore> store_;
  // Reused across calls so a get allocates nothing once warmed up.
  std::vector<std::byte> encode_buffer_;
  std::vector<std::byte> scratch_;
  std::string fragment_key_;
  std::vector<uint32_t> all_joints_;
  std::vector<uint8_t> joint_wanted_;
};

}  // namespace mocapdb::bench
