// Reading a database by URL (spec/remote.md) from nginx on loopback, directly
// and through a proxy that adds latency and injects faults.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "mocapdb/database.h"
#include "tests/remote/http_fixture_support.h"
#include "tests/remote/nginx_required.h"
#include "tests/remote/remote_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace fs = std::filesystem;

class RemoteRead : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (NginxBinary().empty()) return;
    dir_ = new TempDir();
    fs::create_directories(*dir_ / "served");
    MakeServedDatabase(dir_->path(), *dir_ / "served/small.mocapdb", 4, 240, 3);
    MakeServedDatabase(dir_->path(), *dir_ / "served/other.mocapdb", 3, 120, 5);
    // Enough motions that the directory and the entries are not all in the
    // tail an open fetches: a cold lookup pays its own round trips.
    MakeServedDatabase(dir_->path(), *dir_ / "served/large.mocapdb", 2000, 20, 7);
    nginx_ = new NginxServer(*dir_ / "served", *dir_ / "nginx");
  }
  static void TearDownTestSuite() {
    delete nginx_;
    delete dir_;
    nginx_ = nullptr;
    dir_ = nullptr;
  }
  void SetUp() override {
    MOCAPDB_SKIP_WITHOUT_NGINX();
    ASSERT_TRUE(nginx_->running()) << nginx_->failure();
  }
  static fs::path Served(const std::string& name) { return *dir_ / "served" / name; }
  static std::unique_ptr<Database> OpenOrDie(const std::string& path,
                                             const OpenOptions& options = {}) {
    auto db = Database::Open(path, options);
    EXPECT_TRUE(db.ok()) << path << ": " << db.status().message();
    return db.ok() ? std::move(*db) : nullptr;
  }
  // Small retries, so that the fault tests do not wait long.
  static OpenOptions QuickRetries() {
    OpenOptions options;
    options.remote.retries = 2;
    options.remote.deadline_ms = 5000;
    return options;
  }

  static TempDir* dir_;
  static NginxServer* nginx_;
};
TempDir* RemoteRead::dir_ = nullptr;
NginxServer* RemoteRead::nginx_ = nullptr;

TEST_F(RemoteRead, OpensInOneRoundTripAndReadsWhatTheLocalFileHolds) {
  auto remote = OpenOrDie(nginx_->UrlOf("small.mocapdb"));
  ASSERT_NE(remote, nullptr);
  EXPECT_EQ(remote->RemoteStats().round_trips, 1u);
  EXPECT_EQ(remote->RemoteStats().requests, 2u);  // the head and the tail, together
  auto local = OpenOrDie(Served("small.mocapdb"));
  ASSERT_NE(local, nullptr);
  EXPECT_EQ(local->RemoteStats().requests, 0u);
  ExpectSameMotions(*local, *remote);
  auto local_phases = local->Section("phase_index");
  auto remote_phases = remote->Section("phase_index");
  ASSERT_EQ(local_phases.ok(), remote_phases.ok());
  if (local_phases.ok()) {
    EXPECT_TRUE(std::equal(local_phases->begin(), local_phases->end(), remote_phases->begin(),
                           remote_phases->end()));
  }
}

TEST_F(RemoteRead, ASecondReadOfTheSameBytesMakesNoRequest) {
  auto remote = OpenOrDie(nginx_->UrlOf("large.mocapdb"));
  ASSERT_NE(remote, nullptr);
  auto ref = remote->Find("synth_1500");
  ASSERT_TRUE(ref.ok()) << ref.status().message();
  ASSERT_TRUE(remote->ReadMotion(*ref, FrameRange{0, ref->frame_count()}).ok());
  const RemoteReadStats before = remote->RemoteStats();
  auto again = remote->Find("synth_1500");
  ASSERT_TRUE(again.ok());
  ASSERT_TRUE(remote->ReadMotion(*again, FrameRange{0, again->frame_count()}).ok());
  EXPECT_EQ(remote->RemoteStats().requests, before.requests);
}

TEST_F(RemoteRead, RefreshOfAnUnchangedFileIsOneRoundTripAndKeepsWhatWasFetched) {
  auto remote = OpenOrDie(nginx_->UrlOf("large.mocapdb"));
  ASSERT_NE(remote, nullptr);
  auto ref = remote->Find("synth_0700");
  ASSERT_TRUE(ref.ok()) << ref.status().message();
  const RemoteReadStats before = remote->RemoteStats();
  ASSERT_TRUE(remote->Refresh().ok());
  EXPECT_EQ(remote->RemoteStats().round_trips, before.round_trips + 1);
  const RemoteReadStats refreshed = remote->RemoteStats();
  auto again = remote->Find("synth_0700");
  ASSERT_TRUE(again.ok());
  ASSERT_TRUE(remote->ReadMotion(*again, FrameRange{0, again->frame_count()}).ok());
  EXPECT_EQ(remote->RemoteStats().requests, refreshed.requests);
}

