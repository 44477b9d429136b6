// How `mocapdb shard` places keys (spec/catalog.md section 6): the documented
// FNV-1a hash, and key prefixes dealt out whole, in order.
#include "mocapdb/shard_writer.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mocapdb {
namespace {

TEST(ShardKeyHash, IsFnv1a64) {
  // The published FNV-1a test vectors: the hash is a file-format promise.
  EXPECT_EQ(ShardKeyHash(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(ShardKeyHash("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(ShardKeyHash("foobar"), 0x85944171f73967e8ull);
}

TEST(AssignShards, HashIsTheKeysHashModuloTheCount) {
  const std::vector<std::string> keys = {"006_01", "006_02", "131_01", "a"};
  const std::vector<uint32_t> shards = AssignShards(keys, {.count = 4, .by = ShardBy::kHash});
  for (size_t i = 0; i < keys.size(); ++i) EXPECT_EQ(shards[i], ShardKeyHash(keys[i]) % 4);
}

TEST(AssignShards, KeyPrefixKeepsAPrefixWholeAndDealsPrefixesInOrder) {
  // "006" < "0060_1" < "006_01": one prefix's keys need not be adjacent.
  const std::vector<std::string> keys = {"006",   "0060_1", "006_01", "006_02",
                                         "02_01", "131_01", "131_02", "131_03"};
  const std::vector<uint32_t> shards = AssignShards(keys, {.count = 3, .by = ShardBy::kKeyPrefix});
  // Prefixes in order: 006 (3 keys), 0060 (1), 02 (1), 131 (3), of 8 keys; each goes where
  // its middle key falls: 1.5, 3.5, 4.5 and 6.5 of 8 are shards 0, 1, 1 and 2 of 3.
  EXPECT_EQ(shards, (std::vector<uint32_t>{0, 1, 0, 0, 1, 2, 2, 2}));
}

TEST(AssignShards, KeyPrefixLeavesShardsEmptyWhenPrefixesAreFewer) {
  const std::vector<uint32_t> shards =
      AssignShards({"a_1", "a_2", "b_1"}, {.count = 4, .by = ShardBy::kKeyPrefix});
  EXPECT_EQ(shards, (std::vector<uint32_t>{1, 1, 3}));
}

TEST(ParseShardBy, NamesWhatItExpects) {
  EXPECT_EQ(*ParseShardBy("hash"), ShardBy::kHash);
  EXPECT_EQ(*ParseShardBy("key-prefix"), ShardBy::kKeyPrefix);
  EXPECT_EQ(ParseShardBy("range").status().message(),
            "--by: expected hash or key-prefix, got 'range'");
}

}  // namespace
}  // namespace mocapdb
