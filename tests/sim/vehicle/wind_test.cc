#include "sim/vehicle/wind.h"

#include <cmath>
#include <iostream>
#include <vector>

#include "gtest/gtest.h"

namespace uavrecon::vehicle {
namespace {

TEST(GustWindTest, NoGustsLeavesTheConstantWind) {
  GustWind wind({1.0, -2.0, 0.5}, 0.0, 2.0, 7);
  for (int i = 0; i < 100; ++i) wind.Advance(0.002);
  EXPECT_EQ(wind.velocity_m_s(), Eigen::Vector3d(1.0, -2.0, 0.5));
}

TEST(GustWindTest, GaussMarkovStatisticsMatchTheSpec) {
  // sigma = 1.5 m/s, tau = 0.5 s, 2000 s at 500 Hz: 4000 time constants per axis.
  const double sigma = 1.5, tau = 0.5, dt = 0.002;
  GustWind wind(Eigen::Vector3d::Zero(), sigma, tau, 11);
  const int n = 1000000;
  const int lag = static_cast<int>(tau / dt);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_lagged = Eigen::Vector3d::Zero();
  // Ring buffer of the last lag + 1 gusts; g[i - lag] sits in slot (i - lag) % (lag + 1).
  std::vector<Eigen::Vector3d> history(lag + 1, Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d g = wind.gust_m_s();
    sum += g;
    sum_sq += g.cwiseProduct(g);
    history[i % (lag + 1)] = g;
    if (i >= lag) sum_lagged += g.cwiseProduct(history[(i - lag) % (lag + 1)]);
    wind.Advance(dt);
  }
  for (int axis = 0; axis < 3; ++axis) {
    const double mean = sum(axis) / n;
    const double variance = sum_sq(axis) / n - mean * mean;
    const double correlation = (sum_lagged(axis) / (n - lag)) / variance;
    std::cout << "[ figures  ] gust axis " << axis << ": mean " << mean << ", std "
              << std::sqrt(variance) << ", correlation at tau " << correlation << "\n";
    EXPECT_NEAR(mean, 0.0, 0.1);
    EXPECT_NEAR(std::sqrt(variance), sigma, 0.1);
    EXPECT_NEAR(correlation, std::exp(-1.0), 0.05);  // exponential autocorrelation
  }
}

TEST(GustWindTest, SameSeedSameGustsOtherSeedOtherGusts) {
  GustWind a({0, 0, 0}, 1.0, 1.0, 5), b({0, 0, 0}, 1.0, 1.0, 5), c({0, 0, 0}, 1.0, 1.0, 6);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(a.velocity_m_s(), b.velocity_m_s());
    differs |= a.velocity_m_s() != c.velocity_m_s();
    a.Advance(0.002);
    b.Advance(0.002);
    c.Advance(0.002);
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace uavrecon::vehicle
