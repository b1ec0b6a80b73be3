#include "sim/planner/voxel_density.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>

namespace uavrecon::planner {
namespace {

std::map<VoxelKey, int> BruteForceCounts(const std::vector<Eigen::Vector3f>& cloud,
                                         double resolution_m) {
  std::map<VoxelKey, int> counts;
  for (const Eigen::Vector3f& p : cloud) {
    VoxelKey key;
    for (int axis = 0; axis < 3; ++axis) {
      key[axis] = static_cast<int>(std::floor(double{p[axis]} / resolution_m));
    }
    ++counts[key];
  }
  return counts;
}

// A plane x = 0.1 of points on a 5 cm grid over y, z in [0, 4), offset half a cell so no point
// lies on a voxel face, with a round hole of `hole_radius_m` around (y, z) = (2, 2).
std::vector<Eigen::Vector3f> PlaneWithHole(double hole_radius_m) {
  std::vector<Eigen::Vector3f> cloud;
  for (int i = 0; i < 80; ++i) {
    for (int j = 0; j < 80; ++j) {
      const double y = 0.025 + 0.05 * i;
      const double z = 0.025 + 0.05 * j;
      if (std::hypot(y - 2.0, z - 2.0) < hole_radius_m) continue;
      cloud.emplace_back(0.1f, static_cast<float>(y), static_cast<float>(z));
    }
  }
  return cloud;
}

TEST(CropToPolarBoxTest, KeepsPointsInsideTheRadiusAndHeights) {
  std::vector<MapPoint> map = {{Eigen::Vector3f(1, 0, 1), 3},     {Eigen::Vector3f(3.4f, 0, 1), 2},
                               {Eigen::Vector3f(3, 2, 1), 2},     {Eigen::Vector3f(0, 1, 0.01f), 5},
                               {Eigen::Vector3f(0, 1, 25.0f), 5}, {Eigen::Vector3f(-1, -1, 4), 1}};
  const std::vector<Eigen::Vector3f> kept = CropToPolarBox(map, {3.5, 0.05, 20.0});
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[0], Eigen::Vector3f(1, 0, 1));
  EXPECT_EQ(kept[1], Eigen::Vector3f(3.4f, 0, 1));
  EXPECT_EQ(kept[2], Eigen::Vector3f(-1, -1, 4));
}

TEST(DensityOctreeTest, LeafCountsMatchABruteForceGridCount) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> height(0.05, 4.5);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<Eigen::Vector3f> cloud;
  for (int i = 0; i < 5000; ++i) {
    const double a = angle(rng);
    const double r = 1.0 + noise(rng);
    cloud.emplace_back(static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)),
                       static_cast<float>(height(rng)));
  }
  const std::map<VoxelKey, int> expected = BruteForceCounts(cloud, 0.4);
  const DensityOctree octree(cloud, 0.4);
  const std::vector<DensityVoxel> voxels = octree.OccupiedVoxels();
  ASSERT_EQ(voxels.size(), expected.size());
  auto it = expected.begin();
  for (const DensityVoxel& voxel : voxels) {
    EXPECT_EQ(voxel.key, it->first);
    EXPECT_EQ(voxel.points, it->second);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(voxel.centroid_m[axis], (it->first[axis] + 0.5) * 0.4, 1e-6);
    }
    ++it;
  }
}