TEST_F(RemoteRead, AColdFindAndGetTakeAFewDependentRoundTrips) {
  auto remote = OpenOrDie(nginx_->UrlOf("large.mocapdb"));
  ASSERT_NE(remote, nullptr);
  const uint64_t after_open = remote->RemoteStats().round_trips;
  EXPECT_EQ(after_open, 1u);
  auto ref = remote->Find("synth_0042");
  ASSERT_TRUE(ref.ok()) << ref.status().message();
  auto motion = remote->ReadMotion(*ref, FrameRange{0, ref->frame_count()});
  ASSERT_TRUE(motion.ok()) << motion.status().message();
  // The directory slot, the entry, the extent (whole: it is small); the
  // skeleton is in the tail the open fetched.
  EXPECT_LE(remote->RemoteStats().round_trips - after_open, 3u);
}

TEST_F(RemoteRead, ABoundedCacheDropsBlocksAndFetchesThemAgainWithTheSameBytes) {
  OpenOptions options;
  options.remote.cache_bytes = 32 << 10;  // two blocks
  auto remote = OpenOrDie(nginx_->UrlOf("small.mocapdb"), options);
  ASSERT_NE(remote, nullptr);
  auto local = OpenOrDie(Served("small.mocapdb"));
  // A view taken first stays readable while later reads evict its block.
  auto ref = remote->Find("synth_0001");
  ASSERT_TRUE(ref.ok());
  auto view = remote->Rotations(*ref, 0, FrameRange{0, ref->frame_count()});
  ASSERT_TRUE(view.ok()) << view.status().message();
  ExpectSameMotions(*local, *remote);
  auto local_ref = local->Find("synth_0001");
  auto local_view = local->Rotations(*local_ref, 0, FrameRange{0, local_ref->frame_count()});
  for (uint32_t f = 0; f < ref->frame_count(); ++f) {
    EXPECT_EQ(std::memcmp(&(*view)[f], &(*local_view)[f], sizeof(Quat)), 0) << f;
  }
}

TEST_F(RemoteRead, OpeningAUrlForWritingIsRefusedNamingIt) {
  OpenOptions options;
  options.read_only = false;
  const std::string url = nginx_->UrlOf("small.mocapdb");
  auto db = Database::Open(url, options);
  ASSERT_FALSE(db.ok());
  EXPECT_TRUE(db.status().IsNotSupported());
  EXPECT_NE(db.status().message().find(url), std::string::npos) << db.status().message();
  EXPECT_NE(db.status().message().find("read-only"), std::string::npos);
}

TEST_F(RemoteRead, AMissingFileIsNotFoundNamingTheUrl) {
  const std::string url = nginx_->UrlOf("absent.mocapdb");
  auto db = Database::Open(url);
  ASSERT_FALSE(db.ok());
  EXPECT_TRUE(db.status().IsNotFound()) << db.status().message();
  EXPECT_NE(db.status().message().find(url), std::string::npos) << db.status().message();
}

// --- Faults, through the proxy ---------------------------------------------

struct FaultCase {
  Fault fault;
  const char* name;
  const char* message;  // in the error when the fault lasts
  uint32_t deadline_ms = 5000;
};

class RemoteFaults : public RemoteRead, public ::testing::WithParamInterface<FaultCase> {};
// The faults that may pass (a server ignoring Range does so for good: not retried).
class PassingRemoteFaults : public RemoteFaults {};

TEST_P(PassingRemoteFaults, AreRetriedAndTheAnswerIsCorrect) {
  FaultProxy proxy(nginx_->port(), 0);
  auto local = OpenOrDie(Served("small.mocapdb"));
  proxy.Inject(GetParam().fault, 1);
  auto remote = OpenOrDie(proxy.UrlOf("small.mocapdb"));
  ASSERT_NE(remote, nullptr);
  EXPECT_GE(remote->RemoteStats().retries, 1u);
  proxy.Inject(GetParam().fault, 1);
  ExpectSameMotions(*local, *remote);
}

TEST_P(RemoteFaults, ThatLastAreAClearErrorNamingTheUrlAndTheBytes) {
  FaultProxy proxy(nginx_->port(), 0);
  const std::string url = proxy.UrlOf("small.mocapdb");
  OpenOptions options = QuickRetries();
  options.remote.deadline_ms = GetParam().deadline_ms;
  auto remote = OpenOrDie(url, options);  // opened before the fault
  ASSERT_NE(remote, nullptr);
  proxy.Inject(GetParam().fault, 1 << 30);
  auto ref = remote->Find("synth_0002");
  Status status = ref.status();
  if (ref.ok()) status = remote->ReadMotion(*ref, FrameRange{0, ref->frame_count()}).status();
  // The open fetched the whole small file (it is shorter than the tail):
  // reads need no request, so the fault shows on a fresh open.
  if (status.ok()) status = Database::Open(url, options).status();
  ASSERT_FALSE(status.ok());
  const std::string message(status.message());
  EXPECT_NE(message.find(url), std::string::npos) << message;
  EXPECT_NE(message.find("bytes"), std::string::npos) << message;
  EXPECT_NE(message.find(GetParam().message), std::string::npos) << message;
}

