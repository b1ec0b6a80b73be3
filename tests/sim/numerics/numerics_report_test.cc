#include "sim/numerics/numerics_report.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace uavrecon::numerics {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(NumericsReportTest, TheSuiteRunsThePortableBuildAndLibm) {
  const uavrecon::v1::NumericsInfo info = DescribeProcessNumerics();
  EXPECT_TRUE(BuildIsPortable()) << BuildFlags();
  EXPECT_TRUE(info.portable());
  EXPECT_EQ(info.mode(), "portable");
  EXPECT_EQ(info.libm(), "sse2");
  EXPECT_EQ(info.build(), "x86-64-v2 -ffp-contract=off");
  EXPECT_FALSE(info.cpu().empty());
  // glibc's view after the process's own mask: FMA is never active.
  EXPECT_THAT(info.cpu_features(), HasSubstr("sse4.2"));
  EXPECT_THAT(info.cpu_features(), Not(HasSubstr("fma")));
  EXPECT_THAT(info.opencv_dispatch(), HasSubstr("SSE2"));
  EXPECT_TRUE(info.ray_kernels().empty());  // the mission's scene fills it in
}

}  // namespace
}  // namespace uavrecon::numerics
