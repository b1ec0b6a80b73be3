#include "sim/planner/nbv_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace uavrecon::planner {
namespace {

constexpr double kPi = std::numbers::pi;

// Points on the cylinder r = 1, z in [0.1, 4.5), uniformly at random (fixed seed), with a
// thin patch: a hole around bearing 1 rad and z = 2.5 keeps only one point in 20.
std::vector<MapPoint> CylinderWithThinPatch(int count) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> height(0.1, 4.5);
  std::vector<MapPoint> map;
  int in_patch = 0;
  while (static_cast<int>(map.size()) < count) {
    const double a = angle(rng);
    const double z = height(rng);
    if (std::abs(a - 1.0) < 0.4 && std::abs(z - 2.5) < 0.5 && in_patch++ % 20 != 0) continue;
    map.push_back({Eigen::Vector3f(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)),
                                   static_cast<float>(z)),
                   2});
  }
  return map;
}

// What a helix left in a real map (seed 2, helix/seed-2/cloud.ply): five points within 20 cm
// at the camera's height, 3.3 m from the axis: stereo mismatches on the horizon.
void AddOutlierCluster(std::vector<MapPoint>* map) {
  for (const auto& [x, y] : {std::pair{3.39, -0.26}, {3.31, -0.36}, {3.29, -0.32}, {3.28, -0.26},
                             {3.23, -0.40}}) {
    map->push_back({Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), 4.69f), 2});
  }
}

NbvPipelineOptions Options(int min_support_points) {
  NbvPipelineOptions options;
  options.crop = {3.5, 0.05, 20.0};
  options.nop_threshold = 5;
  options.placement.polar_radius_m = 4.0;
  options.placement.min_z_m = 0.5;
  options.placement.max_z_m = 5.5;
  options.min_support_points = min_support_points;
  return options;
}

bool HasNbvFarFromTheAxis(const NbvPipelineResult& result, double min_radius_m) {
  for (const NbvCandidate& nbv : result.nbvs) {
    if (nbv.voxel_centroid_m.head<2>().norm() > min_radius_m) return true;
  }
  return false;
}

TEST(NbvPipelineTest, OutlierClustersGiveNoNbvsUnderTheSupportRule) {
  std::vector<MapPoint> map = CylinderWithThinPatch(6000);
  AddOutlierCluster(&map);
  // The thesis's rule: every low-density voxel is an NBV, the outliers' too.
  const NbvPipelineResult thesis = PlanNextBestViews(map, Options(0), {});
  EXPECT_TRUE(HasNbvFarFromTheAxis(thesis, 2.5));
  EXPECT_EQ(thesis.unsupported_voxels, 0);
  // NBV+ (f): the cluster's voxels have a handful of points around them and are dropped.
  const NbvPipelineResult plus = PlanNextBestViews(map, Options(30), {});
  EXPECT_FALSE(HasNbvFarFromTheAxis(plus, 2.5));
  EXPECT_GE(plus.unsupported_voxels, 1);
  EXPECT_EQ(static_cast<int>(plus.nbvs.size()) + plus.unsupported_voxels,
            static_cast<int>(thesis.nbvs.size()));
}

// Issue 18: noise 1.6 m out from the object, spread so that every voxel holds 4 points (low
// density) and the 3x3 block around its middle 36 (it passes the support rule), at `z_m`: on
// the ground (0.1 m) or above the ground band (0.45 m, as the wrong stereo points by the
// cuboid mission's take-off spot were).
void AddSelfSupportingNoise(std::vector<MapPoint>* map, float z_m) {
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      for (int k = 0; k < 4; ++k) {
        map->push_back({Eigen::Vector3f(2.6f + 0.4f * i + 0.05f * k, 0.4f * j + 0.05f * k, z_m + 0.02f * k), 2});
      }
    }
  }
}

TEST(NbvPipelineTest, SelfSupportingNoiseAwayFromTheSurfaceGivesNoNbvs) {
  for (const float z_m : {0.1f, 0.45f}) {
  std::vector<MapPoint> map = CylinderWithThinPatch(6000);
  AddSelfSupportingNoise(&map, z_m);
  EXPECT_TRUE(HasNbvFarFromTheAxis(PlanNextBestViews(map, Options(0), {}), 2.0));
  const NbvPipelineResult plus = PlanNextBestViews(map, Options(30), {});
  EXPECT_FALSE(HasNbvFarFromTheAxis(plus, 2.0));
  EXPECT_GE(plus.off_surface_voxels, 1);
  // The wall's own thin patch keeps its NBVs.
  EXPECT_TRUE(HasNbvFarFromTheAxis(plus, 0.5));
  }
}

TEST(NbvPipelineTest, ObjectSurfaceKeepsTheLargePiecesAndDropsSmallDetachedOnes) {
  std::vector<Eigen::Vector3f> surface;
  for (int i = 0; i < 1000; ++i) surface.push_back(Eigen::Vector3f(1.0f, 0.0f, 0.01f * i));  // a 10 m pole
  for (int i = 0; i < 200; ++i) surface.push_back(Eigen::Vector3f(-1.0f, 0.0f, 0.01f * i));  // a 2 m one, 20%
  for (int i = 0; i < 50; ++i) surface.push_back(Eigen::Vector3f(3.0f, 0.0f, 0.4f + 0.001f * i));  // 5%
  const std::vector<Eigen::Vector3f> object = ObjectSurface(surface, 0.4);
  ASSERT_EQ(object.size(), 1200u);
  for (const auto& p : object) EXPECT_LT(p.x(), 2.0f);
  EXPECT_TRUE(ObjectSurface({}, 0.4).empty());
}

