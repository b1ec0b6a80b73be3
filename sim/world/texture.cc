#include "sim/world/texture.h"

#include <algorithm>
#include <array>
#include <cmath>

#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif

#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "base/cpu_features.h"
#include "opencv2/imgcodecs.hpp"
#include "opencv2/imgproc.hpp"
#include "sim/world/procedural_textures.h"
#include "sim/world/texture_kernels.h"

namespace uavrecon::world {
namespace {

[[maybe_unused]] bool IsPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

int FloorPowerOfTwo(int n) {
  int p = 1;
  while (p * 2 <= n) p *= 2;
  return p;
}

// Wraps integer texel coordinates into [0, size) (size is a power of two).
int Wrap(int i, int size) { return i & (size - 1); }

#if defined(__SSE4_1__)
// Bilinear samples of one level at four points: SampleLevel's arithmetic, lane by lane. Each
// sample's two texels of a row are one 8-byte load (the padding column makes x0 + 1 the
// wrapped neighbour).
__m128 SampleLevel4(const float* texels, int width, int height, int stride, float texels_per_m, __m128 u_m,
                    __m128 v_m) {
  const __m128 scale = _mm_set1_ps(texels_per_m), half = _mm_set1_ps(0.5f);
  const __m128 x = _mm_sub_ps(_mm_mul_ps(u_m, scale), half);
  const __m128 y = _mm_sub_ps(_mm_mul_ps(v_m, scale), half);
  const __m128 fx = _mm_floor_ps(x), fy = _mm_floor_ps(y);
  const __m128 ax = _mm_sub_ps(x, fx), ay = _mm_sub_ps(y, fy);
  const __m128i ix = _mm_cvttps_epi32(fx), iy = _mm_cvttps_epi32(fy);
  const __m128i x_mask = _mm_set1_epi32(width - 1), y_mask = _mm_set1_epi32(height - 1);
  const __m128i row_stride = _mm_set1_epi32(stride);
  const __m128i x0 = _mm_and_si128(ix, x_mask);
  const __m128i row0 = _mm_mullo_epi32(_mm_and_si128(iy, y_mask), row_stride);
  const __m128i row1 = _mm_mullo_epi32(_mm_and_si128(_mm_add_epi32(iy, _mm_set1_epi32(1)), y_mask), row_stride);
  alignas(16) int i0[4], i1[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(i0), _mm_add_epi32(row0, x0));
  _mm_store_si128(reinterpret_cast<__m128i*>(i1), _mm_add_epi32(row1, x0));
  // (left, right) of samples 0 and 1, then of 2 and 3; split into left and right vectors.
  auto pairs = [texels](int a, int b) {
    const __m128 low = _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(texels + a));
    return _mm_loadh_pi(low, reinterpret_cast<const __m64*>(texels + b));
  };
  const __m128 top01 = pairs(i0[0], i0[1]), top23 = pairs(i0[2], i0[3]);
  const __m128 bottom01 = pairs(i1[0], i1[1]), bottom23 = pairs(i1[2], i1[3]);
  const __m128 t00 = _mm_shuffle_ps(top01, top23, _MM_SHUFFLE(2, 0, 2, 0));
  const __m128 t01 = _mm_shuffle_ps(top01, top23, _MM_SHUFFLE(3, 1, 3, 1));
  const __m128 t10 = _mm_shuffle_ps(bottom01, bottom23, _MM_SHUFFLE(2, 0, 2, 0));
  const __m128 t11 = _mm_shuffle_ps(bottom01, bottom23, _MM_SHUFFLE(3, 1, 3, 1));
  const __m128 top = _mm_add_ps(t00, _mm_mul_ps(ax, _mm_sub_ps(t01, t00)));
  const __m128 bottom = _mm_add_ps(t10, _mm_mul_ps(ax, _mm_sub_ps(t11, t10)));
  return _mm_add_ps(top, _mm_mul_ps(ay, _mm_sub_ps(bottom, top)));
}
#endif

}  // namespace

