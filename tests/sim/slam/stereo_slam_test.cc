// The SLAM pipeline on rendered sequences, asserted against ground truth.
#include "sim/slam/stereo_slam.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "gtest/gtest.h"
#include "sim/spec/defaults.h"
#include "tests/sim/slam/sequence.h"

namespace uavrecon::slam {
namespace {

using testing::HelixBodyPoses;
using testing::HelixOptions;
using testing::MakeRig;
using testing::RunResult;
using testing::RunSequence;

constexpr int kHelixFrames = 314;  // one turn at 0.2 rad/s, 10 Hz

struct Shared {
  testing::Rig rig;
  RunResult run;  // double helix: frames [0, 314) up, [314, 628) down
};

// The double helix runs once per test binary (in memory) and serves several tests: its up leg
// is the reference helix. Null when it could not be set up (the test that first asked failed,
// saying why).
const Shared* DoubleHelix() {
  static const Shared* shared = []() -> const Shared* {
    auto* s = new Shared;
    MakeRig(spec::DefaultMissionSpec(), &s->rig);
    if (::testing::Test::HasFatalFailure()) return nullptr;
    HelixOptions o;
    o.frames = kHelixFrames;
    o.double_helix = true;
    RunSequence(s->rig, HelixBodyPoses(o), o.rate_hz, &s->run, nullptr, kHelixFrames - 1);
    if (::testing::Test::HasFatalFailure()) return nullptr;
    return s;
  }();
  return shared;
}

double PositionError_m(const RunResult& run, size_t i) {
  return (run.frames[i].T_world_camera.translation() - run.true_T_world_camera[i].translation())
      .norm();
}

// Bounds with margin over seeds (issue 16): the texture and image noise follow the spec's seed,
// and over seeds 1-6 this helix's ATE is 1.51, 2.92, 1.36, 1.23, 2.02 and 1.52 cm (seed 1 is
// the default; docs/slam.md). 2 cm held for four of them, so it was a property of seed 1, not
// of the SLAM: the bound is the worst of the six plus a third.
TEST(StereoSlamTest, ReferenceHelixAteBelowFourCentimetres) {
  const Shared* shared = DoubleHelix();
  ASSERT_NE(shared, nullptr);
  const RunResult& run = shared->run;
  ASSERT_GE(run.frames.size(), static_cast<size_t>(kHelixFrames));
  int lost = 0;
  double sum = 0, worst = 0;
  for (int i = 0; i < kHelixFrames; ++i) {
    if (!run.frames[i].pose_valid()) {
      ++lost;
      continue;
    }
    const double e = PositionError_m(run, i);
    sum += e * e;
    worst = std::max(worst, e);
  }
  const double rmse = std::sqrt(sum / std::max(1, kHelixFrames - lost));
  std::printf("helix: ATE RMSE %.4f m, worst %.4f m, lost %d, map points %zu\n", rmse, worst, lost,
              run.snapshot_points.size());
  EXPECT_EQ(lost, 0);
  EXPECT_LE(rmse, 0.04);
  RecordProperty("ate_rmse_m", std::to_string(rmse));
}

// Over seeds 1-6: median 4.8-7.0 mm, p95 2.99-3.40 cm, beyond 10 cm 0.60-0.78%.
TEST(StereoSlamTest, MapPointsLieOnTheTrueSurface) {
  ASSERT_NE(DoubleHelix(), nullptr);
  const Shared& shared = *DoubleHelix();
  const auto& points = shared.run.snapshot_points;
  ASSERT_GT(points.size(), 2000u);
  std::vector<double> d;
  for (const auto& p : points) d.push_back(testing::SurfaceDistance_m(*shared.rig.scene, p.position_world_m));
  std::sort(d.begin(), d.end());
  const double median = d[d.size() / 2], p95 = d[d.size() * 95 / 100];
  const double far_share =
      static_cast<double>(d.end() - std::upper_bound(d.begin(), d.end(), 0.10)) / d.size();
  std::printf("map: %zu points, median %.4f m, p95 %.4f m, > 10 cm %.2f%%\n", d.size(), median,
              p95, 100 * far_share);
  EXPECT_LE(median, 0.01);
  EXPECT_LE(p95, 0.05);
  EXPECT_LT(far_share, 0.02);
  RecordProperty("median_surface_distance_m", std::to_string(median));
}

struct SurfaceStats {
  size_t n = 0;
  double median = 0, p95 = 0, far_share = 0;
};

SurfaceStats SurfaceDistances(const world::Scene& scene, const std::vector<Eigen::Vector3d>& ps) {
  SurfaceStats s;
  std::vector<double> d;
  for (const auto& p : ps) d.push_back(testing::SurfaceDistance_m(scene, p));
  std::sort(d.begin(), d.end());
  s.n = d.size();
  if (d.empty()) return s;
  s.median = d[d.size() / 2];
  s.p95 = d[d.size() * 95 / 100];
  s.far_share = static_cast<double>(d.end() - std::upper_bound(d.begin(), d.end(), 0.10)) / d.size();
  return s;
}

// ORB-SLAM VI-C: the points triangulated between keyframes are as accurate as the map must be,
// and they include points beyond the stereo close depth (4.4 m), which no single stereo frame
// maps (depth in the keyframe that made them). Over seeds 1-6: 418-497 triangulated points,
// median 5.6-8.3 mm, p95 3.7-5.9 cm, beyond 10 cm 0.80-1.92%, 28-50 made beyond 4.4 m (a
// p95 bound of 5 cm and a 2% share held for seed 1 only).
TEST(StereoSlamTest, KeyframeTriangulationAddsAccuratePointsBeyondStereoDepth) {
  ASSERT_NE(DoubleHelix(), nullptr);
  const Shared& shared = *DoubleHelix();
  const double close_depth_m =
      shared.rig.spec.slam().max_depth_baselines() * shared.rig.camera.baseline_m;
  std::vector<Eigen::Vector3d> triangulated, beyond;
  for (const auto& p : shared.run.snapshot_points) {
    if (p.origin != MapPointOrigin::kTriangulated) continue;
    triangulated.push_back(p.position_world_m);
    if (p.first_depth_m > close_depth_m) {
      beyond.push_back(p.position_world_m);
    }
  }
  const SurfaceStats all = SurfaceDistances(*shared.rig.scene, triangulated);
  const SurfaceStats far = SurfaceDistances(*shared.rig.scene, beyond);
  std::printf("triangulated: %zu of %zu points, median %.4f m, p95 %.4f m, > 10 cm %.2f%%;"
              " %zu made beyond %.1f m depth: median %.4f m, p95 %.4f m, > 10 cm %.2f%%\n",
              all.n, shared.run.snapshot_points.size(), all.median, all.p95, 100 * all.far_share,
              far.n, close_depth_m, far.median, far.p95, 100 * far.far_share);
  EXPECT_GT(all.n, shared.run.snapshot_points.size() / 20);
  EXPECT_LE(all.median, 0.01);
  EXPECT_LE(all.p95, 0.075);
  EXPECT_LT(all.far_share, 0.03);
  EXPECT_GT(far.n, 20u);
}

// The same 100 helix frames with and without keyframe triangulation: it adds points (some
// beyond the stereo depth, which stereo alone never maps) and keeps the ATE within bound.
TEST(StereoSlamTest, KeyframeTriangulationMattersOnTheHelix) {
  testing::Rig rig;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec::DefaultMissionSpec(), &rig));
  HelixOptions o;
  o.frames = 100;
  const auto poses = HelixBodyPoses(o);
  StereoSlamOptions off;
  off.triangulate_with_keyframes = false;
  RunResult without;
  ASSERT_NO_FATAL_FAILURE(RunSequence(rig, poses, o.rate_hz, &without, nullptr, -1, nullptr, off));
  RunResult with;
  ASSERT_NO_FATAL_FAILURE(RunSequence(rig, poses, o.rate_hz, &with));
  const double close_depth_m = rig.spec.slam().max_depth_baselines() * rig.camera.baseline_m;
  auto count = [&](const RunResult& run, int* triangulated, int* beyond) {
    *triangulated = *beyond = 0;
    for (const auto& p : run.map_points) {
      *triangulated += p.origin == MapPointOrigin::kTriangulated ? 1 : 0;
      *beyond += p.first_depth_m > close_depth_m;
    }
  };
  int tri_without, beyond_without, tri_with, beyond_with;
  count(without, &tri_without, &beyond_without);
  count(with, &tri_with, &beyond_with);
  std::printf("100 helix frames without / with triangulation: %zu / %zu map points (%d / %d"
              " triangulated, %d / %d made beyond %.1f m depth), ATE RMSE %.4f / %.4f m\n",
              without.map_points.size(), with.map_points.size(), tri_without, tri_with,
              beyond_without, beyond_with, close_depth_m, testing::PositionRmse_m(without),
              testing::PositionRmse_m(with));
  EXPECT_EQ(tri_without, 0);
  EXPECT_EQ(beyond_without, 0);
  EXPECT_GT(with.map_points.size(), without.map_points.size());
  // Over seeds 1-6: 137-184 triangulated, 6-16 beyond the stereo depth, ATE 0.88-1.23 cm.
  EXPECT_GE(tri_with, 100);
  EXPECT_GE(beyond_with, 3);
  EXPECT_LE(testing::PositionRmse_m(with), 0.02);
}

