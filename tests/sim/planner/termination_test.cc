#include "sim/planner/termination.h"

#include <gtest/gtest.h>

#include <cmath>

namespace uavrecon::planner {
namespace {

TEST(PointGrowthMonitorTest, FiresOnASaturatingSeriesNotOnAGrowingOne) {
  // Thesis 3.7: 500 points over a 60 s window, sampled once a second.
  PointGrowthMonitor saturating(500, 60.0);
  PointGrowthMonitor growing(500, 60.0);
  double first_saturated_s = -1.0;
  for (int t = 0; t <= 600; ++t) {
    // 20000 * (1 - exp(-t / 60)): growth over 60 s drops below 500 at t ~ 254 s.
    saturating.Add(t, static_cast<int64_t>(20000.0 * (1.0 - std::exp(-t / 60.0))));
    growing.Add(t, 10 * t);  // 600 points per minute, forever
    if (first_saturated_s < 0 && saturating.Saturated()) first_saturated_s = t;
    ASSERT_FALSE(growing.Saturated()) << "t=" << t;
  }
  // Growth over [t-60, t] = 20000 e^{-t/60} (e - 1) < 500 first at
  // t = 60 ln(20000 (e - 1) / 500) = 253.8 s.
  const double expected_s = 60.0 * std::log(20000.0 * (std::exp(1.0) - 1.0) / 500.0);
  EXPECT_NEAR(first_saturated_s, expected_s, 1.0);
  EXPECT_TRUE(saturating.Saturated());
  EXPECT_EQ(growing.GrowthOverWindow(), 600);
}

TEST(PointGrowthMonitorTest, NeedsAFullWindowOfHistory) {
  PointGrowthMonitor monitor(500, 60.0);
  monitor.Add(0.0, 1000);
  monitor.Add(30.0, 1000);
  EXPECT_FALSE(monitor.Saturated());
  EXPECT_EQ(monitor.GrowthOverWindow(), -1);
  monitor.Add(60.0, 1100);
  EXPECT_TRUE(monitor.Saturated());
  EXPECT_EQ(monitor.GrowthOverWindow(), 100);
}

TEST(PointGrowthMonitorTest, AShrinkingMapCountsAsNoGrowth) {
  PointGrowthMonitor monitor(1, 10.0);
  monitor.Add(0.0, 5000);
  monitor.Add(10.0, 4000);  // SLAM culled points
  EXPECT_EQ(monitor.GrowthOverWindow(), 0);
  EXPECT_TRUE(monitor.Saturated());
}

}  // namespace
}  // namespace uavrecon::planner