TEST(DensityOctreeTest, LowDensityCentroidsAreExactlyTheVoxelsAroundTheHole) {
  const double resolution_m = 0.4;
  const double hole_radius_m = 0.5;
  const std::vector<Eigen::Vector3f> cloud = PlaneWithHole(hole_radius_m);
  // A full voxel holds 8 x 8 = 64 points on this plane.
  const int threshold = 60;
  std::map<VoxelKey, int> expected;
  for (const auto& [key, count] : BruteForceCounts(cloud, resolution_m)) {
    EXPECT_TRUE(count == 64 ||
                std::hypot((key[1] + 0.5) * 0.4 - 2, (key[2] + 0.5) * 0.4 - 2) < 1.0);
    if (count < threshold) expected[key] = count;
  }
  const DensityOctree octree(cloud, resolution_m);
  const std::vector<DensityVoxel> low = octree.LowDensityVoxels(threshold);
  ASSERT_EQ(low.size(), expected.size());
  // The hole (radius 0.5 m at y = z = 2, on the corner of four voxels) cuts 12 voxels: the
  // four around the corner lose most, and the eight next to them lose a cap.
  EXPECT_EQ(low.size(), 12u);
  auto it = expected.begin();
  for (const DensityVoxel& voxel : low) {
    EXPECT_EQ(voxel.key, it->first);
    EXPECT_EQ(voxel.points, it->second);
    EXPECT_GT(voxel.points, 0);
    // Every centroid is next to the hole: within hole radius + half a voxel diagonal.
    EXPECT_LT(std::hypot(voxel.centroid_m.y() - 2.0, voxel.centroid_m.z() - 2.0),
              hole_radius_m + 0.5 * std::sqrt(2.0) * resolution_m);
    EXPECT_NEAR(voxel.centroid_m.x(), 0.2, 1e-6);  // eq. 3.4: the middle of [0, 0.4]
    ++it;
  }
}

TEST(DensityOctreeTest, NearestPointsMatchBruteForce) {
  const std::vector<Eigen::Vector3f> cloud = PlaneWithHole(0.5);
  const DensityOctree octree(cloud, 0.4);
  const Eigen::Vector3d query(0.3, 2.0, 2.0);  // the hole's centre, off the plane
  const std::vector<Eigen::Vector3f> nearest = octree.NearestPoints(query, 20);
  ASSERT_EQ(nearest.size(), 20u);
  std::vector<double> distances;
  for (const Eigen::Vector3f& p : cloud) distances.push_back((p.cast<double>() - query).norm());
  std::sort(distances.begin(), distances.end());
  for (int k = 0; k < 20; ++k) {
    EXPECT_NEAR((nearest[k].cast<double>() - query).norm(), distances[k], 1e-5);
  }
}

TEST(DensityOctreeTest, EmptyCloudHasNoVoxels) {
  const DensityOctree octree({}, 0.4);
  EXPECT_TRUE(octree.OccupiedVoxels().empty());
  EXPECT_TRUE(octree.NearestPoints(Eigen::Vector3d::Zero(), 5).empty());
}

TEST(VoxelSupportTest, CountsThePointsOfTheThreeByThreeByThreeVoxelsAround) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> coordinate(-1.0f, 1.0f);
  std::vector<Eigen::Vector3f> cloud;
  for (int i = 0; i < 3000; ++i) cloud.emplace_back(coordinate(rng), coordinate(rng), coordinate(rng));
  const double resolution_m = 0.3;
  const VoxelSupport support(cloud, resolution_m);
  const std::map<VoxelKey, int> counts = BruteForceCounts(cloud, resolution_m);
  for (int i = 0; i < 50; ++i) {
    const VoxelKey key = VoxelKeyOf(cloud[i], resolution_m);
    int expected = 0;
    for (const auto& [other, count] : counts) {
      if (std::abs(other[0] - key[0]) <= 1 && std::abs(other[1] - key[1]) <= 1 &&
          std::abs(other[2] - key[2]) <= 1) {
        expected += count;
      }
    }
    EXPECT_EQ(support.PointsAround(key), expected);
    EXPECT_EQ(support.PointsAround(cloud[i]), expected);
  }
  // Far from every point: nothing around.
  EXPECT_EQ(support.PointsAround(VoxelKey{100, 0, 0}), 0);
  // Negative coordinates round down, as the octree's world-aligned grid does.
  EXPECT_EQ(VoxelKeyOf(Eigen::Vector3f(-0.01f, 0.29f, 0.31f), resolution_m), (VoxelKey{-1, 0, 1}));
}

}  // namespace
}  // namespace uavrecon::planner
