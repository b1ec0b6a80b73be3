#include "server/mission_worker_pool.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace uavrecon::server {

absl::StatusOr<std::unique_ptr<MissionWorkerPool>> MissionWorkerPool::Create(int workers, int queue_capacity,
                                                                            RunFunction run) {
  if (workers < 1) return absl::InvalidArgumentError(absl::StrCat("workers must be >= 1, got ", workers));
  if (queue_capacity < 0) {
    return absl::InvalidArgumentError(absl::StrCat("queue_capacity must be >= 0, got ", queue_capacity));
  }
  if (!run) return absl::InvalidArgumentError("the worker pool needs a run function");
  return std::unique_ptr<MissionWorkerPool>(
      new MissionWorkerPool(workers, static_cast<size_t>(queue_capacity), std::move(run)));
}

MissionWorkerPool::MissionWorkerPool(int workers, size_t queue_capacity, RunFunction run)
    : queue_capacity_(queue_capacity), run_(std::move(run)) {
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { WorkerLoop(); });
}

MissionWorkerPool::~MissionWorkerPool() { Shutdown(absl::ZeroDuration()); }

absl::Status MissionWorkerPool::Enqueue(const std::string& mission_id, bool ignore_capacity) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return absl::UnavailableError("the server is shutting down");
    if (!ignore_capacity && queue_.size() >= queue_capacity_) {
      return absl::ResourceExhaustedError(
          absl::StrCat("the run queue is full (", queue_capacity_, " missions waiting); try again later"));
    }
    queue_.push_back(mission_id);
  }
  work_available_.notify_one();
  return absl::OkStatus();
}

bool MissionWorkerPool::QueueFull() {
  std::lock_guard lock(mutex_);
  return queue_.size() >= queue_capacity_;
}

MissionWorkerPool::CancelOutcome MissionWorkerPool::Cancel(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  if (auto it = std::find(queue_.begin(), queue_.end(), mission_id); it != queue_.end()) {
    queue_.erase(it);
    return CancelOutcome::kRemovedFromQueue;
  }
  if (auto it = running_.find(mission_id); it != running_.end()) {
    it->second->Cancel();
    return CancelOutcome::kSignalledRunning;
  }
  return CancelOutcome::kNotHere;
}

void MissionWorkerPool::WorkerLoop() {
  for (;;) {
    std::string mission_id;
    std::shared_ptr<mission::CancelToken> token = std::make_shared<mission::CancelToken>();
    {
      std::unique_lock lock(mutex_);
      work_available_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      mission_id = queue_.front();
      queue_.pop_front();
      running_[mission_id] = token;
    }
    run_(mission_id, *token);
    {
      std::lock_guard lock(mutex_);
      running_.erase(mission_id);
    }
    mission_ended_.notify_all();
  }
}

void MissionWorkerPool::Shutdown(absl::Duration grace) {
  {
    std::unique_lock lock(mutex_);
    if (threads_.empty()) return;
    stopping_ = true;
    work_available_.notify_all();
    mission_ended_.wait_for(lock, absl::ToChronoNanoseconds(grace), [this] { return running_.empty(); });
    for (auto& [id, token] : running_) token->Cancel();
  }
  for (std::thread& thread : threads_) thread.join();
  threads_.clear();
}

int MissionWorkerPool::running() {
  std::lock_guard lock(mutex_);
  return static_cast<int>(running_.size());
}

int MissionWorkerPool::queued() {
  std::lock_guard lock(mutex_);
  return static_cast<int>(queue_.size());
}

}  // namespace uavrecon::server
