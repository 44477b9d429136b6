// The server against clients that try to hold or fool it (spec/http.md,
// "Limits" and "Security"): slow and idle connections, a heavy query, and
// Host names of DNS rebinding. Every loop here is bounded; every connection
// is on loopback; latencies are measured and printed, never asserted.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "tests/server/http_client_support.h"
#include "tests/server/running_server_support.h"
#include "tests/server/slow_clients_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// Each `then` may pair every hold with every later one: seconds of work
// before it passes the server's budgets (1.8 s with `mocapdb query
// --max-memory 64 --timeout 2` on this annotation).
constexpr char kHeavyQuery[] =
    "gestures=hold then[<=100000ms] gestures=hold then[<=100000ms] gestures=hold";

struct Exchange {
  Clock::time_point start;
  Clock::time_point end;
  TriedReply reply;
};

Exchange Timed(uint16_t port, const std::string& target, const ClientOptions& options = {}) {
  Exchange exchange;
  exchange.start = Clock::now();
  exchange.reply = TryHttpGet(port, target, options);
  exchange.end = Clock::now();
  return exchange;
}

double Milliseconds(Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

void PrintLatencies(const char* what, std::vector<double> ms) {
  if (ms.empty()) return;
  std::sort(ms.begin(), ms.end());
  std::printf("%s: %zu requests, latency ms min %.2f median %.2f p90 %.2f max %.2f\n", what,
              ms.size(), ms.front(), ms[ms.size() / 2], ms[ms.size() * 9 / 10], ms.back());
}

TEST(ServerResilience, ANormalClientIsAnsweredWhile200SlowConnectionsAndAHeavyQueryHold) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::filesystem::path db = dir / "motions.mocap";
  MakeDatabase(dir.path(), db);
  // 8,778 phases on synth_0001: a query over them can run for seconds.
  RunOrFail(
      {"annotate", db.string(), (data / "eaf/sample_3.0.eaf").string(), "--key", "synth_0001"});
  RunningServer server(db, server::ServerOptions{});  // the limits `mocapdb serve` has
  const uint16_t port = server.port();

  // 200 slowloris connections from ten addresses (20 each, under the
  // per-client cap), reconnecting whenever the server drops one.
  std::vector<std::string> sources;
  for (int i = 2; i <= 11; ++i) sources.push_back("127.0.0." + std::to_string(i));
  SlowClients slow(port, 200, sources, 100ms);
  for (int wait = 0; wait < 100 && slow.connects() < 200; ++wait) std::this_thread::sleep_for(20ms);
  ASSERT_GE(slow.connects(), 200u) << "the slow connections did not all connect";

  // Heavy queries back to back from another address for as long as the normal
  // client runs (at most 20).
  std::atomic<bool> normal_done{false};
  std::mutex heavy_mutex;
  std::vector<Exchange> heavy;
  std::atomic<bool> heavy_started{false};
  std::thread heavy_client([&] {
    ClientOptions options;
    options.source = "127.0.0.20";
    options.deadline = 30s;
    // /api/select and /api/match?query= both evaluate the query (issue 29: 8-16 s, then 500).
    const std::string heavy_targets[] = {
        "/api/select?after=synth_0002@120&q=" + UrlEncode(kHeavyQuery),
        "/api/match?after=synth_0002%4060&query=" + UrlEncode(kHeavyQuery)};
    for (int i = 0; i < 20 && !normal_done; ++i) {
      heavy_started = true;
      Exchange e = Timed(port, heavy_targets[i % 2], options);
      std::lock_guard<std::mutex> lock(heavy_mutex);
      heavy.push_back(std::move(e));
    }
  });
  while (!heavy_started) std::this_thread::sleep_for(1ms);
  std::this_thread::sleep_for(50ms);  // the first heavy query is on its worker

  const std::vector<std::string> targets = {"/api/motions",
                                            "/api/skeleton?key=synth_0002",
                                            "/api/frames?key=synth_0002",
                                            "/api/phases?key=synth_0003",
                                            "/api/query?q=ForwardD",
                                            "/"};
  // At least 60 requests, and on until two heavy queries have ended (at most 2,000).
  std::vector<Exchange> normal;
  const auto heavy_ended = [&] {
    std::lock_guard<std::mutex> lock(heavy_mutex);
    return heavy.size();
  };
  for (size_t i = 0; i < 2000 && (i < 60 || heavy_ended() < 2); ++i) {
    normal.push_back(Timed(port, targets[i % targets.size()]));
  }
  normal_done = true;
  heavy_client.join();

  std::vector<double> latencies;
  for (const Exchange& e : normal) {
    EXPECT_EQ(e.reply.status, 200u) << e.reply.error << e.reply.body.substr(0, 300);
    latencies.push_back(Milliseconds(e.end - e.start));
  }
  // A normal request answered while a heavy one was running was not held by it.
  size_t during_heavy = 0;
  std::vector<double> heavy_ms;
  for (const Exchange& h : heavy) {
    // Over the budget: 422 (never 500, which means damage).
    EXPECT_EQ(h.reply.status, 422u) << h.reply.error << h.reply.body.substr(0, 300);
    heavy_ms.push_back(Milliseconds(h.end - h.start));
    for (const Exchange& e : normal) during_heavy += e.start > h.start && e.end < h.end;
  }
  EXPECT_GT(during_heavy, 0u) << "no normal request was answered while a heavy query ran";
  PrintLatencies("normal client", latencies);
  PrintLatencies("heavy queries", heavy_ms);
  std::printf(
      "%zu normal requests answered while a heavy query ran; slow connections: %llu "
      "connects, %llu closed by the server\n",
      during_heavy, static_cast<unsigned long long>(slow.connects()),
      static_cast<unsigned long long>(slow.closed_by_server()));
}