#if defined(__SSE4_1__)
bool Texture::SampleAtLod4(__m128 u, __m128 v, __m128 lod, __m128* albedo) const {
  // Fast path: the four samples share their finer level (the usual case for neighbours).
  const __m128 clamped = _mm_min_ps(_mm_max_ps(lod, _mm_setzero_ps()), _mm_set1_ps(static_cast<float>(level_count() - 1)));
  const __m128i fine = _mm_cvttps_epi32(clamped);
  const int level = _mm_cvtsi128_si32(fine);
  if (_mm_movemask_epi8(_mm_cmpeq_epi32(fine, _mm_set1_epi32(level))) != 0xffff) return false;
  const Level& l = levels_[level];
  __m128 a = SampleLevel4(l.texels.data(), l.width, l.height, l.stride, l.texels_per_m, u, v);
  if (level + 1 < level_count()) {
    const __m128 blend = _mm_sub_ps(clamped, _mm_cvtepi32_ps(fine));
    // As SampleAtLod: blends under 1/64 keep the finer level alone.
    const __m128 blended = _mm_cmpge_ps(blend, _mm_set1_ps(1.0f / 64));
    if (_mm_movemask_ps(blended) != 0) {
      const Level& c = levels_[level + 1];
      const __m128 b = SampleLevel4(c.texels.data(), c.width, c.height, c.stride, c.texels_per_m, u, v);
      a = _mm_blendv_ps(a, _mm_add_ps(a, _mm_mul_ps(blend, _mm_sub_ps(b, a))), blended);
    }
  }
  *albedo = a;
  return true;
}
#endif

void Texture::SampleAtLod4(const float* u_m, const float* v_m, const float* lod, float* albedo) const {
#if defined(__SSE4_1__)
  __m128 a;
  if (SampleAtLod4(_mm_loadu_ps(u_m), _mm_loadu_ps(v_m), _mm_loadu_ps(lod), &a)) {
    _mm_storeu_ps(albedo, a);
    return;
  }
#endif
  for (int i = 0; i < 4; ++i) albedo[i] = SampleAtLod(u_m[i], v_m[i], lod[i]);
}

void Texture::SampleAtLodInterleaved(const float* samples, int count, float* albedo) const {
  int i = 0;
#if defined(__SSE4_1__)
  // Eight at a time with AVX2 where the CPU has it, else (and where eight span more than two
  // levels) four at a time: every sample gets SampleAtLod's bits whichever group it falls in.
  const bool eight_wide = count >= 8 && base::CpuHasAvx2();
  std::array<internal::TextureLevelView, kMaxLevels> views;
  if (eight_wide) {
    for (int level = 0; level < level_count(); ++level) {
      const Level& l = levels_[level];
      views[level] = {l.texels.data(), l.width, l.height, l.stride, l.texels_per_m};
    }
  }
  while (true) {
    if (eight_wide) i = internal::SampleAtLodInterleavedAvx2(views.data(), level_count(), samples, i, count, albedo);
    if (i + 4 > count) break;
    // Four (u, v, lod, any) samples, transposed into a vector of each.
    __m128 u = _mm_loadu_ps(samples + 4 * i), v = _mm_loadu_ps(samples + 4 * i + 4);
    __m128 lod = _mm_loadu_ps(samples + 4 * i + 8), rest = _mm_loadu_ps(samples + 4 * i + 12);
    _MM_TRANSPOSE4_PS(u, v, lod, rest);
    __m128 a;
    if (SampleAtLod4(u, v, lod, &a)) {
      _mm_storeu_ps(albedo + i, a);
    } else {
      for (int j = i; j < i + 4; ++j) albedo[j] = SampleAtLod(samples[4 * j], samples[4 * j + 1], samples[4 * j + 2]);
    }
    i += 4;
  }
#endif
  for (; i < count; ++i) albedo[i] = SampleAtLod(samples[4 * i], samples[4 * i + 1], samples[4 * i + 2]);
}

