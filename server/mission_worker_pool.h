// A fixed set of worker threads running queued missions, one at a time per worker, in FIFO
// order, each with its own cancel token.
#ifndef UAVRECON_SERVER_MISSION_WORKER_POOL_H_
#define UAVRECON_SERVER_MISSION_WORKER_POOL_H_

#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "sim/mission/mission_result.h"

namespace uavrecon::server {

class MissionWorkerPool {
 public:
  // Runs one mission to its end; called on a worker thread. Must honour `cancel`.
  using RunFunction = std::function<void(const std::string& mission_id, const mission::CancelToken& cancel)>;

  // Starts `workers` (>= 1) threads; `queue_capacity` (>= 0) bounds the missions waiting to
  // start. INVALID_ARGUMENT naming the value for anything else, or for an empty `run`.
  static absl::StatusOr<std::unique_ptr<MissionWorkerPool>> Create(int workers, int queue_capacity, RunFunction run);
  MissionWorkerPool(const MissionWorkerPool&) = delete;
  MissionWorkerPool& operator=(const MissionWorkerPool&) = delete;
  ~MissionWorkerPool();  // Shutdown(absl::ZeroDuration()) if not done

  // Queues a mission. RESOURCE_EXHAUSTED when the queue is full (unless `ignore_capacity`, for
  // missions recovered after a restart), UNAVAILABLE once shutting down.
  absl::Status Enqueue(const std::string& mission_id, bool ignore_capacity = false);
  bool QueueFull();

  enum class CancelOutcome { kNotHere, kRemovedFromQueue, kSignalledRunning };
  // Removes a queued mission (its run function is never called) or signals a running one.
  CancelOutcome Cancel(const std::string& mission_id);

  // Stops taking missions; queued ones stay queued (never started). Waits up to `grace` for
  // running missions to end, then cancels them and waits for them to return.
  void Shutdown(absl::Duration grace);

  int running();
  int queued();

 private:
  MissionWorkerPool(int workers, size_t queue_capacity, RunFunction run);
  void WorkerLoop();

  const size_t queue_capacity_;
  RunFunction run_;
  std::mutex mutex_;
  std::condition_variable work_available_;
  std::condition_variable mission_ended_;
  std::deque<std::string> queue_;
  std::map<std::string, std::shared_ptr<mission::CancelToken>> running_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_MISSION_WORKER_POOL_H_