TEST(NbvPipelineTest, ThinSurfaceNextToObservedSurfaceKeepsItsNbvs) {
  const std::vector<MapPoint> map = CylinderWithThinPatch(6000);
  const NbvPipelineResult thesis = PlanNextBestViews(map, Options(0), {});
  const NbvPipelineResult plus = PlanNextBestViews(map, Options(30), {});
  // The thin patch's voxels all stay: their neighbours on the wall support them.
  int patch_nbvs = 0;
  for (const NbvCandidate& nbv : thesis.nbvs) {
    const double bearing = std::atan2(nbv.voxel_centroid_m.y(), nbv.voxel_centroid_m.x());
    if (std::abs(bearing - 1.0) < 0.4 && std::abs(nbv.voxel_centroid_m.z() - 2.5) < 0.5) ++patch_nbvs;
  }
  EXPECT_GT(patch_nbvs, 0);
  EXPECT_EQ(plus.unsupported_voxels, 0);
  EXPECT_EQ(plus.off_surface_voxels, 0);
  ASSERT_EQ(plus.nbvs.size(), thesis.nbvs.size());
  for (size_t i = 0; i < plus.nbvs.size(); ++i) EXPECT_EQ(plus.nbvs[i].key, thesis.nbvs[i].key);
}

TEST(NbvPipelineTest, SurfaceExtentIgnoresOutliersAndGroundNoise) {
  std::vector<MapPoint> map = CylinderWithThinPatch(6000);
  AddOutlierCluster(&map);
  // Dense ground noise 10 cm above the ground out to 3 m (what long missions over gravel map).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double r = 1.2 + 1.8 * unit(rng);
    const double a = 2 * kPi * unit(rng);
    map.push_back({Eigen::Vector3f(static_cast<float>(r * std::cos(a)),
                                   static_cast<float>(r * std::sin(a)), 0.1f),
                   2});
  }
  const std::vector<Eigen::Vector3f> cloud = CropToPolarBox(map, {3.5, 0.05, 20.0});
  const CloudExtent every_point = MeasureSurfaceExtent(cloud, 0.4, 0, 0.0);
  EXPECT_GT(every_point.max_radius_m, 2.9);
  EXPECT_NEAR(every_point.max_z_m, 4.69, 1e-3);
  const CloudExtent surface = MeasureSurfaceExtent(cloud, 0.4, 30, 0.25);
  EXPECT_NEAR(surface.max_radius_m, 1.0, 1e-3);
  EXPECT_NEAR(surface.max_z_m, 4.5, 0.01);
  EXPECT_EQ(surface.points, 6000 - static_cast<int>(std::count_if(
                                       map.begin(), map.begin() + 6000,
                                       [](const MapPoint& p) { return p.position_m.z() < 0.25f; })));
}

TEST(NbvPipelineTest, TopVoxelsBeyondTheTopViewRangeGetNoView) {
  // The wall plus a sparse top disk at z = 4.5 (low-density voxels with upward normals).
  std::vector<MapPoint> map = CylinderWithThinPatch(6000);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 80; ++i) {
    const double r = 0.95 * std::sqrt(unit(rng)), a = 2 * kPi * unit(rng);
    map.push_back({Eigen::Vector3f(static_cast<float>(r * std::cos(a)),
                                   static_cast<float>(r * std::sin(a)), 4.5f),
                   2});
  }
  NbvPipelineOptions options = Options(0);
  options.placement.max_z_m = 100.0;
  options.cover_top = true;
  options.top_pitch_rad = 25.0 * kPi / 180.0;
  const NbvPipelineResult unlimited = PlanNextBestViews(map, options, {});
  double farthest_m = 0.0;
  int top_views = 0;
  for (const NbvCandidate& nbv : unlimited.nbvs) {
    if (!nbv.top_view) continue;
    ++top_views;
    farthest_m = std::max(farthest_m, (nbv.view.position_m - nbv.voxel_centroid_m).norm());
  }
  ASSERT_GT(top_views, 2);
  // From r = 4 at 25 deg, a voxel near the axis is (4 - r) / cos(25 deg) away: about 4.2 m.
  EXPECT_GT(farthest_m, 3.9);
  options.top_view_max_distance_m = 3.6;
  const NbvPipelineResult limited = PlanNextBestViews(map, options, {});
  EXPECT_GT(limited.top_voxels_out_of_range, 0);
  EXPECT_EQ(limited.nbvs.size() + limited.top_voxels_out_of_range, unlimited.nbvs.size());
  for (const NbvCandidate& nbv : limited.nbvs) {
    if (nbv.top_view) {
      EXPECT_LE((nbv.view.position_m - nbv.voxel_centroid_m).norm(), 3.6);
    }
  }
}

}  // namespace
}  // namespace uavrecon::planner
