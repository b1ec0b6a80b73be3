#include "sim/planner/nbv_positioning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"
#include "sim/planner/nbv_pipeline.h"

namespace uavrecon::planner {
namespace {

constexpr double kPi = std::numbers::pi;

// Points on the cylinder r = 1 on a regular grid (1 deg by 2 cm, z in [0.11, 4.49]) with two
// rectangular holes in the surface.
std::vector<MapPoint> CylinderWithHoles(bool holes = true) {
  std::vector<MapPoint> map;
  for (int i = 0; i < 360; ++i) {
    for (int j = 0; j < 220; ++j) {
      const double a = geometry::DegToRad(i + 0.5) - kPi;
      const double z = 0.11 + 0.02 * j;
      if (holes && std::abs(a - 0.5) < 0.4 && std::abs(z - 2.0) < 0.5) continue;
      if (holes && std::abs(a + 2.5) < 0.3 && std::abs(z - 3.5) < 0.4) continue;
      map.push_back({Eigen::Vector3f(static_cast<float>(std::cos(a)),
                                     static_cast<float>(std::sin(a)), static_cast<float>(z)),
                     3});
    }
  }
  return map;
}

NbvPipelineOptions Options(double radius_m) {
  NbvPipelineOptions options;
  options.crop = {radius_m - 0.5, 0.05, 20.0};
  options.voxel_resolution_m = 0.4;
  options.nop_threshold = 5;
  options.normal_neighbours = 20;
  options.placement.polar_radius_m = radius_m;
  options.placement.z_offset_m = 0.5;
  options.placement.pitch_rad = geometry::DegToRad(10.0);
  options.placement.min_z_m = 0.0;
  options.placement.max_z_m = 100.0;
  return options;
}

TEST(EstimateSurfaceNormalTest, PlaneNormalPointsAwayFromTheAxis) {
  std::vector<Eigen::Vector3f> plane;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) plane.emplace_back(-2.0f, 0.1f * i, 0.1f * j);
  }
  const auto normal = EstimateSurfaceNormal(plane, Eigen::Vector3d(-2.0, 0.2, 0.2));
  ASSERT_TRUE(normal.has_value());
  EXPECT_NEAR((*normal - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-9);
  const std::vector<Eigen::Vector3f> line = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0, 0, 1),
                                             Eigen::Vector3f(0, 0, 2)};
  EXPECT_FALSE(EstimateSurfaceNormal(line, Eigen::Vector3d(1, 0, 1)).has_value());
  EXPECT_FALSE(EstimateSurfaceNormal({}, Eigen::Vector3d(1, 0, 1)).has_value());
}

TEST(PositionNbvOnCylinderTest, RayAlongTheNormalMeetsTheCylinder) {
  NbvPlacement placement;
  placement.polar_radius_m = 4.0;
  placement.z_offset_m = 0.5;
  placement.pitch_rad = geometry::DegToRad(10.0);
  // From (1, 0.5, 2) along +x: x = sqrt(16 - 0.25).
  const ViewPose view =
      PositionNbvOnCylinder(Eigen::Vector3d(1, 0.5, 2), Eigen::Vector3d::UnitX(), placement);
  EXPECT_NEAR(view.position_m.x(), std::sqrt(15.75), 1e-12);
  EXPECT_NEAR(view.position_m.y(), 0.5, 1e-12);
  EXPECT_NEAR(view.position_m.z(), 2.5, 1e-12);
  EXPECT_NEAR(view.yaw_rad, geometry::YawFacingAxis(view.position_m), 1e-12);
  EXPECT_DOUBLE_EQ(view.pitch_rad, geometry::DegToRad(10.0));
  // A vertical or inward normal falls back to the radial direction.
  const ViewPose up =
      PositionNbvOnCylinder(Eigen::Vector3d(0, -1, 3), Eigen::Vector3d::UnitZ(), placement);
  EXPECT_NEAR((up.position_m - Eigen::Vector3d(0, -4, 3.5)).norm(), 0.0, 1e-12);
  const ViewPose inward =
      PositionNbvOnCylinder(Eigen::Vector3d(0, -1, 3), Eigen::Vector3d::UnitY(), placement);
  EXPECT_NEAR((inward.position_m - Eigen::Vector3d(0, -4, 3.5)).norm(), 0.0, 1e-12);
  // The flight envelope clamps z.
  placement.max_z_m = 2.2;
  EXPECT_DOUBLE_EQ(
      PositionNbvOnCylinder(Eigen::Vector3d(1, 0, 2), Eigen::Vector3d::UnitX(), placement)
          .position_m.z(),
      2.2);
}

