// One long-lived helper thread that runs jobs one at a time, in the order they were submitted.
// Internal to sim/mission: the two-thread frame pipeline's helper (frame_pipeline.h).
#ifndef UAVRECON_SIM_MISSION_SERIAL_WORKER_H_
#define UAVRECON_SIM_MISSION_SERIAL_WORKER_H_

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>

namespace uavrecon::mission::internal {

class SerialWorker {
 public:
  SerialWorker() : thread_([this] { Loop(); }) {}
  // Runs the jobs still queued, then joins the thread.
  ~SerialWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  SerialWorker(const SerialWorker&) = delete;
  SerialWorker& operator=(const SerialWorker&) = delete;

  // Queues `job` after every job submitted before it; the future holds its result (or its
  // exception). Thread-safe.
  template <typename Job>
  std::future<std::invoke_result_t<Job>> Submit(Job job) {
    auto task = std::make_shared<std::packaged_task<std::invoke_result_t<Job>()>>(std::move(job));
    std::future<std::invoke_result_t<Job>> result = task->get_future();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      jobs_.push_back([task] { (*task)(); });
    }
    wake_.notify_one();
    return result;
  }

 private:
  void Loop() {
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
        if (jobs_.empty()) return;  // stopping, and nothing left to run
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      job();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  std::thread thread_;  // last: starts after the members it uses
};

}  // namespace uavrecon::mission::internal

#endif  // UAVRECON_SIM_MISSION_SERIAL_WORKER_H_