TEST(StereoSlamTest, DoubleHelixMapGrowsLittleOnTheWayDown) {
  const Shared* shared = DoubleHelix();
  ASSERT_NE(shared, nullptr);
  const RunResult& run = shared->run;
  ASSERT_EQ(run.frames.size(), static_cast<size_t>(2 * kHelixFrames));
  const int first = run.map_size_after_frame[0];
  const int up = run.map_size_after_frame[kHelixFrames - 1];
  const int down = run.map_size_after_frame.back();
  int lost = 0;
  double worst = 0;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    if (!run.frames[i].pose_valid()) {
      ++lost;
      continue;
    }
    worst = std::max(worst, PositionError_m(run, i));
  }
  std::printf("double helix: map %d after the first frame, %d after the way up, %d at the end;"
              " lost %d, worst error %.4f m\n", first, up, down, lost, worst);
  EXPECT_GT(up, 2 * first);
  EXPECT_LT(down, 1.3 * up);
  EXPECT_EQ(lost, 0);
}

// Glass is nearly uniform: whatever tracking reports as OK must still be right.
TEST(StereoSlamTest, FeaturePoorGlassNeverReportsAWrongPoseAsOk) {
  auto spec = spec::DefaultMissionSpec();
  spec.mutable_scene()->mutable_texture()->set_kind(uavrecon::v1::GLASS);
  testing::Rig rig;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &rig));
  HelixOptions o;
  o.frames = 80;
  RunResult run;
  ASSERT_NO_FATAL_FAILURE(RunSequence(rig, HelixBodyPoses(o), o.rate_hz, &run));
  int valid = 0, wrong = 0;
  double worst = 0;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    if (!run.frames[i].pose_valid()) continue;
    ++valid;
    const double e = PositionError_m(run, i);
    worst = std::max(worst, e);
    if (e > 0.5) ++wrong;
  }
  std::printf("glass: %d of %zu frames with a pose, worst error %.3f m, map points %zu\n", valid,
              run.frames.size(), worst, run.map_points.size());
  EXPECT_EQ(wrong, 0);
}

