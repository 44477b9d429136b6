// Every read command gives the same output for a database read by URL (from
// nginx on loopback) as for the same file read locally.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "tests/remote/http_fixture_support.h"
#include "tests/remote/nginx_required.h"
#include "tests/remote/remote_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace fs = std::filesystem;

// Timings are the one part of an output that differs from run to run.
std::string WithoutTimings(const std::string& text) {
  static const std::regex json_times("\"time_us\":\\{[^}]*\\}");
  static const std::regex text_times("[0-9.]+ (us|ms)\\b(?! +frames)");
  return std::regex_replace(std::regex_replace(text, json_times, "\"time_us\":{}"), text_times,
                            "T");
}

void ReplaceAll(std::string* text, const std::string& from, const std::string& to) {
  for (size_t at = 0; (at = text->find(from, at)) != std::string::npos; at += to.size()) {
    text->replace(at, from.size(), to);
  }
}

class CommandsOverHttp : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (NginxBinary().empty()) return;
    dir_ = new TempDir();
    fs::create_directories(*dir_ / "served");
    MakeServedDatabase(dir_->path(), *dir_ / "served/db.mocapdb", 4, 240, 3);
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

  // Runs `args` with DB replaced by the local path and by the URL; expects
  // the same exit status, stdout and stderr (the name given aside).
  static void ExpectSameOutput(std::vector<std::string> args) {
    const std::string local = (*dir_ / "served/db.mocapdb").string();
    const std::string url = nginx_->UrlOf("db.mocapdb");
    std::vector<std::string> local_args = args;
    std::vector<std::string> url_args = args;
    for (size_t i = 0; i < args.size(); ++i) {
      if (args[i] == "DB") {
        local_args[i] = local;
        url_args[i] = url;
      }
    }
    CommandResult from_file = RunMocapdb(local_args, RunLimits{120, 0});
    CommandResult from_url = RunMocapdb(url_args, RunLimits{120, 0});
    ASSERT_EQ(from_file.exit_code, 0) << args[0] << ": " << from_file.err;
    EXPECT_EQ(from_url.exit_code, from_file.exit_code) << args[0] << ": " << from_url.err;
    ReplaceAll(&from_file.out, local, url);
    ReplaceAll(&from_file.err, local, url);
    EXPECT_EQ(WithoutTimings(from_url.out), WithoutTimings(from_file.out)) << args[0];
    EXPECT_EQ(WithoutTimings(from_url.err), WithoutTimings(from_file.err)) << args[0];
  }

  static TempDir* dir_;
  static NginxServer* nginx_;
};
TempDir* CommandsOverHttp::dir_ = nullptr;
NginxServer* CommandsOverHttp::nginx_ = nullptr;

TEST_F(CommandsOverHttp, Info) {
  ExpectSameOutput({"info", "DB"});
  ExpectSameOutput({"info", "DB", "--json"});
  ExpectSameOutput({"info", "DB", "synth_0002"});
  ExpectSameOutput({"info", "DB", "synth_0002", "--json"});
}

TEST_F(CommandsOverHttp, List) {
  ExpectSameOutput({"list", "DB"});
  ExpectSameOutput({"list", "DB", "--json"});
}

TEST_F(CommandsOverHttp, Get) {
  ExpectSameOutput({"get", "DB", "synth_0003"});
  ExpectSameOutput({"get", "DB", "synth_0001", "--frames", "10:50", "--positions", "--json"});
  ExpectSameOutput({"get", "DB", "synth_0004", "--at", "1.3", "--interpolate"});
}

TEST_F(CommandsOverHttp, ExportWritesTheSameFiles) {
  for (const char* extension : {".bvh", ".glb", ".npz", ".csv"}) {
    // A BVH keeps the source's units; the others are told them.
    const std::vector<std::string> unit = std::string(extension) == ".bvh"
                                              ? std::vector<std::string>{}
                                              : std::vector<std::string>{"--unit", "cm"};
    const fs::path from_file = *dir_ / (std::string("file") + extension);
    const fs::path from_url = *dir_ / (std::string("url") + extension);
    std::vector<std::string> local = {"export", (*dir_ / "served/db.mocapdb").string(),
                                      "synth_0002", from_file.string(), "--force"};
    std::vector<std::string> remote = {"export", nginx_->UrlOf("db.mocapdb"), "synth_0002",
                                       from_url.string(), "--force"};
    local.insert(local.end(), unit.begin(), unit.end());
    remote.insert(remote.end(), unit.begin(), unit.end());
    CommandResult a = RunMocapdb(local);
    CommandResult b = RunMocapdb(remote);
    ASSERT_EQ(a.exit_code, 0) << a.err;
    ASSERT_EQ(b.exit_code, 0) << b.err;
    EXPECT_EQ(ReadFileOrDie(from_url), ReadFileOrDie(from_file)) << extension;
  }
}

TEST_F(CommandsOverHttp, Query) {
  ExpectSameOutput({"query", "DB", "ForwardD"});
  ExpectSameOutput({"query", "DB", "Dribble=ForwardD & Hand=Rhand", "--json"});
  ExpectSameOutput({"query", "DB", "ForwardD then[<=500ms] StillD", "--lazy"});
}

TEST_F(CommandsOverHttp, Select) {
  ExpectSameOutput({"select", "DB", "--after", "synth_0001@100", "--query", "ForwardD", "--json"});
  ExpectSameOutput({"select", "DB", "--after", "synth_0002@150", "--query", "StillD | BackwardD",
                    "--pick", "first", "--json"});
}

TEST_F(CommandsOverHttp, Match) {
  ExpectSameOutput({"match", "DB", "--after", "synth_0001@100", "--k", "5", "--json"});
  ExpectSameOutput(
      {"match", "DB", "--after", "synth_0003@60", "--query", "ForwardD", "--k", "3", "--json"});
}

TEST_F(CommandsOverHttp, FeaturesShow) {
  ExpectSameOutput({"features", "DB", "--show", "synth_0002", "--frames", "0:5"});
  ExpectSameOutput({"features", "DB", "--show", "synth_0004", "--json"});
}

}  // namespace
}  // namespace mocapdb::testing
