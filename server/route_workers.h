// RouteWorkers: the threads that run the routes which evaluate queries or
// search (routes.h, RunsOnWorker), so that none holds the I/O thread while
// it serves every other request (spec/http.md, "Requests").
//
// Each worker has its own Catalog: its own read-only Database of the same
// file, phase index and pose index, brought to the latest commit before each
// request as the I/O thread's is. No Catalog is used from two threads.
//
// Thread safety: Submit from one thread (the I/O thread); `done` runs on a
// worker thread.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mocapdb/status.h"
#include "server/catalog.h"
#include "server/limits.h"
#include "server/routes.h"

namespace mocapdb::server {

class RouteWorkers {
 public:
  using Done = std::function<void(Response)>;

  // Opens limits.workers catalogs of the database at `path` and starts a
  // thread for each. REQUIRES: limits.workers >= 1.
  static Result<std::unique_ptr<RouteWorkers>> Start(const std::string& path,
                                                     const ServerLimits& limits);
  // Finishes the requests being run, drops the queued ones (their `done`
  // never runs) and joins the threads.
  ~RouteWorkers();

  // Queues a request; a worker routes it and calls `done` with the response.
  // False when limits.max_queued_requests already wait (the caller says 503).
  bool Submit(std::string method, std::string target, Done done);

 private:
  struct Job {
    std::string method;
    std::string target;
    Done done;
  };
  explicit RouteWorkers(const ServerLimits& limits) : limits_(limits) {}
  void Serve(Catalog* catalog);

  ServerLimits limits_;
  std::vector<std::unique_ptr<Catalog>> catalogs_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace mocapdb::server