// The mission case that once broke the rule above: 320x240, the camera climbing from 0.45 to
// 1.95 m on half a turn around the glass cylinder (as the mission's initial helix). The
// silhouette of the glass against the horizon makes corners that are no fixed 3D point; with
// little else on the object they bent the pose, and it drifted 1.2 m while reported OK
// (before the close-inlier rule: 0.33 m at 17 s, 1.2 m at 24 s on the mission's frames).
// The rule bounds the drift, it does not remove it: over seeds 1-6 the worst error of a pose
// reported OK is 0.49, 0.57, 0.49, 0.72, 0.56 and 0.45 m before tracking gives up (issue 16;
// the 0.5 m this test once required held for seeds 1, 3 and 6 only). This guards the 1.2 m
// failure; the rest is an open weakness of tracking on feature-poor views (docs/slam.md).
TEST(StereoSlamTest, FeaturePoorGlassOnAClimbAtLowResolutionNeverDriftsAMetreWhileOk) {
  auto spec = spec::DefaultMissionSpec();
  spec.mutable_scene()->mutable_texture()->set_kind(uavrecon::v1::GLASS);
  spec.mutable_camera()->set_width_px(320);
  spec.mutable_camera()->set_height_px(240);
  testing::Rig rig;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &rig));
  HelixOptions o;
  o.radius_m = 3.9;
  o.frames = 160;
  o.z_start_m = 0.45;
  o.z_end_m = 1.95;
  RunResult run;
  ASSERT_NO_FATAL_FAILURE(RunSequence(rig, HelixBodyPoses(o), o.rate_hz, &run));
  int valid = 0, wrong = 0, first_lost = -1;
  double worst = 0;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    if (!run.frames[i].pose_valid()) {
      if (first_lost < 0) first_lost = static_cast<int>(i);
      continue;
    }
    ++valid;
    const double e = PositionError_m(run, i);
    worst = std::max(worst, e);
    if (e > 1.0) ++wrong;
  }
  std::printf("glass climb at 320x240: %d of %zu frames with a pose, first lost %d, worst error"
              " %.3f m, map points %zu\n", valid, run.frames.size(), first_lost, worst,
              run.map_points.size());
  EXPECT_EQ(wrong, 0);
}