Texture::Level Texture::PaddedLevel(int width, int height, float texels_per_m, const std::vector<float>& texels) {
  Level level{width, height, texels_per_m, width + 1, {}};
  level.texels.resize(static_cast<size_t>(level.stride) * height);
  for (int y = 0; y < height; ++y) {
    const float* row = texels.data() + static_cast<size_t>(y) * width;
    float* padded = level.texels.data() + static_cast<size_t>(y) * level.stride;
    std::copy(row, row + width, padded);
    padded[width] = row[0];
  }
  return level;
}

Texture::Texture(std::vector<float> texels, int width, int height, double tile_width_m)
    : tile_width_m_(tile_width_m), texels_per_m_(static_cast<float>(width / tile_width_m)) {
  UAVRECON_CHECK(IsPowerOfTwo(width) && IsPowerOfTwo(height));
  UAVRECON_CHECK(texels.size() == static_cast<size_t>(width) * height);
  UAVRECON_CHECK(width <= (1 << (kMaxLevels - 1)) && height <= (1 << (kMaxLevels - 1)));
  // Box-filter each level from the previous one until a 1x1 level.
  std::vector<float> fine = std::move(texels);
  int fine_width = width, fine_height = height;
  float texels_per_m = texels_per_m_;
  while (true) {
    levels_.push_back(PaddedLevel(fine_width, fine_height, texels_per_m, fine));
    if (fine_width == 1 && fine_height == 1) break;
    const int coarse_width = std::max(1, fine_width / 2), coarse_height = std::max(1, fine_height / 2);
    std::vector<float> coarse(static_cast<size_t>(coarse_width) * coarse_height);
    for (int y = 0; y < coarse_height; ++y) {
      for (int x = 0; x < coarse_width; ++x) {
        const int x0 = Wrap(2 * x, fine_width), x1 = Wrap(2 * x + 1, fine_width);
        const int y0 = Wrap(2 * y, fine_height), y1 = Wrap(2 * y + 1, fine_height);
        coarse[y * coarse_width + x] = 0.25f * (fine[y0 * fine_width + x0] + fine[y0 * fine_width + x1] +
                                                fine[y1 * fine_width + x0] + fine[y1 * fine_width + x1]);
      }
    }
    texels_per_m = texels_per_m * coarse_width / fine_width;
    fine = std::move(coarse);
    fine_width = coarse_width;
    fine_height = coarse_height;
  }
}

absl::StatusOr<Texture> Texture::FromSpec(const uavrecon::v1::TextureSpec& spec, uint64_t seed,
                                          const std::filesystem::path& base_dir) {
  if (spec.kind() != uavrecon::v1::IMAGE) {
    auto texels = GenerateProceduralTexture(spec.kind(), kProceduralTextureSize, seed);
    if (!texels.ok()) return texels.status();
    return Texture(std::move(*texels), kProceduralTextureSize, kProceduralTextureSize,
                   spec.tile_size_m());
  }
  std::filesystem::path path(spec.image_path());
  if (path.is_relative() && !base_dir.empty()) path = base_dir / path;
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    return absl::NotFoundError(absl::StrCat("texture image not found: ", path.string()));
  }
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (image.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("texture image cannot be decoded as PNG or JPEG: ", path.string()));
  }
  const int width = std::min(4096, FloorPowerOfTwo(image.cols));
  const int height = std::min(4096, FloorPowerOfTwo(image.rows));
  cv::Mat resized;
  cv::resize(image, resized, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  std::vector<float> texels(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    const uint8_t* row = resized.ptr<uint8_t>(y);
    for (int x = 0; x < width; ++x) texels[y * width + x] = row[x] / 255.0f;
  }
  return Texture(std::move(texels), width, height, spec.tile_size_m());
}

}  // namespace uavrecon::world
