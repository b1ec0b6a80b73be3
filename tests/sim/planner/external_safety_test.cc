#include "sim/planner/external_safety.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/spec/defaults.h"

namespace uavrecon::planner {
namespace {

namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

v1::PlannerView View(double x, double y, double z) {
  v1::PlannerView view;
  view.mutable_position_m()->set_x(x);
  view.mutable_position_m()->set_y(y);
  view.mutable_position_m()->set_z(z);
  return view;
}

v1::ExternalPlannerSpec Rules() { return spec::DefaultMissionSpec().planner().external(); }

TEST(ExternalSafetyTest, DistanceToASegmentClampsToItsEnds) {
  const Eigen::Vector3d a(0, 0, 0), b(2, 0, 0);
  EXPECT_DOUBLE_EQ(DistanceToSegment_m({1, 1, 0}, a, b), 1.0);
  EXPECT_DOUBLE_EQ(DistanceToSegment_m({3, 0, 0}, a, b), 1.0);
  EXPECT_DOUBLE_EQ(DistanceToSegment_m({-1, 0, 0}, a, b), 1.0);
  EXPECT_DOUBLE_EQ(DistanceToSegment_m({5, 4, 0}, a, a), std::hypot(5.0, 4.0));
}

TEST(ExternalSafetyTest, AViewInsideTheEnvelopeAndClearOfTheMapIsAccepted) {
  const std::vector<Eigen::Vector3d> points = {{0, 0, 1}, {0.5, 0, 1}};
  EXPECT_EQ(RefuseView({4, 0, 1}, View(0, 4, 1), points, Rules()), std::nullopt);
}

TEST(ExternalSafetyTest, ALegPassingTheMapWithinTheStandoffIsRefusedNamingThePoint) {
  const std::vector<Eigen::Vector3d> points = {{0, 0, 1}};
  const auto reason = RefuseView({4, 0, 1}, View(-4, 0.5, 1), points, Rules());
  ASSERT_TRUE(reason.has_value());
  EXPECT_THAT(*reason, HasSubstr("mapped point (0.00, 0.00, 1.00)"));
  EXPECT_THAT(*reason, HasSubstr("below planner.external.min_standoff_m 1"));
}

TEST(ExternalSafetyTest, TheEnvelopeDwellPitchAndFinitenessAreChecked) {
  EXPECT_THAT(*RefuseView({4, 0, 1}, View(4, 0, 0.1), {}, Rules()), HasSubstr("min_z_m"));
  EXPECT_THAT(*RefuseView({4, 0, 1}, View(11, 0, 1), {}, Rules()),
              HasSubstr("max_horizontal_distance_m"));
  v1::PlannerView bad = View(4, 0, 1);
  bad.set_dwell_s(-1);
  EXPECT_THAT(*RefuseView({4, 0, 1}, bad, {}, Rules()), HasSubstr("dwell_s -1"));
  bad = View(4, 0, 1);
  bad.set_pitch_deg(60);
  EXPECT_THAT(*RefuseView({4, 0, 1}, bad, {}, Rules()), HasSubstr("pitch_deg 60"));
  bad = View(4, 0, 1);
  bad.set_yaw_deg(1e300);
  EXPECT_THAT(*RefuseView({4, 0, 1}, bad, {}, Rules()), HasSubstr("yaw_deg"));
  v1::PlannerView unwrapped = View(4, 0, 1);
  unwrapped.set_yaw_deg(-540.0);  // a heading a turn and a half away is still a heading
  EXPECT_EQ(RefuseView({4, 0, 1}, unwrapped, {}, Rules()), std::nullopt);
  bad = View(std::nan(""), 0, 1);
  EXPECT_THAT(*RefuseView({4, 0, 1}, bad, {}, Rules()), HasSubstr("finite"));
}

TEST(ExternalSafetyTest, OnlyConfirmedPointsInsideTheCropBoxCount) {
  v1::PlannerSpec spec = spec::DefaultMissionSpec().planner();
  const std::vector<MapPoint> map = {{Eigen::Vector3f(0, 0, 1), 2},      // the object
                                     {Eigen::Vector3f(1, 0, 0.01f), 2},  // the ground
                                     {Eigen::Vector3f(8, 0, 1), 2},      // beyond the cylinder
                                     {Eigen::Vector3f(3, 0, 4), 1}};     // seen by one keyframe
  const std::vector<Eigen::Vector3d> points = StandoffPoints(map, spec);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0], Eigen::Vector3d(0, 0, 1));
  spec.set_map_source(v1::DENSE);  // dense points carry no keyframe count: every one is kept
  EXPECT_EQ(StandoffPoints(map, spec).size(), 2u);
}

}  // namespace
}  // namespace uavrecon::planner