// Small limits, so that the server is full with few connections.
server::ServerOptions SmallServer() {
  server::ServerOptions options;
  options.limits.max_connections = 12;
  options.limits.max_connections_per_client = 8;
  options.limits.keep_alive_below = 10;
  options.limits.read_timeout = 5s;
  return options;
}

TEST(ServerResilience, AClientPastItsConnectionCapIsRefusedAndOthersAreServed) {
  TempDir dir;
  const std::filesystem::path db = dir / "motions.mocap";
  MakeDatabase(dir.path(), db);
  RunningServer server(db, SmallServer());
  SlowClients slow(server.port(), 20, {"127.0.0.2"}, 100ms);
  for (int wait = 0; wait < 100 && slow.closed_by_server() < 12; ++wait) {
    std::this_thread::sleep_for(20ms);
  }
  // 8 are held; the others are closed at accept, again and again.
  EXPECT_GE(slow.closed_by_server(), 12u);
  for (int i = 0; i < 10; ++i) {
    TriedReply reply = TryHttpGet(server.port(), "/api/motions");
    EXPECT_EQ(reply.status, 200u) << reply.error;
  }
}

TEST(ServerResilience, IdleAndSlowConnectionsGiveWayToANewClientAtTheLimit) {
  TempDir dir;
  const std::filesystem::path db = dir / "motions.mocap";
  MakeDatabase(dir.path(), db);
  RunningServer server(db, SmallServer());
  // Six slow senders from each of two addresses: 12, the server is full.
  SlowClients slow(server.port(), 12, {"127.0.0.2", "127.0.0.3"}, 100ms);
  for (int wait = 0; wait < 100 && slow.connects() < 12; ++wait) std::this_thread::sleep_for(20ms);
  ASSERT_GE(slow.connects(), 12u);
  std::this_thread::sleep_for(100ms);
  std::vector<double> latencies;
  for (int i = 0; i < 10; ++i) {
    Exchange e = Timed(server.port(), "/api/motions");
    EXPECT_EQ(e.reply.status, 200u) << e.reply.error;
    latencies.push_back(Milliseconds(e.end - e.start));
  }
  EXPECT_GT(slow.closed_by_server(), 0u) << "a slow connection should have given way";
  PrintLatencies("a new client at the limit", latencies);
}

