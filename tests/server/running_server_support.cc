#include "tests/server/running_server_support.h"

#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace mocapdb::testing {

namespace {

server::ServerOptions ShortReadTimeout() {
  server::ServerOptions options;
  options.limits.read_timeout = std::chrono::milliseconds(400);
  return options;
}

}  // namespace

RunningServer::RunningServer(const std::filesystem::path& db)
    : RunningServer(db, ShortReadTimeout()) {}

RunningServer::RunningServer(const std::filesystem::path& db,
                             const server::ServerOptions& options) {
  auto catalog = server::Catalog::Open(db.string());
  EXPECT_TRUE(catalog.ok()) << catalog.status().ToString();
  catalog_ = std::move(catalog).value();
  auto http = server::HttpServer::Listen(catalog_.get(), options);
  EXPECT_TRUE(http.ok()) << http.status().ToString();
  http_ = std::move(http).value();
  thread_ = std::thread([this] { http_->Run(); });
}

RunningServer::~RunningServer() {
  http_->Stop();
  thread_.join();
}

void RunOrFail(const std::vector<std::string>& args) {
  CommandResult result = RunMocapdb(args);
  ASSERT_EQ(result.exit_code, 0) << args[0] << ": " << result.err;
}

void MakeDatabase(const std::filesystem::path& dir, const std::filesystem::path& db) {
  const std::filesystem::path corpus = dir / "corpus";
  RunOrFail({"generate", corpus.string(), "--motions", "4", "--frames", "240", "--seed", "3"});
  RunOrFail({"import", db.string(), corpus.string()});
  std::vector<std::string> annotate = {"annotate", db.string()};
  for (const auto& eaf : FilesUnder(corpus, ".eaf")) annotate.push_back(eaf.string());
  RunOrFail(annotate);
}

}  // namespace mocapdb::testing
