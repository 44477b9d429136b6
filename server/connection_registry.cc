#include "server/connection_registry.h"

namespace mocapdb::server {

bool ConnectionRegistry::MakeRoom(const std::string& address) {
  if (CountFrom(address) >= limits_.max_connections_per_client) return false;
  while (entries_.size() >= limits_.max_connections) {
    Connection* victim = Victim();
    if (victim == nullptr) return false;
    victim->Evict();
    // An Evict that did not deregister would loop here forever.
    Remove(victim);
  }
  return true;
}

void ConnectionRegistry::Add(Connection* connection, const std::string& address) {
  entries_[connection] = Entry{address, State::kWaiting, next_order_++};
  ++per_address_[address];
}

void ConnectionRegistry::SetState(Connection* connection, State state) {
  auto it = entries_.find(connection);
  if (it != entries_.end()) it->second.state = state;
}

void ConnectionRegistry::Remove(Connection* connection) {
  auto it = entries_.find(connection);
  if (it == entries_.end()) return;
  auto count = per_address_.find(it->second.address);
  if (--count->second == 0) per_address_.erase(count);
  entries_.erase(it);
}

size_t ConnectionRegistry::CountFrom(const std::string& address) const {
  auto it = per_address_.find(address);
  return it == per_address_.end() ? 0 : it->second;
}

ConnectionRegistry::Connection* ConnectionRegistry::Victim() const {
  // An idle connection costs its client nothing to reopen: the oldest first.
  Connection* oldest_waiting = nullptr;
  uint64_t waiting_order = UINT64_MAX;
  for (const auto& [connection, entry] : entries_) {
    if (entry.state == State::kWaiting && entry.order < waiting_order) {
      oldest_waiting = connection;
      waiting_order = entry.order;
    }
  }
  if (oldest_waiting != nullptr) return oldest_waiting;
  // Else a request still arriving, from the client holding the most
  // connections: a slow sender gives way, a client with one connection does not.
  Connection* victim = nullptr;
  size_t victim_count = 0;
  uint64_t victim_order = UINT64_MAX;
  for (const auto& [connection, entry] : entries_) {
    if (entry.state != State::kReading) continue;
    const size_t count = per_address_.at(entry.address);
    if (count > victim_count || (count == victim_count && entry.order < victim_order)) {
      victim = connection;
      victim_count = count;
      victim_order = entry.order;
    }
  }
  return victim;
}

}  // namespace mocapdb::server
