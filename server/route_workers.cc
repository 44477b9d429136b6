#include "server/route_workers.h"

namespace mocapdb::server {

Result<std::unique_ptr<RouteWorkers>> RouteWorkers::Start(const std::string& path,
                                                          const ServerLimits& limits) {
  std::unique_ptr<RouteWorkers> workers(new RouteWorkers(limits));
  for (size_t i = 0; i < limits.workers; ++i) {
    MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<Catalog> catalog, Catalog::Open(path));
    workers->catalogs_.push_back(std::move(catalog));
  }
  for (const std::unique_ptr<Catalog>& catalog : workers->catalogs_) {
    workers->threads_.emplace_back(
        [raw = workers.get(), catalog = catalog.get()] { raw->Serve(catalog); });
  }
  return workers;
}

RouteWorkers::~RouteWorkers() {
  std::deque<Job> dropped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    dropped.swap(queue_);
  }
  wake_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

bool RouteWorkers::Submit(std::string method, std::string target, Done done) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.size() >= limits_.max_queued_requests) return false;
    queue_.push_back(Job{std::move(method), std::move(target), std::move(done)});
  }
  wake_.notify_one();
  return true;
}

void RouteWorkers::Serve(Catalog* catalog) {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    job.done(Route(*catalog, limits_, job.method, job.target));
  }
}

}  // namespace mocapdb::server
