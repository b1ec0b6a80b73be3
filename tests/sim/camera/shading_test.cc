// The renderer's inner-loop helpers against their plain definitions.
#include "sim/camera/shading.h"

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "gtest/gtest.h"

namespace uavrecon::camera::internal {
namespace {

TEST(ShadingTest, FastLog2IsWithinTwoTenThousandths) {
  for (float x = 1e-6f; x < 1e6f; x *= 1.37f) EXPECT_NEAR(FastLog2(x), std::log2(x), 2e-4) << x;
}

// Culling never drops a ray that meets the bounds: rays aimed at points on the surface of the
// bounding cylinder's box pass; the four-wide path agrees with the scalar test lane by lane.
TEST(ShadingTest, CullingKeepsRaysThatReachTheBoundsAndMatchesTheScalarTest) {
  const ObjectBound bound{{-1.01f, -1.01f, -0.01f}, {1.01f, 1.01f, 4.51f}, 1.01f * 1.01f};
  const float origin[3] = {4.0f, 0.3f, 2.0f};
  int checked = 0;
  for (int i = 0; i < 400; ++i) {
    float dx[16], dy[16], dz[16];
    int valid[16];
    for (int j = 0; j < 16; ++j) {
      // Targets inside the cylinder (must pass) and around it (either answer).
      const float angle = 0.37f * (16 * i + j), radius = 0.02f * ((16 * i + j) % 100);
      const float target[3] = {radius * std::cos(angle), radius * std::sin(angle), 0.011f * ((i * 7 + j) % 500)};
      dx[j] = target[0] - origin[0];
      dy[j] = target[1] - origin[1];
      dz[j] = j == 5 ? 0.0f : target[2] - origin[2];  // and one exactly horizontal ray
      valid[j] = j == 3 ? 0 : -1;                      // and one inactive lane
    }
    CullRays(bound, origin, dx, dy, dz, 16, valid);
    for (int j = 0; j < 16; ++j) {
      const bool scalar = j != 3 && MayHitObject(bound, origin, dx[j], dy[j], dz[j]);
      EXPECT_EQ(valid[j] != 0, scalar) << i << " " << j;
      const float radius = 0.02f * ((16 * i + j) % 100);
      const float z = j == 5 ? origin[2] : 0.011f * ((i * 7 + j) % 500);
      if (j != 3 && radius <= 1.0f && z <= 4.5f) {
        EXPECT_TRUE(scalar) << i << " " << j;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 2000);
}

// The row form of PrepareSurface, four columns at a time, against the single hit, bit for bit:
// random directions, normals of any length (and zero light), grazing and near hits, a span
// with a scalar tail.
TEST(ShadingTest, PrepareSurfaceRowGivesEachHitsBits) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), depth(0.05f, 30.0f);
  ShadeParams p;
  p.ambient = 0.3f;
  p.light[0] = 0.48f, p.light[1] = -0.6f, p.light[2] = 0.64f;
  p.object_lod_offset = -3.7f;
  const int width = 203;
  RowRays row(width);
  RowSurfaces surfaces(width);
  std::vector<float> t(width);
  for (int trial = 0; trial < 50; ++trial) {
    for (int x = 0; x < width; ++x) {
      row.dx[x] = unit(rng), row.dy[x] = unit(rng), row.dz[x] = 1.0f;
      row.inverse_norm[x] = 1.0f / std::sqrt(row.dx[x] * row.dx[x] + row.dy[x] * row.dy[x] + 1.0f);
      const float scale = x % 7 == 0 ? 0.001f : 1.0f + 3.0f * (x % 3);
      surfaces.Set(x, {{scale * unit(rng), scale * unit(rng), scale * unit(rng)}, unit(rng), unit(rng)});
      t[x] = x % 11 == 0 ? 0.01f : depth(rng);
    }
    const int x0 = trial % 5, x1 = width - trial % 4;
    PrepareSurfaceRow(p, row, t.data(), x0, x1, &surfaces);
    for (int x = x0; x < x1; ++x) {
      const TexturedHit expected =
          PrepareSurface(p, row.dx[x], row.dy[x], row.dz[x], row.inverse_norm[x], t[x], surfaces.Surface(x));
      ASSERT_EQ(std::memcmp(&surfaces.lod[x], &expected.lod, sizeof(float)), 0) << trial << " " << x;
      ASSERT_EQ(std::memcmp(&surfaces.light[x], &expected.light, sizeof(float)), 0) << trial << " " << x;
    }
  }
}

// Every column of TraceRowToGround (AVX2 eight at a time where the CPU has it, SSE4.1 four at a
// time, then scalar) against its scalar form, bit for bit: rows looking down at the ground,
// along the horizon and up at the sky, from above and below the ground plane, of widths with
// every tail.
TEST(ShadingTest, TraceRowToGroundGivesEachColumnsScalarBits) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  const world::Texture ground(std::vector<float>(16, 0.5f), 4, 4, 1.0);
  ShadeParams p;
  p.ground_texture = &ground;
  p.ground_lod_offset = 2.3f;
  for (int trial = 0; trial < 60; ++trial) {
    const int width = 97 + trial % 11;
    const float o[3] = {5 * unit(rng), 5 * unit(rng), trial % 6 == 0 ? -1.0f : 0.5f + 4 * (unit(rng) + 1)};
    const float base[3] = {unit(rng), unit(rng), trial % 3 == 0 ? -0.02f * unit(rng) : unit(rng)};
    const float column0[3] = {unit(rng), unit(rng), 0.3f * unit(rng)};
    std::vector<float> a(width + 3);
    for (int x = 0; x < width + 3; ++x) a[x] = (x - width / 2.0f) / 400.0f;
    RowRays row(width), expected(width);
    TraceRowToGround(p, o, base, column0, a.data(), width, &row);
    for (int x = 0; x < width; ++x) TraceColumnToGround(p, o, base, column0, a[x], x, &expected);
    for (const auto member : {&RowRays::dx, &RowRays::dy, &RowRays::dz, &RowRays::inverse_norm, &RowRays::ground_t,
                              &RowRays::ground_x, &RowRays::ground_y, &RowRays::ground_lod}) {
      ASSERT_EQ(std::memcmp((row.*member).data(), (expected.*member).data(), sizeof(float) * width), 0) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace uavrecon::camera::internal
