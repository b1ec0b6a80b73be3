#include "sim/world/texture.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif

#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "opencv2/imgcodecs.hpp"
#include "opencv2/imgproc.hpp"
#include "sim/world/procedural_textures.h"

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
// Bilinear samples of one level at four points: SampleLevel's arithmetic, lane by lane.
__m128 SampleLevel4(const float* texels, int width, int height, float texels_per_m, __m128 u_m,
                    __m128 v_m) {
  const __m128 scale = _mm_set1_ps(texels_per_m), half = _mm_set1_ps(0.5f);
  const __m128 x = _mm_sub_ps(_mm_mul_ps(u_m, scale), half);
  const __m128 y = _mm_sub_ps(_mm_mul_ps(v_m, scale), half);
  const __m128 fx = _mm_floor_ps(x), fy = _mm_floor_ps(y);
  const __m128 ax = _mm_sub_ps(x, fx), ay = _mm_sub_ps(y, fy);
  const __m128i ix = _mm_cvttps_epi32(fx), iy = _mm_cvttps_epi32(fy);
  const __m128i one = _mm_set1_epi32(1);
  const __m128i x_mask = _mm_set1_epi32(width - 1), y_mask = _mm_set1_epi32(height - 1);
  const __m128i stride = _mm_set1_epi32(width);
  const __m128i x0 = _mm_and_si128(ix, x_mask), x1 = _mm_and_si128(_mm_add_epi32(ix, one), x_mask);
  const __m128i row0 = _mm_mullo_epi32(_mm_and_si128(iy, y_mask), stride);
  const __m128i row1 = _mm_mullo_epi32(_mm_and_si128(_mm_add_epi32(iy, one), y_mask), stride);
  alignas(16) int i00[4], i01[4], i10[4], i11[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(i00), _mm_add_epi32(row0, x0));
  _mm_store_si128(reinterpret_cast<__m128i*>(i01), _mm_add_epi32(row0, x1));
  _mm_store_si128(reinterpret_cast<__m128i*>(i10), _mm_add_epi32(row1, x0));
  _mm_store_si128(reinterpret_cast<__m128i*>(i11), _mm_add_epi32(row1, x1));
  const __m128 t00 = _mm_setr_ps(texels[i00[0]], texels[i00[1]], texels[i00[2]], texels[i00[3]]);
  const __m128 t01 = _mm_setr_ps(texels[i01[0]], texels[i01[1]], texels[i01[2]], texels[i01[3]]);
  const __m128 t10 = _mm_setr_ps(texels[i10[0]], texels[i10[1]], texels[i10[2]], texels[i10[3]]);
  const __m128 t11 = _mm_setr_ps(texels[i11[0]], texels[i11[1]], texels[i11[2]], texels[i11[3]]);
  const __m128 top = _mm_add_ps(t00, _mm_mul_ps(ax, _mm_sub_ps(t01, t00)));
  const __m128 bottom = _mm_add_ps(t10, _mm_mul_ps(ax, _mm_sub_ps(t11, t10)));
  return _mm_add_ps(top, _mm_mul_ps(ay, _mm_sub_ps(bottom, top)));
}
#endif

}  // namespace

void Texture::SampleAtLod4(const float* u_m, const float* v_m, const float* lod,
                           float* albedo) const {
#if defined(__SSE4_1__)
  // Fast path: the four samples share their finer level (the usual case for neighbours).
  const __m128 clamped = _mm_min_ps(_mm_max_ps(_mm_loadu_ps(lod), _mm_setzero_ps()),
                                    _mm_set1_ps(static_cast<float>(level_count() - 1)));
  const __m128i fine = _mm_cvttps_epi32(clamped);
  const int level = _mm_cvtsi128_si32(fine);
  if (_mm_movemask_epi8(_mm_cmpeq_epi32(fine, _mm_set1_epi32(level))) == 0xffff) {
    const __m128 u = _mm_loadu_ps(u_m), v = _mm_loadu_ps(v_m);
    const Level& l = levels_[level];
    __m128 a = SampleLevel4(l.texels.data(), l.width, l.height, l.texels_per_m, u, v);
    if (level + 1 < level_count()) {
      const __m128 blend = _mm_sub_ps(clamped, _mm_cvtepi32_ps(fine));
      // As SampleAtLod: blends under 1/64 keep the finer level alone.
      const __m128 blended = _mm_cmpge_ps(blend, _mm_set1_ps(1.0f / 64));
      if (_mm_movemask_ps(blended) != 0) {
        const Level& c = levels_[level + 1];
        const __m128 b = SampleLevel4(c.texels.data(), c.width, c.height, c.texels_per_m, u, v);
        a = _mm_blendv_ps(a, _mm_add_ps(a, _mm_mul_ps(blend, _mm_sub_ps(b, a))), blended);
      }
    }
    _mm_storeu_ps(albedo, a);
    return;
  }
#endif
  for (int i = 0; i < 4; ++i) albedo[i] = SampleAtLod(u_m[i], v_m[i], lod[i]);
}

Texture::Texture(std::vector<float> texels, int width, int height, double tile_width_m)
    : tile_width_m_(tile_width_m), texels_per_m_(static_cast<float>(width / tile_width_m)) {
  UAVRECON_CHECK(IsPowerOfTwo(width) && IsPowerOfTwo(height));
  UAVRECON_CHECK(texels.size() == static_cast<size_t>(width) * height);
  levels_.push_back({width, height, texels_per_m_, std::move(texels)});
  // Box-filter each level from the previous one until a 1x1 level.
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Level& fine = levels_.back();
    Level coarse;
    coarse.width = std::max(1, fine.width / 2);
    coarse.height = std::max(1, fine.height / 2);
    coarse.texels_per_m = fine.texels_per_m * coarse.width / fine.width;
    coarse.texels.resize(static_cast<size_t>(coarse.width) * coarse.height);
    for (int y = 0; y < coarse.height; ++y) {
      for (int x = 0; x < coarse.width; ++x) {
        const int x0 = Wrap(2 * x, fine.width), x1 = Wrap(2 * x + 1, fine.width);
        const int y0 = Wrap(2 * y, fine.height), y1 = Wrap(2 * y + 1, fine.height);
        coarse.texels[y * coarse.width + x] =
            0.25f * (fine.texels[y0 * fine.width + x0] + fine.texels[y0 * fine.width + x1] +
                     fine.texels[y1 * fine.width + x0] + fine.texels[y1 * fine.width + x1]);
      }
    }
    levels_.push_back(std::move(coarse));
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