std::string FaultName(const ::testing::TestParamInfo<FaultCase>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(
    Faults, PassingRemoteFaults,
    ::testing::Values(FaultCase{Fault::kServerError, "ServerError", "HTTP 500"},
                      FaultCase{Fault::kShortBody, "ShortBody", "short body"},
                      FaultCase{Fault::kStopMidRead, "StopMidRead", "short body"}),
    FaultName);

INSTANTIATE_TEST_SUITE_P(
    Faults, RemoteFaults,
    ::testing::Values(FaultCase{Fault::kServerError, "ServerError", "HTTP 500"},
                      FaultCase{Fault::kIgnoreRange, "IgnoreRange", "ignored the Range header"},
                      FaultCase{Fault::kShortBody, "ShortBody", "short body"},
                      FaultCase{Fault::kStopMidRead, "StopMidRead", "short body"},
                      // The batch's deadline (its retries included) ends the wait.
                      FaultCase{Fault::kStall, "Stall", "Timeout", 800}),
    FaultName);

// A read through a view that finds its block dropped from the cache, and
// cannot fetch it again, has no caller to return an error to: the process
// stops with the error (spec/remote.md 3) rather than read other bytes.
TEST_F(RemoteRead, AViewWhoseBlockCannotBeFetchedAgainStopsTheProcessNamingTheUrl) {
  // Fast: the child forks without exec, and starts its own proxy and reader.
  GTEST_FLAG_SET(death_test_style, "fast");
  EXPECT_EXIT(
      {
        FaultProxy proxy(nginx_->port(), 0);
        OpenOptions options = QuickRetries();
        options.remote.cache_bytes = 16 << 10;  // one block
        auto db = Database::Open(proxy.UrlOf("large.mocapdb"), options);
        if (!db.ok()) std::_Exit(3);
        auto ref = (*db)->Find("synth_0100");
        if (!ref.ok()) std::_Exit(4);
        auto view = (*db)->Rotations(*ref, 0, FrameRange{0, ref->frame_count()});
        if (!view.ok()) std::_Exit(5);
        if (!(*db)->Find("synth_1900").ok()) std::_Exit(6);  // drops the view's block
        proxy.Inject(Fault::kServerError, 1 << 30);
        volatile float w = (*view)[0].w;
        static_cast<void>(w);
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(1), "bytes [0-9]+-[0-9]+: HTTP 500");
}

TEST_F(RemoteRead, AFileReplacedOnTheServerIsDetectedAndRefreshOpensIt) {
  const fs::path served = Served("replaced.mocapdb");
  fs::copy_file(Served("large.mocapdb"), served, fs::copy_options::overwrite_existing);
  auto remote = OpenOrDie(nginx_->UrlOf("replaced.mocapdb"));
  ASSERT_NE(remote, nullptr);
  const std::vector<std::string> old_keys = remote->Keys();
  // Replaced by another database under the same name (a new ETag).
  const fs::path next = Served("replaced.next");
  fs::copy_file(Served("other.mocapdb"), next, fs::copy_options::overwrite_existing);
  fs::last_write_time(next, fs::last_write_time(served) + std::chrono::seconds(5));
  fs::rename(next, served);
  // Bytes not yet read come from the new file only if they are the opened
  // version's: a lookup of a motion not read yet fails naming the change.
  auto ref = remote->Find("synth_1999");
  Status status = ref.status();
  if (ref.ok()) status = remote->ReadMotion(*ref, FrameRange{0, ref->frame_count()}).status();
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("changed since it was opened"), std::string::npos)
      << status.message();
  EXPECT_NE(status.message().find("bytes"), std::string::npos) << status.message();
  ASSERT_TRUE(remote->Refresh().ok());
  auto local = OpenOrDie(Served("replaced.mocapdb"));
  ExpectSameMotions(*local, *remote);
  EXPECT_NE(remote->Keys(), old_keys);
}

TEST_F(RemoteRead, AddedLatencyLeavesTheRoundTripCountsAlone) {
  FaultProxy proxy(nginx_->port(), 20);
  auto remote = OpenOrDie(proxy.UrlOf("large.mocapdb"));
  ASSERT_NE(remote, nullptr);
  EXPECT_EQ(remote->RemoteStats().round_trips, 1u);
  auto ref = remote->Find("synth_0042");
  ASSERT_TRUE(ref.ok()) << ref.status().message();
  ASSERT_TRUE(remote->ReadMotion(*ref, FrameRange{0, ref->frame_count()}).ok());
  EXPECT_LE(remote->RemoteStats().round_trips, 4u);
  EXPECT_EQ(proxy.requests(), remote->RemoteStats().requests);
}

}  // namespace
}  // namespace mocapdb::testing