// Frames 60..79 (2 s) never reach the SLAM; it must recover within 10 frames (1 s).
TEST(StereoSlamTest, RecoversWithinOneSecondAfterTwoSecondsOfDroppedFrames) {
  testing::Rig rig;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec::DefaultMissionSpec(), &rig));
  HelixOptions o;
  o.frames = 120;
  RunResult run;
  ASSERT_NO_FATAL_FAILURE(RunSequence(rig, HelixBodyPoses(o), o.rate_hz, &run, [](int i) { return i >= 60 && i < 80; }));
  ASSERT_EQ(run.frames.size(), 100u);
  for (int i = 0; i < 60; ++i) ASSERT_TRUE(run.frames[i].pose_valid()) << i;
  int recovered_after = -1;
  for (int k = 60; k < 100; ++k) {
    if (run.frames[k].pose_valid()) {
      recovered_after = k - 60;
      break;
    }
  }
  ASSERT_GE(recovered_after, 0) << "never recovered";
  EXPECT_LT(recovered_after, 10);
  double worst = 0;
  int valid_after = 0;
  for (int k = 60; k < 100; ++k) {
    if (!run.frames[k].pose_valid()) continue;
    ++valid_after;
    worst = std::max(worst, PositionError_m(run, k));
  }
  std::printf("relocalisation: recovered %d frames after the gap (state %d), worst error after"
              " %.4f m\n", recovered_after, run.frames[60 + recovered_after].state, worst);
  EXPECT_LT(worst, 0.05);
  EXPECT_GE(valid_after, 30);
}

// The vehicle turns back during a 2 s gap, so the constant-velocity guess is wrong and the
// pose must come from PnP RANSAC against keyframes (the reference keyframe first, then
// global relocalisation).
TEST(StereoSlamTest, RelocalisesAfterAGapWithAnUnexpectedMotion) {
  testing::Rig rig;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec::DefaultMissionSpec(), &rig));
  HelixOptions o;
  o.frames = 60;
  std::vector<Eigen::Isometry3d> poses = HelixBodyPoses(o);
  const std::vector<Eigen::Isometry3d> helix = poses;
  poses.resize(120);
  for (int i = 60; i < 120; ++i) poses[i] = helix[std::max(0, 50 - (i - 80))];
  RunResult run;
  ASSERT_NO_FATAL_FAILURE(RunSequence(rig, poses, o.rate_hz, &run, [](int i) { return i >= 60 && i < 80; }));
  ASSERT_EQ(run.frames.size(), 100u);
  int first = -1, relocalized = 0;
  double worst = 0;
  for (int k = 60; k < 100; ++k) {
    if (!run.frames[k].pose_valid()) continue;
    if (first < 0) first = k - 60;
    relocalized += run.frames[k].state == uavrecon::v1::RELOCALIZED ? 1 : 0;
    worst = std::max(worst, PositionError_m(run, k));
    if (PositionError_m(run, k) > 0.05) {
      std::printf("  frame %d state %d error %.3f m inliers %d\n", k, run.frames[k].state,
                  PositionError_m(run, k), run.frames[k].tracked_inliers);
    }
  }
  std::printf("turn-back relocalisation: first pose %d frames after the gap, %d relocalised"
              " frames, worst error %.4f m\n", first, relocalized, worst);
  ASSERT_GE(first, 0);
  EXPECT_LT(first, 10);
  EXPECT_LT(worst, 0.05);
}

