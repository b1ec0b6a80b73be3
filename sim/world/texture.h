// Surface textures with a physical scale, mip-mapped and sampled with trilinear filtering.
//
// A texture is one tile of `tile_width_m` x `tile_height_m` that repeats over the surface.
// Surface coordinates (u, v) are in metres. Levels halve the resolution down to one texel, so a
// sample whose footprint covers many texels reads a pre-filtered level instead of aliasing.
#ifndef UAVRECON_SIM_WORLD_TEXTURE_H_
#define UAVRECON_SIM_WORLD_TEXTURE_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <vector>

#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif

#include "absl/status/statusor.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::world {

class Texture {
 public:
  // A texture from greyscale albedo texels in [0, 1], row-major `width` x `height` (each a power
  // of two from 1 to 32768). Requires texels.size() == width * height.
  Texture(std::vector<float> texels, int width, int height, double tile_width_m);

  // The texture a spec names: procedural kinds are generated deterministically from `seed`;
  // IMAGE loads a PNG/JPEG (resolved against `base_dir`) as greyscale. INVALID_ARGUMENT or
  // NOT_FOUND, naming the file, when an image cannot be read.
  static absl::StatusOr<Texture> FromSpec(const uavrecon::v1::TextureSpec& spec, uint64_t seed,
                                          const std::filesystem::path& base_dir = {});

  // Albedo in [0, 1] at surface coordinates (u_m, v_m) for a sample that covers `footprint_m`
  // of surface (the pixel's size projected onto the surface). Trilinear: bilinear within the
  // two mip levels that bracket the footprint, blended. Thread-safe (const).
  float Sample(float u_m, float v_m, float footprint_m) const {
    // Level of detail: log2 of the texels the footprint covers at level 0.
    const float texels = std::max(footprint_m * texels_per_m_, 1e-9f);
    return SampleAtLod(u_m, v_m, std::log2(texels));
  }

  // Trilinear sample at level of detail `lod` = log2 of the level-0 texels the sample covers
  // (clamped to the chain; lod = log2(footprint_m) + log2_texels_per_m()). For callers that
  // compute the level of detail themselves, e.g. in the log domain without a square root.
  float SampleAtLod(float u_m, float v_m, float lod) const {
    lod = std::clamp(lod, 0.0f, static_cast<float>(level_count() - 1));
    const int fine = static_cast<int>(lod);
    const float blend = lod - fine;
    const float a = SampleLevel(fine, u_m, v_m);
    // Blends under 1/64 are below what an 8-bit image can show: skip the second level.
    if (blend < 1.0f / 64 || fine + 1 >= level_count()) return a;
    return a + blend * (SampleLevel(fine + 1, u_m, v_m) - a);
  }
  // SampleAtLod for four samples at once (SSE4.1 where available): the same arithmetic, so the
  // same results as four SampleAtLod calls.
  void SampleAtLod4(const float* u_m, const float* v_m, const float* lod, float* albedo) const;
  // SampleAtLod for `count` samples stored as interleaved quadruples of floats (u_m, v_m, lod,
  // anything; 16 bytes each, as the renderer's hits), into albedo[0, count): the same bits.
  // Eight at a time with AVX2 where the CPU has it (texture_kernels.h), else four.
  void SampleAtLodInterleaved(const float* samples, int count, float* albedo) const;

  // log2 of the level-0 texels per metre along u.
  float log2_texels_per_m() const { return std::log2(texels_per_m_); }

  // Bilinear sample of one level (0 = full resolution). Exposed for tests.
  float SampleLevel(int level, float u_m, float v_m) const {
    const Level& l = levels_[level];
    // Texel centres sit at half-integers.
    const float x = u_m * l.texels_per_m - 0.5f;
    const float y = v_m * l.texels_per_m - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float ax = x - fx, ay = y - fy;
    // Masking wraps any (also negative) coordinate: the tile repeats. Column x0 + 1 is the
    // wrapped neighbour, also at the last column (the padding column repeats column 0).
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    const int x0 = ix & (l.width - 1);
    const int y0 = iy & (l.height - 1), y1 = (iy + 1) & (l.height - 1);
    const float* row0 = l.texels.data() + y0 * l.stride;
    const float* row1 = l.texels.data() + y1 * l.stride;
    const float top = row0[x0] + ax * (row0[x0 + 1] - row0[x0]);
    const float bottom = row1[x0] + ax * (row1[x0 + 1] - row1[x0]);
    return top + ay * (bottom - top);
  }

  int level_count() const { return static_cast<int>(levels_.size()); }
  int width() const { return levels_.front().width; }
  int height() const { return levels_.front().height; }
  double tile_width_m() const { return tile_width_m_; }
  double tile_height_m() const { return tile_width_m_ * height() / width(); }
  // Texel at full resolution (for tests and image export).
  float Texel(int x, int y) const { return levels_.front().texels[y * levels_.front().stride + x]; }

 private:
  struct Level {
    int width;
    int height;
    float texels_per_m;
    // Rows of width + 1 texels: the last repeats the row's first, so a bilinear lookup reads
    // its two horizontal neighbours as one 8-byte pair, also across the wrap.
    int stride;
    std::vector<float> texels;
  };
  // Levels of the largest texture (2^(kMaxLevels - 1) texels a side) and so of any.
  static constexpr int kMaxLevels = 16;
  static Level PaddedLevel(int width, int height, float texels_per_m, const std::vector<float>& texels);
#if defined(__SSE4_1__)
  // SampleAtLod4's fast path: false (and *albedo unset) unless the four share their finer level.
  bool SampleAtLod4(__m128 u, __m128 v, __m128 lod, __m128* albedo) const;
#endif
  std::vector<Level> levels_;
  double tile_width_m_;
  float texels_per_m_;  // at level 0, along u
};

}  // namespace uavrecon::world

#endif  // UAVRECON_SIM_WORLD_TEXTURE_H_
