// UAVRECON_CHECK (base/check.h) fires in the Release build the suite runs, unlike assert.
#include "base/check.h"

#include <gtest/gtest.h>

namespace {

int CheckedIndex(int index, int size) {
  UAVRECON_CHECK(index >= 0 && index < size);
  return index;
}

TEST(CheckDeathTest, AFailedCheckAbortsNamingTheCondition) {
  EXPECT_EQ(CheckedIndex(2, 3), 2);
  EXPECT_DEATH(CheckedIndex(3, 3),
               "check_test.cc:[0-9]+: check failed: index >= 0 && index < size");
}

}  // namespace
