// The portable libm: the tunable that pins it, and that this test process runs it (its main,
// tests/test_main.cc, called EnsurePortableLibm as the server's and the CLI's do).
#include "sim/numerics/portable_libm.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace uavrecon::numerics {
namespace {

using ::testing::HasSubstr;

uint64_t Bits(double x) {
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

TEST(PortableGlibcTunablesTest, MasksFmaWhenNothingIsSet) {
  EXPECT_EQ(PortableGlibcTunables(""), "glibc.cpu.hwcaps=-FMA,-FMA4");
}

TEST(PortableGlibcTunablesTest, KeepsOtherTunablesInOrder) {
  EXPECT_EQ(PortableGlibcTunables("glibc.malloc.check=3:glibc.malloc.tcache_count=0"),
            "glibc.malloc.check=3:glibc.malloc.tcache_count=0:glibc.cpu.hwcaps=-FMA,-FMA4");
}

TEST(PortableGlibcTunablesTest, AddsToAnExistingHwcapsList) {
  EXPECT_EQ(PortableGlibcTunables("glibc.cpu.hwcaps=-AVX2:glibc.malloc.check=3"),
            "glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4:glibc.malloc.check=3");
}

TEST(PortableGlibcTunablesTest, DoesNotRepeatMasksAlreadyThere) {
  EXPECT_EQ(PortableGlibcTunables("glibc.cpu.hwcaps=-FMA4,-AVX,-FMA"),
            "glibc.cpu.hwcaps=-FMA4,-AVX,-FMA");
  EXPECT_EQ(PortableGlibcTunables(PortableGlibcTunables("")), PortableGlibcTunables(""));
}

TEST(PortableLibmTest, ThisProcessRunsTheSse2Variants) {
  EXPECT_TRUE(LibmIsPortable());
  EXPECT_EQ(LibmVariant(), "sse2");
  // The re-executed process does not pass its marker on to children.
  EXPECT_EQ(std::getenv("UAVRECON_PORTABLE_LIBM_REEXEC"), nullptr);
}

TEST(PortableLibmTest, ARestartedProcessCarriesTheTunable) {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables == nullptr) GTEST_SKIP() << "this CPU has no FMA: nothing to mask, no restart";
  EXPECT_THAT(std::string(tunables), HasSubstr("-FMA"));
}

// Arguments where glibc 2.36's FMA and SSE2 variants round differently (found on 2e5 values,
// docs/determinism.md): here they must give the SSE2 results, whatever the CPU.
TEST(PortableLibmTest, FunctionsGiveTheSse2ResultsWhereTheVariantsDiffer) {
  volatile double sin_x = 0x1.0775719dcac4cp-3, cos_x = 0x1.05e0e676c7c40p-1,
                  exp_x = 0x1.7f1613857d17ap-9, log_x = 0x1.0f5c28d03d39fp+0,
                  pow_x = 0x1.639e6742a5e7fp-2, atan2_y = 0x1.117228197718cp-2;
  EXPECT_EQ(Bits(std::sin(sin_x)), Bits(0x1.06bb931a9051ep-3));           // FMA: ...51fp-3
  EXPECT_EQ(Bits(std::cos(cos_x)), Bits(0x1.be7972bf15481p-1));           // FMA: ...548p-1
  EXPECT_EQ(Bits(std::exp(exp_x)), Bits(0x1.00bfd2c4074fcp+0));           // FMA: ...4fbp+0
  EXPECT_EQ(Bits(std::log(log_x)), Bits(0x1.dd56bd6bcf974p-5));           // FMA: ...973p-5
  EXPECT_EQ(Bits(std::pow(pow_x, 1.37)), Bits(0x1.e0ea2665c95dep-3));     // FMA: ...5ddp-3
  EXPECT_EQ(Bits(std::atan2(atan2_y, 1.7)), Bits(0x1.3f17fa5598112p-3));  // FMA: ...111p-3
}

}  // namespace
}  // namespace uavrecon::numerics