TEST(PlanNextBestViewsTest, CylinderNbvsLieOnThePolarCylinderAtTheCentroidBearing) {
  // The wall's low-density voxels are the ones it only clips, all round and at the rims.
  const std::vector<MapPoint> map = CylinderWithHoles(/*holes=*/false);
  NbvPipelineOptions options = Options(4.0);
  options.nop_threshold = 100;  // a voxel the wall crosses squarely holds about 400 points
  const NbvPipelineResult result = PlanNextBestViews(map, options, {});
  ASSERT_GE(result.nbvs.size(), 10u);
  EXPECT_EQ(result.cropped.points, static_cast<int64_t>(map.size()));
  for (const NbvCandidate& nbv : result.nbvs) {
    const Eigen::Vector3d& p = nbv.view.position_m;
    const Eigen::Vector3d& c = nbv.voxel_centroid_m;
    EXPECT_NEAR(p.head<2>().norm(), 4.0, 1e-9);
    const double bearing_error_deg = geometry::RadToDeg(
        std::abs(geometry::WrapToPi(std::atan2(p.y(), p.x()) - std::atan2(c.y(), c.x()))));
    EXPECT_LT(bearing_error_deg, 1.0) << c.transpose();
    EXPECT_NEAR(p.z(), c.z() + 0.5, 1e-6) << c.transpose();
    EXPECT_DOUBLE_EQ(nbv.view.pitch_rad, geometry::DegToRad(10.0));
    EXPECT_NEAR(geometry::WrapToPi(nbv.view.yaw_rad - geometry::YawFacingAxis(p)), 0.0, 1e-12);
    EXPECT_LT(nbv.voxel_points, 100);
  }
}

TEST(PlanNextBestViewsTest, HolesInTheWallGiveNbvsFacingThem) {
  const std::vector<MapPoint> with_holes = CylinderWithHoles();
  const std::vector<MapPoint> without = CylinderWithHoles(/*holes=*/false);
  NbvPipelineOptions options = Options(4.0);
  options.nop_threshold = 100;
  std::set<VoxelKey> wall;
  for (const NbvCandidate& nbv : PlanNextBestViews(without, options, {}).nbvs) wall.insert(nbv.key);
  // The extra NBVs are the holes' (bearings 0.1..0.9 rad at z 1.5..2.5, and
  // -2.8..-2.2 rad at z 3.1..3.9), and each faces its voxel from the cylinder.
  int near_first = 0;
  int near_second = 0;
  for (const NbvCandidate& nbv : PlanNextBestViews(with_holes, options, {}).nbvs) {
    if (wall.contains(nbv.key)) continue;
    const Eigen::Vector3d& c = nbv.voxel_centroid_m;
    const Eigen::Vector3d& p = nbv.view.position_m;
    const double a = std::atan2(c.y(), c.x());
    const bool first = std::abs(a - 0.5) < 0.4 + 0.3 && std::abs(c.z() - 2.0) < 0.5 + 0.3;
    const bool second = std::abs(a + 2.5) < 0.3 + 0.3 && std::abs(c.z() - 3.5) < 0.4 + 0.3;
    EXPECT_TRUE(first || second) << c.transpose();
    near_first += first;
    near_second += second;
    EXPECT_NEAR(p.head<2>().norm(), 4.0, 1e-9);
    EXPECT_NEAR(p.z(), c.z() + 0.5, 1e-6);
    EXPECT_LT(std::abs(geometry::WrapToPi(std::atan2(p.y(), p.x()) - a)), geometry::DegToRad(10.0));
  }
  EXPECT_GT(near_first, 0);
  EXPECT_GT(near_second, 0);
}