// A kept-alive connection from `source` that has had one response and now
// waits idle (until the object goes).
class IdleConnection {
 public:
  IdleConnection(uint16_t port, const std::string& source) : stream_(io_) {
    namespace net = boost::asio;
    namespace http = boost::beast::http;
    stream_.socket().open(net::ip::tcp::v4());
    stream_.socket().bind({net::ip::make_address(source), 0});
    stream_.connect({net::ip::make_address("127.0.0.1"), port});
    http::request<http::empty_body> request(http::verb::get, "/api/motions", 11);
    request.set(http::field::host, "127.0.0.1");
    http::write(stream_, request);
    boost::beast::flat_buffer buffer;
    http::response<http::string_body> response;
    http::read(stream_, buffer, response);
    status_ = response.result_int();
    kept_alive_ = response.keep_alive();
  }
  unsigned status() const { return status_; }
  bool kept_alive() const { return kept_alive_; }

 private:
  boost::asio::io_context io_;
  boost::beast::tcp_stream stream_;
  unsigned status_ = 0;
  bool kept_alive_ = false;
};

TEST(ServerResilience, IdleKeptAliveConnectionsGiveWayAndAreNotKeptNearTheLimit) {
  TempDir dir;
  const std::filesystem::path db = dir / "motions.mocap";
  MakeDatabase(dir.path(), db);
  server::ServerOptions options;
  options.limits.max_connections = 8;
  options.limits.max_connections_per_client = 8;
  options.limits.keep_alive_below = 9;  // never closed early: they fill the server
  {
    RunningServer server(db, options);
    std::vector<std::unique_ptr<IdleConnection>> idle;
    for (int i = 0; i < 8; ++i) {
      idle.push_back(std::make_unique<IdleConnection>(server.port(), "127.0.0.2"));
      ASSERT_EQ(idle.back()->status(), 200u);
      ASSERT_TRUE(idle.back()->kept_alive());
    }
    for (int i = 0; i < 10; ++i) {
      TriedReply reply = TryHttpGet(server.port(), "/api/motions");
      EXPECT_EQ(reply.status, 200u) << reply.error;
    }
  }
  // From keep_alive_below connections on, a response closes its connection.
  options.limits.keep_alive_below = 7;
  RunningServer server(db, options);
  std::vector<std::unique_ptr<IdleConnection>> idle;
  for (int i = 0; i < 8; ++i) {
    idle.push_back(std::make_unique<IdleConnection>(server.port(), "127.0.0.2"));
    EXPECT_EQ(idle.back()->status(), 200u);
    EXPECT_EQ(idle.back()->kept_alive(), i < 6) << i;
  }
}

TEST(ServerSecurity, ALoopbackServerAnswersOnlyLoopbackHostNames) {
  TempDir dir;
  const std::filesystem::path db = dir / "motions.mocap";
  MakeDatabase(dir.path(), db);
  RunningServer server(db);
  const std::string port = std::to_string(server.port());
  for (const std::string& host :
       std::vector<std::string>{"127.0.0.1:" + port, "localhost:" + port, "LocalHost:" + port,
                                "[::1]:" + port, "127.0.0.1", "localhost"}) {
    ClientOptions options;
    options.host = host;
    EXPECT_EQ(TryHttpGet(server.port(), "/api/motions", options).status, 200u) << host;
  }
  // What a page whose name rebinds to 127.0.0.1 sends, and near misses.
  for (const std::string& host :
       std::vector<std::string>{"evil.example:" + port, "evil.example", "127.0.0.1:1",
                                "localhost.evil.example:" + port, "127.0.0.1.evil:" + port}) {
    ClientOptions options;
    options.host = host;
    TriedReply reply = TryHttpGet(server.port(), "/api/motions", options);
    EXPECT_EQ(reply.status, 421u) << host;
    EXPECT_NE(reply.body.find("loopback"), std::string::npos) << reply.body;
  }
}

}  // namespace
}  // namespace mocapdb::testing