TEST(StereoSlamTest, SameFramesGiveTheSameMapBitForBit) {
  testing::Rig rig;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec::DefaultMissionSpec(), &rig));
  HelixOptions o;
  o.frames = 40;
  const auto poses = HelixBodyPoses(o);
  RunResult a;
  ASSERT_NO_FATAL_FAILURE(RunSequence(rig, poses, o.rate_hz, &a));
  RunResult b;
  ASSERT_NO_FATAL_FAILURE(RunSequence(rig, poses, o.rate_hz, &b));
  ASSERT_EQ(a.map_points.size(), b.map_points.size());
  ASSERT_GT(a.map_points.size(), 500u);
  for (size_t i = 0; i < a.map_points.size(); ++i) {
    EXPECT_EQ(a.map_points[i].id, b.map_points[i].id);
    EXPECT_EQ(0, std::memcmp(a.map_points[i].position_world_m.data(),
                             b.map_points[i].position_world_m.data(), 3 * sizeof(double)));
    EXPECT_EQ(a.map_points[i].descriptor, b.map_points[i].descriptor);
    EXPECT_EQ(a.map_points[i].found, b.map_points[i].found);
  }
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    EXPECT_EQ(0, std::memcmp(a.frames[i].T_world_camera.data(), b.frames[i].T_world_camera.data(),
                             16 * sizeof(double)));
  }
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
}

// Without texture there is nothing to initialise from; once tracking, a textureless frame is
// LOST and carries no pose, and tracking comes back on the next good frame.
TEST(StereoSlamTest, TexturelessFramesAreNotInitializedOrLostWithoutAPose) {
  testing::Rig rig;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec::DefaultMissionSpec(), &rig));
  const auto poses = HelixBodyPoses(HelixOptions{});
  auto slam = StereoSlam::Create(rig.spec.slam(), rig.camera,
                                 poses[0] * rig.renderer->T_body_camera());
  ASSERT_TRUE(slam.ok());
  const cv::Mat grey(rig.camera.height_px, rig.camera.width_px, CV_8UC1, cv::Scalar(128));
  FrameResult r = (*slam)->Track(grey, grey, 0.0);
  EXPECT_EQ(r.state, uavrecon::v1::NOT_INITIALIZED);
  EXPECT_FALSE(r.pose_valid());
  EXPECT_EQ((*slam)->num_map_points(), 0);

  camera::StereoFrame frame;
  rig.renderer->RenderStereo(poses[0], 0.1, 0, false, &frame);
  r = (*slam)->Track(frame.left, frame.right, 0.1);
  EXPECT_EQ(r.state, uavrecon::v1::OK);
  EXPECT_GT((*slam)->num_map_points(), 150);
  r = (*slam)->Track(grey, grey, 0.2);
  EXPECT_EQ(r.state, uavrecon::v1::LOST);
  EXPECT_FALSE(r.pose_valid());
  EXPECT_TRUE(r.T_world_camera.matrix().isIdentity());
  rig.renderer->RenderStereo(poses[2], 0.3, 2, false, &frame);
  r = (*slam)->Track(frame.left, frame.right, 0.3);
  ASSERT_TRUE(r.pose_valid());
  EXPECT_EQ(r.state, uavrecon::v1::RELOCALIZED);
  EXPECT_LT((r.T_world_camera.translation() -
             (poses[2] * rig.renderer->T_body_camera()).translation()).norm(), 0.02);
}

TEST(StereoSlamTest, RejectsUnusableSpecsAndCameras) {
  auto spec = spec::DefaultMissionSpec().slam();
  StereoCameraModel camera{640, 480, 381.0, 381.0, 319.5, 239.5, 0.11};
  EXPECT_TRUE(StereoSlam::Create(spec, camera, Eigen::Isometry3d::Identity()).ok());
  StereoCameraModel no_baseline = camera;
  no_baseline.baseline_m = 0;
  EXPECT_EQ(StereoSlam::Create(spec, no_baseline, Eigen::Isometry3d::Identity()).status().code(),
            absl::StatusCode::kInvalidArgument);
  spec.set_pyramid_scale_factor(1.0);
  EXPECT_EQ(StereoSlam::Create(spec, camera, Eigen::Isometry3d::Identity()).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace uavrecon::slam

