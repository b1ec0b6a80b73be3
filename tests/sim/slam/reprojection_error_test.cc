// The shared residual helpers (reprojection_error.h).
#include "sim/slam/reprojection_error.h"

#include <cmath>
#include <random>

#include "gtest/gtest.h"

namespace uavrecon::slam {
namespace {

// AddRankOneUpper is Eigen's rankUpdate written out: the same bits on the upper triangle, over
// many accumulated rows of random size and sign (as pose optimisation accumulates them), with
// and without a weight, and the lower triangle left as it was.
TEST(ReprojectionErrorTest, AddRankOneUpperGivesEigensRankUpdateBitForBit) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> value(-300.0, 300.0), weight(0.01, 1.0);
  Eigen::Matrix<double, 6, 6> ours = Eigen::Matrix<double, 6, 6>::Zero(), eigen = ours;
  ours.triangularView<Eigen::StrictlyLower>().setConstant(7.0);
  eigen.triangularView<Eigen::StrictlyLower>().setConstant(7.0);
  for (int k = 0; k < 2000; ++k) {
    Eigen::Matrix<double, 3, 6> J;
    for (int i = 0; i < 18; ++i) J.data()[i] = value(rng) * std::pow(10.0, static_cast<int>(rng() % 7) - 3);
    const double w = k % 3 == 0 ? 1.0 : weight(rng);
    for (int row = 0; row < 3; ++row) {
      AddRankOneUpper(J, row, w, &ours);
      if (w == 1.0) {
        eigen.selfadjointView<Eigen::Upper>().rankUpdate(J.row(row).transpose());
      } else {
        eigen.selfadjointView<Eigen::Upper>().rankUpdate(J.row(row).transpose(), w);
      }
    }
  }
  for (int c = 0; c < 6; ++c) {
    for (int r = 0; r < 6; ++r) EXPECT_EQ(ours(r, c), eigen(r, c)) << r << "," << c;
  }
  EXPECT_EQ(ours(5, 0), 7.0);
}

}  // namespace
}  // namespace uavrecon::slam
