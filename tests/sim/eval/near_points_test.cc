#include "sim/eval/near_points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "sim/eval/icp_fitness.h"

namespace uavrecon::eval {
namespace {

// The definition: some point within r by FLANN's float L2_Simple, by brute force.
bool BruteForceWithin(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& q,
                      double r) {
  const float r2 = static_cast<float>(r * r);
  for (const Eigen::Vector3f& p : points) {
    float d = 0.0f;
    const float dx = q.x() - p.x(), dy = q.y() - p.y(), dz = q.z() - p.z();
    d += dx * dx;
    d += dy * dy;
    d += dz * dz;
    if (d <= r2) return true;
  }
  return false;
}

TEST(NearPointIndexTest, AgreesWithBruteForceOnRandomCloudsIncludingBorderlineQueries) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  for (const double r : {0.1, 0.05, 0.37}) {
    std::vector<Eigen::Vector3f> points(3000);
    for (auto& p : points) p = Eigen::Vector3f(u(rng), u(rng), 0.5f * u(rng));
    const NearPointIndex index(points, r);
    int within = 0;
    for (int i = 0; i < 20000; ++i) {
      Eigen::Vector3f q(u(rng), u(rng), 0.5f * u(rng));
      if (i % 2 == 0) {  // on the sphere of radius r about a point, where rounding decides
        const Eigen::Vector3f dir = Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized();
        q = points[i % points.size()] + static_cast<float>(r) * dir;
      }
      const bool expected = BruteForceWithin(points, q, r);
      ASSERT_EQ(index.AnyWithin(q), expected) << "r " << r << " query " << q.transpose();
      within += expected;
    }
    EXPECT_GT(within, 5000);  // the borderline half is not all one way
  }
}

TEST(NearPointIndexTest, FarOutliersEmptyAndNonFiniteInputsAreAnswered) {
  const std::vector<Eigen::Vector3f> points = {{0, 0, 0}, {1e30f, 0, 0}, {0, 0, std::nanf("")}};
  const NearPointIndex index(points, 0.1);
  EXPECT_EQ(index.size(), 2u);  // the NaN point is left out
  EXPECT_TRUE(index.AnyWithin({0.05f, 0, 0}));
  EXPECT_FALSE(index.AnyWithin({0.2f, 0, 0}));
  EXPECT_TRUE(index.AnyWithin({1e30f, 0, 0}));
  EXPECT_FALSE(index.AnyWithin({std::numeric_limits<float>::infinity(), 0, 0}));
  EXPECT_FALSE(index.AnyWithin({-1e30f, 0, 0}));
  const NearPointIndex empty(std::vector<Eigen::Vector3f>{}, 0.1);
  EXPECT_FALSE(empty.AnyWithin({0, 0, 0}));
}

TEST(NearPointIndexTest, OverlapFractionCountsTheReferencePointsWithinReach) {
  const std::vector<Eigen::Vector3f> source = {{0, 0, 0}, {1, 0, 0}};
  const std::vector<Eigen::Vector3f> reference = {
      {0.05f, 0, 0}, {1.0f, 0.09f, 0}, {0.5f, 0, 0}, {3, 3, 3}};
  EXPECT_DOUBLE_EQ(OverlapFraction(source, reference, 0.1), 0.5);
}

}  // namespace
}  // namespace uavrecon::eval
