#include "sim/spec/advice.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/spec/defaults.h"

namespace uavrecon::spec {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

std::string Joined(const std::vector<SpecProblem>& warnings) {
  std::string text;
  for (const auto& w : warnings) text += w.field_path + ": " + w.message + "\n";
  return text;
}

uavrecon::v1::MissionSpec CylinderOf(double radius_m, double height_m) {
  uavrecon::v1::MissionSpec spec = DefaultMissionSpec();
  spec.mutable_scene()->mutable_object()->mutable_cylinder()->set_radius_m(radius_m);
  spec.mutable_scene()->mutable_object()->mutable_cylinder()->set_height_m(height_m);
  return spec;
}

TEST(SpecAdviceTest, TheDefaultSpecAndTheShippedShapesGetNoAdvice) {
  EXPECT_THAT(FindSpecWarnings(DefaultMissionSpec()), IsEmpty());
  for (const auto shape : {uavrecon::v1::CUBOID, uavrecon::v1::DOME}) {
    uavrecon::v1::MissionSpec spec = DefaultMissionSpec();
    spec.mutable_scene()->mutable_object()->set_shape(shape);
    EXPECT_THAT(FindSpecWarnings(spec), IsEmpty()) << uavrecon::v1::ObjectShape_Name(shape);
  }
}

TEST(SpecAdviceTest, ATallObjectNamesTheHelixHeight) {
  const std::string text = Joined(FindSpecWarnings(CylinderOf(1.0, 7.0)));
  EXPECT_THAT(text, HasSubstr("planner.helix_height_m"));
  EXPECT_THAT(text, HasSubstr("the object's top (7.00 m)"));
  EXPECT_THAT(text, HasSubstr("raise planner.helix_height_m to at least 5.63 m"));
}

TEST(SpecAdviceTest, AShortObjectUnderTheThesisHelixNamesTheFirstFlight) {
  uavrecon::v1::MissionSpec spec = CylinderOf(1.0, 1.0);
  EXPECT_THAT(FindSpecWarnings(spec), IsEmpty());  // the size-free first flight adapts
  spec.mutable_planner()->set_first_flight(uavrecon::v1::THESIS_HELIX);
  const std::string text = Joined(FindSpecWarnings(spec));
  EXPECT_THAT(text, HasSubstr("lower planner.helix_height_m"));
  EXPECT_THAT(text, HasSubstr("or set planner.first_flight to SIZE_FREE"));
  spec.mutable_planner()->set_strategy(uavrecon::v1::HELIX);  // the baseline knows the size
  EXPECT_THAT(Joined(FindSpecWarnings(spec)), ::testing::Not(HasSubstr("first_flight")));
}

TEST(SpecAdviceTest, AWideObjectOrAFarOneNamesThePolarRadius) {
  std::string text = Joined(FindSpecWarnings(CylinderOf(2.8, 3.0)));
  EXPECT_THAT(text, HasSubstr("planner.polar_radius_m: 4.00 m leaves 1.20 m"));
  EXPECT_THAT(text, HasSubstr("raise planner.polar_radius_m to about 5.80 m"));
  uavrecon::v1::MissionSpec far = CylinderOf(1.0, 3.0);
  far.mutable_planner()->set_polar_radius_m(6.0);  // 5 m from the object, past 4.4 m
  text = Joined(FindSpecWarnings(far));
  EXPECT_THAT(text, HasSubstr("beyond SLAM's close stereo depth"));
}

TEST(SpecAdviceTest, AMeshWithoutAnInspectorGetsNoAdvice) {
  uavrecon::v1::MissionSpec spec = DefaultMissionSpec();
  spec.mutable_scene()->mutable_object()->set_shape(uavrecon::v1::MESH);
  spec.mutable_scene()->mutable_object()->mutable_mesh()->set_path("missing.obj");
  EXPECT_THAT(FindSpecWarnings(spec), IsEmpty());
}

}  // namespace
}  // namespace uavrecon::spec
