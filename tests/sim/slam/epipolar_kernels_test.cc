// The AVX2 epipolar band test against the scalar test it repeats, decision for decision:
// random keypoints and lines, thresholds at exactly the distance, NaN coordinates, and every
// count from 0 to a few vector blocks.
#include "sim/slam/epipolar_kernels.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "base/cpu_features.h"
#include "gtest/gtest.h"

namespace uavrecon::slam::internal {
namespace {

TEST(EpipolarKernelsTest, Avx2KeepsTheScalarTestsKeypoints) {
  if (!base::CpuHasAvx2()) GTEST_SKIP() << "no AVX2 on this CPU: the SSE2 and scalar tests run";
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pixel(0, 640), unit(-1, 1), band(0, 40);
  int kept = 0, dropped = 0;
  for (int n = 0; n <= 37; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      const double a = unit(rng), b = unit(rng), c = 300 * unit(rng), inverse = 1 / (a * a + b * b);
      std::vector<double> x(n), y(n), threshold(n);
      std::vector<int> index(n);
      for (int k = 0; k < n; ++k) {
        x[k] = pixel(rng), y[k] = pixel(rng), index[k] = 3 * k + 1;
        const double e = a * x[k] + b * y[k] + c;
        // Some thresholds exactly at the distance (kept: not above), some NaN coordinates.
        threshold[k] = k % 5 == 0 ? e * e * inverse : band(rng);
        if (k % 11 == 3) x[k] = std::numeric_limits<double>::quiet_NaN();
      }
      std::vector<int> got(n, -1);
      int done = -1;
      const int count = NearEpipolarLineAvx2(x.data(), y.data(), threshold.data(), index.data(), n, a, b, c, inverse,
                                             got.data(), &done);
      ASSERT_EQ(done, n / 4 * 4);
      std::vector<int> expected;
      for (int k = 0; k < done; ++k) {
        const double e = a * x[k] + b * y[k] + c;
        if (!(e * e * inverse > threshold[k])) expected.push_back(index[k]);
      }
      ASSERT_EQ(count, static_cast<int>(expected.size())) << n;
      for (int i = 0; i < count; ++i) ASSERT_EQ(got[i], expected[i]) << n << " " << i;
      kept += count;
      dropped += done - count;
    }
  }
  EXPECT_GT(kept, 500);
  EXPECT_GT(dropped, 500);
}

}  // namespace
}  // namespace uavrecon::slam::internal
