#include "server/planner_link/planner_slot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace uavrecon::server {
namespace {

namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

v1::ExternalPlannerSpec Timeouts(double connect_s, double answer_s) {
  v1::ExternalPlannerSpec rules;
  rules.set_connect_timeout_s(connect_s);
  rules.set_answer_timeout_s(answer_s);
  return rules;
}

TEST(PlannerSlotTest, OpenWaitsForTheAttachAndTimesOutNamingTheSetting) {
  PlannerSlot slot("m", Timeouts(0.2, 1.0), nullptr);
  absl::StatusOr<std::string> opened = slot.Open({});
  EXPECT_EQ(opened.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_THAT(std::string(opened.status().message()),
              HasSubstr("planner.external.connect_timeout_s"));
}

TEST(PlannerSlotTest, AnObservationIsCarriedOutAndItsAnswerBack) {
  PlannerSlot slot("m", Timeouts(5.0, 5.0), nullptr);
  std::thread planner([&slot] {
    ASSERT_TRUE(slot.Attach("p", nullptr).ok());
    std::optional<v1::MissionMessage> session = slot.NextForPlanner({});
    ASSERT_TRUE(session.has_value() && session->has_session());
    std::optional<v1::MissionMessage> observation = slot.NextForPlanner({});
    ASSERT_TRUE(observation.has_value() && observation->has_observation());
    v1::PlannerAnswer answer;
    answer.set_tick(observation->observation().tick());
    answer.mutable_keep_going();
    slot.Answer(answer);
  });
  absl::StatusOr<std::string> name = slot.Open({});
  ASSERT_TRUE(name.ok()) << name.status();
  EXPECT_EQ(*name, "p");
  v1::PlannerObservation observation;
  observation.set_tick(3);
  absl::StatusOr<v1::PlannerAnswer> answer = slot.Exchange(observation);
  planner.join();
  ASSERT_TRUE(answer.ok()) << answer.status();
  EXPECT_EQ(answer->tick(), 3);
}

TEST(PlannerSlotTest, ALatePlannerTimesOutAndADetachedOneIsUnavailable) {
  PlannerSlot slot("m", Timeouts(5.0, 0.2), nullptr);
  ASSERT_TRUE(slot.Attach("p", nullptr).ok());
  ASSERT_TRUE(slot.Open({}).ok());
  absl::StatusOr<v1::PlannerAnswer> late = slot.Exchange({});
  EXPECT_EQ(late.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_THAT(std::string(late.status().message()), HasSubstr("planner.external.answer_timeout_s"));
  slot.Detach("the planner disconnected");
  absl::StatusOr<v1::PlannerAnswer> gone = slot.Exchange({});
  EXPECT_EQ(gone.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(gone.status().message(), "the planner disconnected");
}

TEST(PlannerSlotTest, OnePlannerMayAttachOnceAndNoneAfterTheEnd) {
  PlannerSlot slot("m", Timeouts(5.0, 5.0), nullptr);
  ASSERT_TRUE(slot.Attach("first", nullptr).ok());
  EXPECT_EQ(slot.Attach("second", nullptr).code(), absl::StatusCode::kAlreadyExists);
  PlannerSlot ended("n", Timeouts(5.0, 5.0), nullptr);
  ended.Close({});
  EXPECT_EQ(ended.Attach("late", nullptr).code(), absl::StatusCode::kFailedPrecondition);
}

TEST(PlannerSlotTest, ACancelledMissionStopsWaiting) {
  std::atomic<bool> cancelled{false};
  PlannerSlot slot("m", Timeouts(60.0, 60.0), [&cancelled] { return cancelled.load(); });
  std::thread canceller([&cancelled] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    cancelled.store(true);
  });
  absl::StatusOr<std::string> opened = slot.Open({});
  canceller.join();
  EXPECT_EQ(opened.status().code(), absl::StatusCode::kCancelled);
}

TEST(PlannerSlotTest, TheClosingIsTheLastMessage) {
  PlannerSlot slot("m", Timeouts(5.0, 5.0), nullptr);
  ASSERT_TRUE(slot.Attach("p", nullptr).ok());
  v1::PlannerClosing closing;
  closing.set_state(v1::Mission::SUCCEEDED);
  slot.Close(closing);
  std::optional<v1::MissionMessage> last = slot.NextForPlanner({});
  ASSERT_TRUE(last.has_value() && last->has_closing());
  EXPECT_EQ(last->closing().state(), v1::Mission::SUCCEEDED);
  EXPECT_FALSE(slot.NextForPlanner({}).has_value());
}

}  // namespace
}  // namespace uavrecon::server
