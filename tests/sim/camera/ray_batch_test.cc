// ShadeRayBatch against ShadeSample ray by ray, bit for bit: rays in every direction from
// cameras above the ground and below it, hitting a round object (its hits from
// IntersectRoundObject), the textured ground patch, the plain ground beyond it and the sky,
// with and without a ground, at batch sizes with and without a partial block of four.
#include "sim/camera/ray_batch.h"

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "gtest/gtest.h"
#include "sim/camera/round_object.h"

namespace uavrecon::camera::internal {
namespace {

world::Texture NoiseTexture(uint32_t seed, int side, double tile_width_m) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> albedo(0.05f, 0.95f);
  std::vector<float> texels(static_cast<size_t>(side) * side);
  for (float& texel : texels) texel = albedo(rng);
  return world::Texture(std::move(texels), side, side, tile_width_m);
}

struct Counts {
  int object = 0, textured_ground = 0, plain_ground = 0, sky = 0;
};

// Shades `n` random rays from `origin` both ways and expects the same bits; counts the kinds.
void ExpectBatchGivesEachRaysBits(const ShadeParams& shade, const RoundObject& object, const float origin[3], int n,
                                  std::mt19937* rng, Counts* counts) {
  std::uniform_real_distribution<float> lateral(-1.6f, 1.6f), across(-1.2f, 1.2f), up(0.0f, 2.7f);
  RayBatch batch(n);
  for (int i = 0; i < n; ++i) {
    // Every other ray towards a point of the object's box, the others anywhere.
    const bool aimed = i % 2 == 0;
    batch.rays.dx[i] = aimed ? across(*rng) - origin[0] : lateral(*rng);
    batch.rays.dy[i] = aimed ? across(*rng) - origin[1] : lateral(*rng);
    batch.rays.dz[i] = aimed ? up(*rng) - origin[2] : lateral(*rng);
    const RoundHit hit = IntersectRoundObject(object, origin, batch.rays.dx[i], batch.rays.dy[i], batch.rays.dz[i]);
    batch.object_t[i] = hit.t;
    if (hit.t < kInf) batch.surfaces.Set(i, hit.surface);
  }
  const RayBatch given = batch;
  std::vector<float> radiance(n, -1.0f);
  ShadeRayBatch(shade, origin, n, &batch, radiance.data());
  for (int i = 0; i < n; ++i) {
    SampleClass sample_class;
    float depth;
    const float expected = ShadeSample(shade, origin, given.rays.dx[i], given.rays.dy[i], given.rays.dz[i],
                                       given.object_t[i], given.surfaces.Surface(i), &sample_class, &depth);
    ASSERT_EQ(std::bit_cast<uint32_t>(radiance[i]), std::bit_cast<uint32_t>(expected))
        << "ray " << i << " of " << n << ": " << radiance[i] << " vs " << expected;
    if (sample_class == SampleClass::kObject) ++counts->object;
    if (sample_class == SampleClass::kSky) ++counts->sky;
    if (sample_class == SampleClass::kGround) {
      ++(expected == shade.ground_plain_albedo * shade.ground_light ? counts->plain_ground : counts->textured_ground);
    }
  }
}

TEST(RayBatchTest, ShadesEachRayAsShadeSampleDoes) {
  const world::Texture object_texture = NoiseTexture(1, 64, 0.5);
  const world::Texture ground_texture = NoiseTexture(2, 64, 2.0);
  ShadeParams shade;
  shade.object_texture = &object_texture;
  shade.ground_texture = &ground_texture;
  shade.ambient = 0.3f;
  shade.light[0] = 0.48f, shade.light[1] = 0.6f, shade.light[2] = 0.64f;
  shade.ground_light = shade.ambient + (1.0f - shade.ambient) * shade.light[2];
  shade.ground_half_m = 6.0f;
  shade.ground_plain_albedo = 0.45f;
  shade.sky = 0.85f;
  shade.object_lod_offset = -7.5f;
  shade.ground_lod_offset = -8.0f;
  const RoundObject dome{1.0, 1.5, true, 1.0};
  std::mt19937 rng(5);
  Counts counts;
  const float above[3] = {2.5f, -1.0f, 1.2f}, far_above[3] = {-9.0f, 4.0f, 6.0f}, below[3] = {3.0f, 0.0f, -0.5f};
  for (const float* origin : {above, far_above, below}) {
    for (int n : {1, 3, 4, 17, 1024}) ExpectBatchGivesEachRaysBits(shade, dome, origin, n, &rng, &counts);
  }
  ShadeParams no_ground = shade;
  no_ground.ground_texture = nullptr;
  ExpectBatchGivesEachRaysBits(no_ground, dome, above, 257, &rng, &counts);
  // Every kind of ray was among them, many times.
  EXPECT_GT(counts.object, 100);
  EXPECT_GT(counts.textured_ground, 100);
  EXPECT_GT(counts.plain_ground, 100);
  EXPECT_GT(counts.sky, 100);
}

}  // namespace
}  // namespace uavrecon::camera::internal
