#include "sim/world/texture.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/world/procedural_textures.h"

namespace uavrecon::world {
namespace {

using ::testing::HasSubstr;

uavrecon::v1::TextureSpec Spec(uavrecon::v1::TextureKind kind, double tile_m = 1.0) {
  uavrecon::v1::TextureSpec spec;
  spec.set_kind(kind);
  spec.set_tile_size_m(tile_m);
  return spec;
}

double Mean(const Texture& t, int level_samples = 64) {
  double sum = 0;
  for (int y = 0; y < level_samples; ++y)
    for (int x = 0; x < level_samples; ++x)
      sum += t.SampleLevel(0, (x + 0.5) / level_samples * t.tile_width_m(), (y + 0.5) / level_samples * t.tile_height_m());
  return sum / (level_samples * level_samples);
}

TEST(TextureTest, MipChainHalvesToOneTexelAndKeepsTheMean) {
  auto texture = Texture::FromSpec(Spec(uavrecon::v1::SCRATCHED_METAL), 1);
  ASSERT_TRUE(texture.ok()) << texture.status();
  EXPECT_EQ(texture->width(), kProceduralTextureSize);
  EXPECT_EQ(texture->level_count(), 11);  // 1024 .. 1
  double full_mean = 0;
  for (int y = 0; y < texture->height(); ++y)
    for (int x = 0; x < texture->width(); ++x) full_mean += texture->Texel(x, y);
  full_mean /= texture->width() * texture->height();
  EXPECT_NEAR(texture->SampleLevel(texture->level_count() - 1, 0.3, 0.7), full_mean, 1e-4);
}

TEST(TextureTest, SamplingIsPeriodicInBothDirectionsIncludingNegative) {
  auto texture = Texture::FromSpec(Spec(uavrecon::v1::BARK, 0.5), 2);
  ASSERT_TRUE(texture.ok());
  for (double u : {0.013, 0.21, 0.49}) {
    for (double v : {0.001, 0.3}) {
      const float a = texture->Sample(u, v, 0.002);
      EXPECT_NEAR(texture->Sample(u + 0.5, v, 0.002), a, 1e-5);
      EXPECT_NEAR(texture->Sample(u - 1.5, v - 0.5, 0.002), a, 1e-5);
    }
  }
}

TEST(TextureTest, LargerFootprintReadsSmootherLevels) {
  auto texture = Texture::FromSpec(Spec(uavrecon::v1::SCRATCHED_METAL), 3);
  ASSERT_TRUE(texture.ok());
  // Variance of samples along a line falls as the footprint grows: the filter removes detail
  // that would alias instead of returning arbitrary texels.
  auto variance = [&](double footprint_m) {
    double sum = 0, sum2 = 0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
      const double s = texture->Sample(i * 0.0137, 0.4 + i * 0.0031, footprint_m);
      sum += s;
      sum2 += s * s;
    }
    return sum2 / n - (sum / n) * (sum / n);
  };
  const double fine = variance(0.001), mid = variance(0.02), coarse = variance(0.3);
  EXPECT_GT(fine, mid);
  EXPECT_GT(mid, coarse);
  EXPECT_LT(coarse, 0.2 * fine);
}

// The four-wide sampler the renderer uses gives exactly SampleAtLod's values, whether the four
// samples share a mip level or not.
TEST(TextureTest, FourWideSamplingEqualsScalarSampling) {
  auto texture = Texture::FromSpec(Spec(uavrecon::v1::GRAVEL, 2.0), 4);
  ASSERT_TRUE(texture.ok());
  for (int i = 0; i < 500; ++i) {
    float u[4], v[4], lod[4], four[4];
    for (int j = 0; j < 4; ++j) {
      u[j] = -3.0f + 0.0131f * (4 * i + j);
      v[j] = 5.0f - 0.0077f * (4 * i + j);
      // Shared levels for most groups, mixed ones (and values outside the chain) for some.
      lod[j] = i % 5 == 0 ? -1.0f + 0.9f * j * (i % 13) : 0.02f * (i % 600) + 0.001f * j;
    }
    texture->SampleAtLod4(u, v, lod, four);
    for (int j = 0; j < 4; ++j) EXPECT_EQ(four[j], texture->SampleAtLod(u[j], v[j], lod[j])) << i << " " << j;
  }
}

// SampleAtLodInterleaved over `samples` (quadruples u_m, v_m, lod, unused) gives every sample
// SampleAtLod's bits.
void ExpectInterleavedSamplingEqualsScalar(const Texture& texture, const std::vector<float>& samples) {
  const int count = static_cast<int>(samples.size() / 4);
  std::vector<float> albedo(count);
  texture.SampleAtLodInterleaved(samples.data(), count, albedo.data());
  for (int i = 0; i < count; ++i) {
    EXPECT_EQ(albedo[i], texture.SampleAtLod(samples[4 * i], samples[4 * i + 1], samples[4 * i + 2])) << i;
  }
}

// The interleaved batch the renderer uses gives SampleAtLod's values for every sample, whether
// a group of four shares a level or not, and for a count that is not a multiple of four.
TEST(TextureTest, InterleavedSamplingEqualsScalarSampling) {
  auto texture = Texture::FromSpec(Spec(uavrecon::v1::GRAVEL, 2.0), 4);
  ASSERT_TRUE(texture.ok());
  const int count = 2003;
  std::vector<float> samples(4 * count);
  for (int i = 0; i < count; ++i) {
    samples[4 * i] = -3.0f + 0.0131f * i;
    samples[4 * i + 1] = 5.0f - 0.0077f * i;
    samples[4 * i + 2] = i % 7 == 0 ? -1.0f + 0.37f * (i % 41) : 0.02f * (i % 600);
    samples[4 * i + 3] = 0.5f;  // the renderer's light: not read
  }
  ExpectInterleavedSamplingEqualsScalar(*texture, samples);
}

// Runs of samples that share their level, as a row of the renderer gives (the eight-wide
// AVX2 path where the CPU has it), broken now and then by eights that span two levels, with
// blends on both sides of the 1/64 threshold and coordinates on both sides of zero: every
// sample still gets SampleAtLod's bits.
TEST(TextureTest, EightWideInterleavedSamplingEqualsScalarSampling) {
  auto texture = Texture::FromSpec(Spec(uavrecon::v1::SCRATCHED_METAL, 1.5), 5);
  ASSERT_TRUE(texture.ok());
  const int count = 4005;
  std::vector<float> samples(4 * count);
  for (int i = 0; i < count; ++i) {
    samples[4 * i] = -2.0f + 0.0011f * i;
    samples[4 * i + 1] = 1.0f - 0.0009f * i;
    // From below level 0 to beyond the last (10) in steps of 0.003, so that most eights share
    // a level and some of those blend on both sides of 1/64; a jump to level 3 at every 101st.
    samples[4 * i + 2] = i % 101 == 0 ? 3.5f : -0.5f + 0.003f * i;
    samples[4 * i + 3] = 0.0f;
  }
  ExpectInterleavedSamplingEqualsScalar(*texture, samples);
}

// Eights whose finer levels are two adjacent ones, in every pattern of lanes and at every
// pair of levels up to the top (where the upper lanes cannot blend), with blends on both sides
// of 1/64 in both sets of lanes; and eights over three levels, which the eight-wide path
// leaves to the four-wide one: every sample still gets SampleAtLod's bits.
TEST(TextureTest, EightsAcrossTwoLevelsEqualScalarSampling) {
  auto texture = Texture::FromSpec(Spec(uavrecon::v1::GRAVEL, 1.0), 6);
  ASSERT_TRUE(texture.ok());
  const int top = texture->level_count() - 1;
  std::vector<float> samples;
  const float blends[4] = {0.0f, 0.01f, 1.0f / 64, 0.7f};
  for (int lower = 0; lower < top; ++lower) {
    for (int pattern = 1; pattern < 255; pattern += 7) {  // which lanes are one level up
      for (int lane = 0; lane < 8; ++lane) {
        const int n = static_cast<int>(samples.size() / 4);
        const bool up = (pattern >> lane) & 1;
        samples.push_back(-1.3f + 0.0173f * n);
        samples.push_back(0.7f - 0.0119f * n);
        samples.push_back(static_cast<float>(lower + (up ? 1 : 0)) + blends[(n + lower) % 4]);
        samples.push_back(0.0f);
      }
    }
  }
  for (int lane = 0; lane < 8; ++lane) {  // three levels, and lods clamped at both ends
    const float lods[8] = {1.2f, 2.5f, 3.0f, 1.9f, -0.5f, 40.0f, 2.0f, 1.0f};
    samples.insert(samples.end(), {0.31f * lane, -0.17f * lane, lods[lane], 0.0f});
  }
  ExpectInterleavedSamplingEqualsScalar(*texture, samples);
}

// Level 0 sampled at points that straddle the tile's edges (the last column's neighbour is the
// first, through the padding column) equals the bilinear formula over Texel() with wrapped
// indices, scalar and four-wide.
TEST(TextureTest, BilinearLookupsWrapAcrossTheTilesEdges) {
  auto texture = Texture::FromSpec(Spec(uavrecon::v1::GRAVEL, 2.0), 4);
  ASSERT_TRUE(texture.ok());
  const int w = texture->width(), h = texture->height();
  const float texels_per_m = static_cast<float>(w / texture->tile_width_m());
  int across_the_edge = 0;
  for (int i = 0; i < 400; ++i) {
    float u[4], v[4], lod[4] = {0, 0, 0, 0}, four[4];
    for (int j = 0; j < 4; ++j) {
      // Around u = 0 and u = tile (x0 = w - 1), some v at the edge too, some far out.
      u[j] = (i % 2 == 0 ? 0.0f : 2.0f) + 0.0009f * ((4 * i + j) % 7 - 3) + (i % 5 == 0 ? -6.0f : 0.0f);
      v[j] = 0.0113f * (4 * i + j) - 1.0f;
    }
    texture->SampleAtLod4(u, v, lod, four);
    for (int j = 0; j < 4; ++j) {
      const float x = u[j] * texels_per_m - 0.5f, y = v[j] * texels_per_m - 0.5f;
      const float fx = std::floor(x), fy = std::floor(y), ax = x - fx, ay = y - fy;
      const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
      const int x0 = ix & (w - 1), x1 = (ix + 1) & (w - 1), y0 = iy & (h - 1), y1 = (iy + 1) & (h - 1);
      across_the_edge += x1 == 0 ? 1 : 0;
      const float top = texture->Texel(x0, y0) + ax * (texture->Texel(x1, y0) - texture->Texel(x0, y0));
      const float bottom = texture->Texel(x0, y1) + ax * (texture->Texel(x1, y1) - texture->Texel(x0, y1));
      const float expected = top + ay * (bottom - top);
      EXPECT_EQ(texture->SampleLevel(0, u[j], v[j]), expected) << i << " " << j;
      EXPECT_EQ(four[j], expected) << i << " " << j;
    }
  }
  EXPECT_GT(across_the_edge, 100);
}

TEST(TextureTest, ProceduralTexturesAreDeterministicPerSeed) {
  for (auto kind : {uavrecon::v1::SCRATCHED_METAL, uavrecon::v1::BARK, uavrecon::v1::GRAVEL}) {
    auto a = GenerateProceduralTexture(kind, 256, 5);
    auto b = GenerateProceduralTexture(kind, 256, 5);
    auto c = GenerateProceduralTexture(kind, 256, 6);
    ASSERT_TRUE(a.ok() && b.ok() && c.ok());
    EXPECT_EQ(*a, *b);
    EXPECT_NE(*a, *c);
  }
}

TEST(TextureTest, ContrastMatchesTheThesisCharacter) {
  // Standard deviation of albedo: corner-rich textures are high-contrast, plywood and glass
  // are low-contrast (thesis 5.1.1).
  auto stddev = [](uavrecon::v1::TextureKind kind) {
    auto texels = GenerateProceduralTexture(kind, 256, 1);
    const double mean = std::accumulate(texels->begin(), texels->end(), 0.0) / texels->size();
    double sum2 = 0;
    for (float t : *texels) sum2 += (t - mean) * (t - mean);
    return std::sqrt(sum2 / texels->size());
  };
  const double metal = stddev(uavrecon::v1::SCRATCHED_METAL), bark = stddev(uavrecon::v1::BARK);
  const double plywood = stddev(uavrecon::v1::PLYWOOD), glass = stddev(uavrecon::v1::GLASS);
  EXPECT_GT(metal, 2 * plywood);
  EXPECT_GT(bark, 2 * plywood);
  EXPECT_GT(metal, 2 * glass);
  EXPECT_LT(glass, 0.06);
}

TEST(TextureTest, ImageTextureLoadsAsGreyscalePowerOfTwo) {
  const std::filesystem::path dir = ::testing::TempDir();
  cv::Mat image(300, 500, CV_8UC3, cv::Scalar(10, 200, 90));
  ASSERT_TRUE(cv::imwrite((dir / "wall.png").string(), image));
  auto spec = Spec(uavrecon::v1::IMAGE, 2.0);
  spec.set_image_path("wall.png");
  auto texture = Texture::FromSpec(spec, 0, dir);
  ASSERT_TRUE(texture.ok()) << texture.status();
  EXPECT_EQ(texture->width(), 256);
  EXPECT_EQ(texture->height(), 256);
  EXPECT_NEAR(texture->tile_width_m(), 2.0, 1e-12);
  // BGR (10, 200, 90) -> grey 0.299 R + 0.587 G + 0.114 B = 145.5 -> 0.57.
  EXPECT_NEAR(Mean(*texture), 145.5 / 255.0, 0.01);
}

TEST(TextureTest, MissingAndBrokenImagesAreClearErrors) {
  const std::filesystem::path dir = ::testing::TempDir();
  auto spec = Spec(uavrecon::v1::IMAGE);
  spec.set_image_path("nope.png");
  auto missing = Texture::FromSpec(spec, 0, dir);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("nope.png"));
  std::ofstream(dir / "broken.png") << "not a png";
  spec.set_image_path("broken.png");
  auto broken = Texture::FromSpec(spec, 0, dir);
  EXPECT_EQ(broken.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(broken.status().message()), HasSubstr("broken.png"));
}

}  // namespace
}  // namespace uavrecon::world
