// Issue 24's tests of the known-model baseline before flight: on the reference cylinder the set
// cover sees >= 99% of the true surface with the views it plans (re-checked by the ray casting),
// the tour it flies keeps clear of the object, and a mesh object works the same way.
#include "sim/known_model/known_model_plan.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <span>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "sim/camera/renderer.h"
#include "sim/mission/cloud_evaluation.h"
#include "sim/planner/known_model_planner.h"
#include "sim/spec/defaults.h"
#include "sim/world/revolved_mesh.h"

namespace uavrecon::known_model {
namespace {
namespace v1 = ::uavrecon::v1;

TEST(GreedySetCoverTest, PicksTheLargestNewGainFirstAndStopsAtTheTarget) {
  // Items 0..9. Candidate 1 holds most; 2 then adds the most unseen; 0 is dominated.
  auto seeing = [](std::vector<std::vector<int>> items) {
    std::vector<planner::CoverageView> views(items.size());
    for (size_t i = 0; i < items.size(); ++i) views[i].visible = std::move(items[i]);
    return views;
  };
  const std::vector<planner::CoverageView> visible = seeing({{0, 1}, {0, 1, 2, 3, 4, 5}, {5, 6, 7, 8}, {8, 9}});
  const SetCover all = GreedySetCover(visible, 10, 10, 1, 10);
  EXPECT_EQ(all.picked, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(all.new_gain, (std::vector<int>{6, 3, 1}));
  EXPECT_EQ(all.covered_after, (std::vector<int>{6, 9, 10}));
  EXPECT_EQ(GreedySetCover(visible, 10, 9, 1, 10).picked, (std::vector<int>{1, 2}));  // target reached
  EXPECT_EQ(GreedySetCover(visible, 10, 10, 2, 10).picked, (std::vector<int>{1, 2}));  // 3 adds only 1
  EXPECT_EQ(GreedySetCover(visible, 10, 10, 1, 1).picked, (std::vector<int>{1}));     // max picks
  // Ties go to the lower index.
  EXPECT_EQ(GreedySetCover(seeing({{0}, {1}}), 2, 1, 1, 5).picked, (std::vector<int>{0}));
  // After candidates already flown: their items count as seen.
  const SetCover rest = GreedySetCover(visible, 10, 10, 1, 10, std::vector<int>{2});
  EXPECT_EQ(rest.picked, (std::vector<int>{1, 3}));
  EXPECT_EQ(rest.covered_after, (std::vector<int>{9, 10}));
}

struct Planned {
  std::unique_ptr<world::Scene> scene;
  std::vector<Eigen::Vector3f> points_m;
  std::vector<Eigen::Vector3f> normals;
  planner::PlannerCamera camera;
  KnownModelPlan plan;
};

// The camera as the mission hands it to the planner (model and mount).
planner::PlannerCamera CameraOf(const v1::MissionSpec& spec, const world::Scene& scene) {
  auto renderer = camera::StereoRenderer::Create(spec.camera(), &scene, spec.seed()).value();
  planner::PlannerCamera camera;
  camera.model = renderer->intrinsics();
  camera.T_body_camera = renderer->T_body_camera();
  return camera;
}

// The plan a mission of `spec` makes (as sim/mission/mission_loop.cc does).
Planned PlanFor(const v1::MissionSpec& spec, const std::filesystem::path& base_dir = {}) {
  Planned out;
  out.scene = std::move(world::Scene::Create(spec.scene(), spec.seed(), base_dir).value());
  world::SurfaceSamples inside =
      mission::CropSamplesForEvaluation(mission::MissionGroundTruth(spec, *out.scene), spec.planner());
  out.points_m = std::move(inside.points_m);
  out.normals = std::move(inside.normals);
  out.camera = CameraOf(spec, *out.scene);
  const auto& start = spec.vehicle().start_pose();
  auto plan = PlanKnownModelCoverage(spec, *out.scene, out.points_m, out.normals, out.camera,
                                     Eigen::Vector3d(start.position_m().x(), start.position_m().y(), start.position_m().z()),
                                     start.yaw_deg() * M_PI / 180.0);
  EXPECT_TRUE(plan.ok()) << plan.status();
  if (plan.ok()) out.plan = std::move(*plan);
  return out;
}

v1::MissionSpec KnownModelSpec() {
  v1::MissionSpec spec = spec::DefaultMissionSpec();
  spec.mutable_planner()->set_strategy(v1::KNOWN_MODEL_COVERAGE);
  return spec;
}

// The share of `planned.points_m` that the tour's first `views` views (all when -1) see, by the
// ray casting alone.
double TourCoverage(const Planned& planned, const v1::MissionSpec& spec, int views = -1) {
  std::vector<char> seen(planned.points_m.size(), 0);
  const auto& tour = planned.plan.tour.views;
  for (const planner::CoverageView& view : std::span(tour).first(views < 0 ? tour.size() : views)) {
    for (const int i : VisibleSamples(*planned.scene, planned.points_m, planned.normals, planned.camera.model,
                                      planner::CameraPoseOfView(view.view, planned.camera), VisibilityOptionsOf(spec))) {
      seen[i] = 1;
    }
  }
  return static_cast<double>(std::count(seen.begin(), seen.end(), 1)) / planned.points_m.size();
}

// The closest the whole flight (take-off, tour, return) comes to the object's surface.
double ClosestApproach_m(const Planned& planned, const v1::MissionSpec& spec) {
  const auto& start = spec.vehicle().start_pose();
  const Eigen::Vector3d start_m(start.position_m().x(), start.position_m().y(), start.position_m().z());
  auto flight = planner::KnownModelPlanner::Create(spec.planner(), start_m, start.yaw_deg() * M_PI / 180.0, 0.0,
                                                   planned.plan.tour);
  EXPECT_TRUE(flight.ok()) << flight.status();
  if (!flight.ok()) return 0.0;
  double closest_m = std::numeric_limits<double>::infinity();
  for (double t_s = 0.0; t_s < 2000.0 && !(*flight)->done(); t_s += 0.1) {
    const Eigen::Vector3d position_m = (*flight)->SetpointAt(t_s).position_m;
    closest_m = std::min(closest_m, planned.scene->DistanceToSurface_m(position_m));
    if (std::fmod(t_s, 0.5) < 0.05) (*flight)->Update({t_s, {}, position_m, nullptr});
  }
  EXPECT_TRUE((*flight)->done());
  EXPECT_EQ((*flight)->termination_reason(), v1::PLANNER_DONE);
  return closest_m;
}

TEST(KnownModelPlanTest, TheReferenceCylinderIsCoveredBeforeFlight) {
  const v1::MissionSpec spec = KnownModelSpec();
  const Planned planned = PlanFor(spec);
  const KnownModelPlan& plan = planned.plan;
  const double coverage = TourCoverage(planned, spec);
  std::printf("reference cylinder: %d candidates, %d samples (%d coverable), %zu views (%d to 95%%, %d to 99%%), "
              "planned %.4f, re-cast %.4f, tour %.0f s estimated, first tour %d views by %s (%.0f s)\n",
              plan.candidates, plan.samples, plan.coverable, plan.tour.views.size(), plan.views_to_95,
              plan.views_to_99, plan.tour.planned_coverage, coverage, plan.estimated_tour_time_s, plan.first_tour_views,
              plan.first_tour_rule == FirstTour::kSetCover ? "set cover" : "gain over time", plan.first_tour_time_s);
  EXPECT_EQ(plan.sample_stride, 1);
  EXPECT_EQ(plan.samples, static_cast<int>(planned.points_m.size()));
  EXPECT_GE(plan.tour.planned_coverage, 0.99);
  EXPECT_GE(coverage, 0.99);
  EXPECT_NEAR(coverage, plan.tour.planned_coverage, 1e-12);
  EXPECT_GT(plan.views_to_95, 0);
  EXPECT_LE(plan.views_to_95, plan.views_to_99);
  // The first tour alone reaches 95%.
  EXPECT_GE(TourCoverage(planned, spec, plan.first_tour_views), 0.95);
  // The true object's cylinder: footprint 1 m plus the 3 m standoff; the ring over the top.
  EXPECT_NEAR(plan.tour.polar_radius_m, 4.0, 1e-3);
  EXPECT_NEAR(plan.tour.ring_z_m, 5.5, 1e-3);
  EXPECT_NEAR(plan.tour.ring_radius_m, 1.75, 0.02);
  const double closest_m = ClosestApproach_m(planned, spec);
  std::printf("closest approach %.2f m\n", closest_m);
  EXPECT_GE(closest_m, spec.vehicle().collision_radius_m() + 0.5);
  // first_tour_coverage 0: no first tour, all views ordered as one.
  v1::MissionSpec one_tour = spec;
  one_tour.mutable_planner()->mutable_known_model()->set_first_tour_coverage(0.0);
  const Planned single = PlanFor(one_tour);
  EXPECT_EQ(single.plan.first_tour_views, 0);
  EXPECT_GE(single.plan.tour.planned_coverage, 0.99);
}

TEST(KnownModelPlanTest, AMeshObjectIsCoveredAndItsTourKeepsClear) {
  const std::filesystem::path dir = ::testing::TempDir();
  auto mesh = world::RevolveProfile(world::OverhangNarrowTopProfile(), 96);
  ASSERT_TRUE(mesh.ok());
  ASSERT_TRUE(world::WriteObjFile(*mesh, dir / "overhang.obj").ok());
  v1::MissionSpec spec = KnownModelSpec();
  spec.mutable_scene()->mutable_object()->set_shape(v1::MESH);
  auto* file = spec.mutable_scene()->mutable_object()->mutable_mesh();
  file->set_path("overhang.obj");
  file->set_scale(1.0);
  file->set_rest_on_ground(true);
  const Planned planned = PlanFor(spec, dir);
  const KnownModelPlan& plan = planned.plan;
  const double coverage = TourCoverage(planned, spec);
  std::printf("overhang mesh: %zu views, planned %.4f, re-cast %.4f, coverable %.4f\n", plan.tour.views.size(),
              plan.tour.planned_coverage, coverage, static_cast<double>(plan.coverable) / plan.samples);
  EXPECT_GE(coverage, 0.95);
  EXPECT_NEAR(plan.tour.polar_radius_m, 1.1 + 3.0, 0.05);  // widest part 1.1 m
  const double closest_m = ClosestApproach_m(planned, spec);
  std::printf("closest approach %.2f m\n", closest_m);
  EXPECT_GE(closest_m, spec.vehicle().collision_radius_m() + 0.5);
}

TEST(KnownModelPlanTest, RefusesAnotherStrategyAndAnEmptySurface) {
  v1::MissionSpec spec = spec::DefaultMissionSpec();
  auto scene = world::Scene::Create(spec.scene(), 1).value();
  planner::PlannerCamera camera;
  camera.model.width_px = 640;
  const std::vector<Eigen::Vector3f> one = {{1.0f, 0.0f, 1.0f}};
  auto wrong = PlanKnownModelCoverage(spec, *scene, one, one, camera, Eigen::Vector3d(4, 0, 0), M_PI);
  EXPECT_EQ(wrong.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(wrong.status().message().find("planner.strategy"), std::string::npos);
  spec.mutable_planner()->set_strategy(v1::KNOWN_MODEL_COVERAGE);
  auto empty = PlanKnownModelCoverage(spec, *scene, {}, {}, camera, Eigen::Vector3d(4, 0, 0), M_PI);
  EXPECT_EQ(empty.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(empty.status().message().find("planner.crop_box"), std::string::npos);
}

TEST(KnownModelPlanTest, ACancelStopsTheRayCasting) {
  v1::MissionSpec spec = KnownModelSpec();
  auto scene = world::Scene::Create(spec.scene(), 1).value();
  const planner::PlannerCamera camera = CameraOf(spec, *scene);
  const std::vector<Eigen::Vector3f> points = {{1.0f, 0.0f, 1.0f}};
  const std::vector<Eigen::Vector3f> normals = {{1.0f, 0.0f, 0.0f}};
  int polls = 0;
  auto cancelled = PlanKnownModelCoverage(spec, *scene, points, normals, camera, Eigen::Vector3d(4, 0, 0), M_PI,
                                          [&polls] { return ++polls > 3; });
  EXPECT_EQ(cancelled.status().code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(polls, 5);  // the fourth candidate's poll stopped it, and one more after the loop
}

}  // namespace
}  // namespace uavrecon::known_model
