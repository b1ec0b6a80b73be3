// Jobs that must run one after another in the order they were given, either at once on the
// caller's thread or on a helper thread of their own, with a Drain that returns when every job
// given so far has run. Internal to sim/mission: the mission fuses keyframes into the dense
// model through one (mission_loop.h), so that with two threads the fusion, which comes in
// bursts at keyframes (dense_bench: 18 ms a keyframe), fills whichever core the render and
// SLAM sides leave idle.
//
// Either way the jobs see the same inputs in the same order, so what they build is the same
// bytes; the caller must Drain before it reads what the jobs write.
#ifndef UAVRECON_SIM_MISSION_JOB_LANE_H_
#define UAVRECON_SIM_MISSION_JOB_LANE_H_

#include <cstddef>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <utility>

#include "sim/mission/serial_worker.h"

namespace uavrecon::mission::internal {

class JobLane {
 public:
  // `own_thread` false: Submit runs each job before it returns. True: on one helper thread,
  // with at most `max_queued` jobs waiting (Submit waits for the oldest beyond that, which
  // bounds the memory the queued jobs hold).
  explicit JobLane(bool own_thread, size_t max_queued = 16)
      : max_queued_(max_queued), worker_(own_thread ? std::make_unique<SerialWorker>() : nullptr) {}
  // Destruction runs the jobs still queued (SerialWorker's destructor; an exception of theirs
  // is dropped).
  JobLane(const JobLane&) = delete;
  JobLane& operator=(const JobLane&) = delete;

  bool own_thread() const { return worker_ != nullptr; }

  // Runs `job` after every job given before it. A job's exception is rethrown by Drain (or by
  // this Submit, when it waits for that job).
  void Submit(std::function<void()> job) {
    if (worker_ == nullptr) {
      job();
      return;
    }
    while (queued_.size() >= max_queued_) WaitOldest();
    queued_.push_back(worker_->Submit(std::move(job)));
  }

  // Returns when every job submitted so far has run.
  void Drain() {
    while (!queued_.empty()) WaitOldest();
  }

 private:
  void WaitOldest() {
    std::future<void> oldest = std::move(queued_.front());
    queued_.pop_front();
    oldest.get();
  }

  const size_t max_queued_;
  std::deque<std::future<void>> queued_;
  std::unique_ptr<SerialWorker> worker_;  // last: it runs the queued jobs and joins first
};

}  // namespace uavrecon::mission::internal

#endif  // UAVRECON_SIM_MISSION_JOB_LANE_H_
