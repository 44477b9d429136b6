// `mocapdb serve` as a host (GET /db/NAME with Range support, read by
// Database::Open(URL)) and as a reader of a database by URL.
#include <curl/curl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "mocapdb/database.h"
#include "tests/remote/http_fixture_support.h"
#include "tests/remote/nginx_required.h"
#include "tests/remote/remote_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace fs = std::filesystem;

// `mocapdb serve DB --port 0` for as long as the object lives.
class ServeProcess {
 public:
  explicit ServeProcess(const std::string& db) {
    int out[2];
    if (::pipe(out) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], STDOUT_FILENO);
      ::close(out[0]);
      ::close(out[1]);
      const char* bin = std::getenv("MOCAPDB_BIN");
      ::execl(bin, bin, "serve", db.c_str(), "--port", "0", nullptr);
      ::_exit(127);
    }
    ::close(out[1]);
    // "serving DB at http://127.0.0.1:P/"
    std::string line;
    char c;
    while (::read(out[0], &c, 1) == 1 && c != '\n') line += c;
    ::close(out[0]);
    const size_t at = line.rfind("http://");
    if (at != std::string::npos) base_ = line.substr(at);
    if (!base_.empty() && base_.back() == '/') base_.pop_back();
  }
  ~ServeProcess() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
  }
  const std::string& base() const { return base_; }

 private:
  pid_t pid_ = -1;
  std::string base_;
};

size_t Append(char* data, size_t size, size_t count, void* out) {
  static_cast<std::string*>(out)->append(data, size * count);
  return size * count;
}

// The body of GET `url` (with `range` when not empty), and its status.
std::string Get(const std::string& url, long* status, const std::string& range = "") {
  std::string body;
  CURL* easy = curl_easy_init();
  curl_easy_setopt(easy, CURLOPT_URL, url.c_str());
  curl_easy_setopt(easy, CURLOPT_WRITEFUNCTION, &Append);
  curl_easy_setopt(easy, CURLOPT_WRITEDATA, &body);
  if (!range.empty()) curl_easy_setopt(easy, CURLOPT_RANGE, range.c_str());
  curl_easy_perform(easy);
  curl_easy_getinfo(easy, CURLINFO_RESPONSE_CODE, status);
  curl_easy_cleanup(easy);
  return body;
}

class ServeOverHttp : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    fs::create_directories(*dir_ / "served");
    MakeServedDatabase(dir_->path(), *dir_ / "served/db.mocapdb", 4, 240, 3);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string Local() { return (*dir_ / "served/db.mocapdb").string(); }
  static TempDir* dir_;
};
TempDir* ServeOverHttp::dir_ = nullptr;

TEST_F(ServeOverHttp, TheRawRouteServesRangesThatDatabaseOpenReads) {
  ServeProcess serve(Local());
  ASSERT_FALSE(serve.base().empty());
  const std::string url = serve.base() + "/db/db.mocapdb";
  auto remote = Database::Open(url);
  ASSERT_TRUE(remote.ok()) << remote.status().message();
  auto local = Database::Open(Local());
  ASSERT_TRUE(local.ok());
  ExpectSameMotions(**local, **remote);
  long status = 0;
  const std::string bytes = ReadFileOrDie(Local());
  EXPECT_EQ(Get(url, &status, "100-199"), bytes.substr(100, 100));
  EXPECT_EQ(status, 206);
  EXPECT_EQ(Get(url, &status, "-10"), bytes.substr(bytes.size() - 10));
  EXPECT_EQ(status, 206);
  Get(url, &status, std::to_string(bytes.size()) + "-");
  EXPECT_EQ(status, 416);
  Get(serve.base() + "/db/other.mocapdb", &status);
  EXPECT_EQ(status, 404);
}

TEST_F(ServeOverHttp, ServingADatabaseByUrlAnswersAsServingTheFile) {
  MOCAPDB_SKIP_WITHOUT_NGINX();
  NginxServer nginx(*dir_ / "served", *dir_ / "nginx");
  ASSERT_TRUE(nginx.running()) << nginx.failure();
  ServeProcess from_file(Local());
  ServeProcess from_url(nginx.UrlOf("db.mocapdb"));
  ASSERT_FALSE(from_file.base().empty());
  ASSERT_FALSE(from_url.base().empty());
  for (const char* route :
       {"/api/motions", "/api/skeleton?key=synth_0002", "/api/frames?key=synth_0003&start=5&end=40",
        "/api/query?q=ForwardD", "/api/phases?key=synth_0001"}) {
    long a = 0;
    long b = 0;
    const std::string expected = Get(from_file.base() + route, &a);
    EXPECT_EQ(Get(from_url.base() + route, &b), expected) << route;
    EXPECT_EQ(a, 200) << route;
    EXPECT_EQ(b, a) << route;
  }
}

}  // namespace
}  // namespace mocapdb::testing
