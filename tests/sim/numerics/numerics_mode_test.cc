#include "sim/numerics/numerics_mode.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace uavrecon::numerics {
namespace {

using ::testing::HasSubstr;

TEST(NumericsModeTest, UnsetOrEmptyIsPortable) {
  EXPECT_EQ(ParseNumericsMode("").value(), NumericsMode::kPortable);
  EXPECT_EQ(ParseNumericsMode("portable").value(), NumericsMode::kPortable);
}

TEST(NumericsModeTest, NativeIsTheOptIn) { EXPECT_EQ(ParseNumericsMode("native").value(), NumericsMode::kNative); }

TEST(NumericsModeTest, AnythingElseNamesTheVariableAndTheValue) {
  const auto mode = ParseNumericsMode("Native");
  ASSERT_FALSE(mode.ok());
  EXPECT_EQ(mode.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(mode.status().message(), HasSubstr("UAVRECON_NUMERICS"));
  EXPECT_THAT(mode.status().message(), HasSubstr("'Native'"));
}

TEST(NumericsModeTest, TheSuiteRunsPortable) { EXPECT_EQ(ProcessNumericsMode(), NumericsMode::kPortable); }

}  // namespace
}  // namespace uavrecon::numerics
