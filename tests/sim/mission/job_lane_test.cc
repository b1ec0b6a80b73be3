#include "sim/mission/job_lane.h"

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace uavrecon::mission::internal {
namespace {

TEST(JobLaneTest, WithoutAThreadEachJobRunsBeforeSubmitReturnsOnTheCaller) {
  JobLane lane(/*own_thread=*/false);
  EXPECT_FALSE(lane.own_thread());
  std::thread::id ran_on;
  bool ran = false;
  lane.Submit([&] {
    ran = true;
    ran_on = std::this_thread::get_id();
  });
  EXPECT_TRUE(ran);
  EXPECT_EQ(ran_on, std::this_thread::get_id());
}

TEST(JobLaneTest, OnItsThreadJobsRunInOrderAndDrainShowsAllOfThem) {
  JobLane lane(/*own_thread=*/true);
  EXPECT_TRUE(lane.own_thread());
  std::vector<int> order;  // written by the jobs only, read after Drain
  std::thread::id ran_on;
  for (int i = 0; i < 100; ++i) {
    lane.Submit([&, i] {
      order.push_back(i);
      ran_on = std::this_thread::get_id();
    });
  }
  lane.Drain();
  ASSERT_EQ(order.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(order[i], i);
  EXPECT_NE(ran_on, std::this_thread::get_id());
}

TEST(JobLaneTest, NoMoreThanMaxQueuedJobsWaitWhenSubmitReturns) {
  constexpr size_t kMaxQueued = 2;
  JobLane lane(/*own_thread=*/true, kMaxQueued);
  std::atomic<int> finished{0};
  for (int submitted = 1; submitted <= 20; ++submitted) {
    lane.Submit([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      finished.fetch_add(1);
    });
    // A job counts as finished before its future is ready, so this never over-counts.
    EXPECT_LE(submitted - finished.load(), static_cast<int>(kMaxQueued));
  }
  lane.Drain();
  EXPECT_EQ(finished.load(), 20);
}

TEST(JobLaneTest, DrainRethrowsAJobsException) {
  JobLane lane(/*own_thread=*/true);
  bool later_ran = false;
  lane.Submit([] { throw std::runtime_error("fusion failed"); });
  lane.Submit([&] { later_ran = true; });
  EXPECT_THROW(lane.Drain(), std::runtime_error);
  lane.Drain();  // the rest still ran, in order
  EXPECT_TRUE(later_ran);
}

TEST(JobLaneTest, DestructionRunsTheQueuedJobs) {
  std::atomic<int> finished{0};
  {
    JobLane lane(/*own_thread=*/true);
    for (int i = 0; i < 5; ++i) {
      lane.Submit([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        finished.fetch_add(1);
      });
    }
  }
  EXPECT_EQ(finished.load(), 5);
}

}  // namespace
}  // namespace uavrecon::mission::internal