TEST(PlanNextBestViewsTest, CuboidFaceNbvsSitAlongTheFaceNormal) {
  // The face x = 1 of a cuboid, |y| < 0.9, z in (0.1, 4.1), on a 2 cm grid with a hole.
  std::vector<MapPoint> map;
  for (int i = 0; i < 90; ++i) {
    for (int j = 0; j < 200; ++j) {
      const double y = -0.89 + 0.02 * i;
      const double z = 0.11 + 0.02 * j;
      if (std::hypot(y - 0.1, z - 2.0) < 0.45) continue;
      map.push_back({Eigen::Vector3f(1.0f, static_cast<float>(y), static_cast<float>(z)), 2});
    }
  }
  NbvPipelineOptions options = Options(4.0);
  options.nop_threshold = 300;  // a full 0.4 m voxel holds 20 x 20 = 400 points
  const NbvPipelineResult result = PlanNextBestViews(map, options, {});
  ASSERT_GE(result.nbvs.size(), 4u);
  for (const NbvCandidate& nbv : result.nbvs) {
    const Eigen::Vector3d& c = nbv.voxel_centroid_m;
    const Eigen::Vector3d& p = nbv.view.position_m;
    EXPECT_NEAR(c.x(), 1.0, 1e-6);
    if (std::abs(c.y()) > 0.75 || c.z() < 0.3 || c.z() > 3.9) continue;  // face border voxels
    EXPECT_NEAR(p.y(), c.y(), 1e-3);
    EXPECT_NEAR(p.x(), std::sqrt(16.0 - c.y() * c.y()), 1e-3);
    EXPECT_NEAR(p.z(), c.z() + 0.5, 1e-3);
  }
}

TEST(PositionTopViewTest, OpticalAxisPassesThroughTheCentroid) {
  const Eigen::Vector3d centroid(0.3, 0.4, 4.5);
  const double pitch = geometry::DegToRad(35.0);
  const ViewPose view = PositionTopView(centroid, 4.0, pitch, 0.0);
  EXPECT_NEAR(view.position_m.head<2>().norm(), 4.0, 1e-12);
  EXPECT_NEAR(view.position_m.z(), 4.5 + 3.5 * std::tan(pitch), 1e-12);
  EXPECT_DOUBLE_EQ(view.pitch_rad, pitch);
  const Eigen::Vector3d axis =
      geometry::BodyRotationFromYawPitch(view.yaw_rad, view.pitch_rad) * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d to_centroid = centroid - view.position_m;
  EXPECT_NEAR(axis.cross(to_centroid.normalized()).norm(), 0.0, 1e-12);
  EXPECT_GT(axis.dot(to_centroid), 0.0);
}

TEST(PlanNextBestViewsTest, VisitLimitDropsVisitedVoxels) {
  const std::vector<MapPoint> map = CylinderWithHoles();
  NbvPipelineOptions options = Options(4.0);
  options.nop_threshold = 100;
  const NbvPipelineResult first = PlanNextBestViews(map, options, {});
  ASSERT_FALSE(first.nbvs.empty());
  std::map<VoxelKey, int> visits;
  visits[first.nbvs.front().key] = 2;
  options.max_visits_per_voxel = 2;
  const NbvPipelineResult second = PlanNextBestViews(map, options, visits);
  ASSERT_EQ(second.nbvs.size(), first.nbvs.size() - 1);
  EXPECT_EQ(second.nbvs.front().key, first.nbvs[1].key);
  visits[first.nbvs.front().key] = 1;  // below the limit: still planned
  EXPECT_EQ(PlanNextBestViews(map, options, visits).nbvs.size(), first.nbvs.size());
}

}  // namespace
}  // namespace uavrecon::planner
