// Development aid (disabled): repeatability of features between two helix frames.
#include <chrono>
#include <cstdio>

#include "gtest/gtest.h"
#include "sim/slam/tracking.h"
#include "sim/slam/projection_matcher.h"
#include "sim/slam/pose_optimizer.h"
#include "sim/spec/defaults.h"
#include "tests/sim/slam/sequence.h"

namespace uavrecon::slam {
namespace {

TEST(SlamDebug, DISABLED_Repeatability) {
  const testing::Rig rig = testing::MakeRig(spec::DefaultMissionSpec());
  testing::HelixOptions o;
  o.frames = 314;
  const auto poses = testing::HelixBodyPoses(o);
  const OrbExtractor extractor(OrbExtractorOptions{});
  camera::StereoFrame a, b;
  rig.renderer->RenderStereo(poses[0], 0, 0, false, &a);
  const int step = std::getenv("SLAM_STEP") ? std::atoi(std::getenv("SLAM_STEP")) : 1;
  rig.renderer->RenderStereo(poses[step], 0.1, 1, false, &b);
  StageTimings t;
  for (int rep = 0; rep < 3; ++rep) {
    auto s = std::chrono::steady_clock::now();
    OrbFeatures f = extractor.Extract(a.left);
    std::printf("orb one image %.1f ms\n", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s).count());
  }
  Frame fa = BuildStereoFrame(extractor, rig.camera, a.left, a.right, 0, 0, &t);
  std::printf("orb %.1f stereo %.1f\n", t.orb_ms, t.stereo_ms);
  Frame fb = BuildStereoFrame(extractor, rig.camera, b.left, b.right, 0, 1, &t);
  const Eigen::Isometry3d Ta = (poses[0] * rig.renderer->T_body_camera()).inverse();
  const Eigen::Isometry3d Tb = (poses[step] * rig.renderer->T_body_camera()).inverse();
  fa.T_camera_world = Ta;
  fb.T_camera_world = Tb;
  int stereo = 0, projected = 0, near = 0, near_desc = 0;
  std::vector<int> hist(9, 0);
  for (int i = 0; i < fa.size(); ++i) {
    if (fa.depth_m[i] <= 0 || fa.depth_m[i] > 4.4) continue;
    ++stereo;
    const Eigen::Vector3d pw = fa.UnprojectStereo(i, rig.camera);
    double u, v;
    if (!ProjectToImage(Tb * pw, rig.camera, &u, &v)) continue;
    ++projected;
    const int l = fa.keypoints[i].octave;
    auto c = fb.grid.FeaturesInArea(fb.keypoints, u, v, 2.0 * extractor.scales().scale[l], l - 1, l + 1);
    if (c.empty()) continue;
    ++near;
    int best = 256;
    for (int j : c) best = std::min(best, HammingDistance(fa.descriptors[i], fb.descriptors[j]));
    hist[std::min(8, best / 16)]++;
    if (best <= 100) ++near_desc;
  }
  std::printf("stereo %d projected %d near-keypoint %d desc<=100 %d\n", stereo, projected, near, near_desc);
  for (int h = 0; h < 9; ++h) std::printf("  dist %3d-%3d: %d\n", h * 16, h * 16 + 15, hist[h]);
  Map map;
  KeyFrame& kf = map.AddKeyFrame(fa);
  std::vector<int64_t> ids;
  for (int i = 0; i < fa.size(); ++i) {
    if (fa.depth_m[i] <= 0 || fa.depth_m[i] > 4.4) continue;
    ids.push_back(map.AddMapPoint(fa.UnprojectStereo(i, rig.camera), kf.id, i, extractor.scales()).id);
  }
  const int m = SearchLocalPoints(ids, rig.camera, extractor.scales(), 1.0, true, &map, &fb);
  Eigen::Isometry3d perturbed = Tb;
  perturbed.translation() += Eigen::Vector3d(0.03, -0.02, 0.02);
  fb.T_camera_world = perturbed;
  const int inl = OptimizePose(map, rig.camera, extractor.scales(), &fb);
  const Eigen::Vector3d err = fb.T_camera_world.inverse().translation() - Tb.inverse().translation();
  std::printf("matched %d inliers %d position error %.4f m (%.4f %.4f %.4f)\n", m, inl, err.norm(), err.x(), err.y(), err.z());
}

}  // namespace
}  // namespace uavrecon::slam
