// Which connection gives way when the server is full (server/connection_registry.h),
// without sockets: idle ones first (the oldest), then the oldest one still
// sending its request from the address holding the most, never one being
// answered; a cap per address; keep-alive only below its threshold.
#include "server/connection_registry.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

namespace mocapdb::server {
namespace {

using State = ConnectionRegistry::State;

// Deregisters itself when evicted, as a session closes its socket.
class FakeConnection : public ConnectionRegistry::Connection {
 public:
  explicit FakeConnection(ConnectionRegistry* registry) : registry_(registry) {}
  void Evict() override {
    evicted = true;
    registry_->Remove(this);
  }
  bool evicted = false;

 private:
  ConnectionRegistry* registry_;
};

ServerLimits Limits(size_t total, size_t per_client, size_t keep_alive_below) {
  ServerLimits limits;
  limits.max_connections = total;
  limits.max_connections_per_client = per_client;
  limits.keep_alive_below = keep_alive_below;
  return limits;
}

struct Fixture {
  explicit Fixture(const ServerLimits& limits) : registry(limits) {}
  FakeConnection* Open(const std::string& address, State state) {
    if (!registry.MakeRoom(address)) return nullptr;
    connections.push_back(std::make_unique<FakeConnection>(&registry));
    registry.Add(connections.back().get(), address);
    registry.SetState(connections.back().get(), state);
    return connections.back().get();
  }
  ConnectionRegistry registry;
  std::vector<std::unique_ptr<FakeConnection>> connections;
};

TEST(ConnectionRegistry, AnAddressPastItsCapIsRefusedOthersAreNot) {
  Fixture f(Limits(100, 2, 100));
  EXPECT_NE(f.Open("10.0.0.1", State::kReading), nullptr);
  EXPECT_NE(f.Open("10.0.0.1", State::kReading), nullptr);
  EXPECT_EQ(f.Open("10.0.0.1", State::kReading), nullptr);
  EXPECT_NE(f.Open("10.0.0.2", State::kReading), nullptr);
  EXPECT_EQ(f.registry.CountFrom("10.0.0.1"), 2u);
}

TEST(ConnectionRegistry, AtTheLimitTheOldestIdleConnectionGivesWayFirst) {
  Fixture f(Limits(3, 3, 3));
  FakeConnection* reading = f.Open("10.0.0.1", State::kReading);
  FakeConnection* idle_old = f.Open("10.0.0.2", State::kWaiting);
  FakeConnection* idle_new = f.Open("10.0.0.2", State::kWaiting);
  ASSERT_NE(f.Open("10.0.0.3", State::kReading), nullptr);
  EXPECT_TRUE(idle_old->evicted);
  EXPECT_FALSE(idle_new->evicted);
  EXPECT_FALSE(reading->evicted);
  EXPECT_EQ(f.registry.size(), 3u);
}

TEST(ConnectionRegistry, ThenASlowSenderOfTheBusiestAddressAndNeverOneBeingAnswered) {
  Fixture f(Limits(4, 4, 4));
  FakeConnection* lone = f.Open("10.0.0.1", State::kReading);
  FakeConnection* busy_first = f.Open("10.0.0.2", State::kReading);
  FakeConnection* busy_second = f.Open("10.0.0.2", State::kReading);
  FakeConnection* answering = f.Open("10.0.0.3", State::kAnswering);
  ASSERT_NE(f.Open("10.0.0.4", State::kReading), nullptr);
  EXPECT_TRUE(busy_first->evicted);
  EXPECT_FALSE(busy_second->evicted || lone->evicted || answering->evicted);

  // Every connection being answered: the new one is refused.
  Fixture all_answering(Limits(2, 2, 2));
  all_answering.Open("10.0.0.1", State::kAnswering);
  all_answering.Open("10.0.0.2", State::kAnswering);
  EXPECT_EQ(all_answering.Open("10.0.0.3", State::kReading), nullptr);
}

TEST(ConnectionRegistry, ConnectionsAreKeptAliveOnlyBelowTheThreshold) {
  Fixture f(Limits(10, 10, 2));
  f.Open("10.0.0.1", State::kWaiting);
  EXPECT_TRUE(f.registry.KeepAlive());
  f.Open("10.0.0.1", State::kWaiting);
  EXPECT_FALSE(f.registry.KeepAlive());
  f.registry.Remove(f.connections.back().get());
  f.registry.Remove(f.connections.back().get());  // twice: ignored
  EXPECT_TRUE(f.registry.KeepAlive());
  EXPECT_EQ(f.registry.size(), 1u);
}

}  // namespace
}  // namespace mocapdb::server
