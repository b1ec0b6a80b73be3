#include "sim/world/texture.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "absl/strings/str_cat.h"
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
inline int Wrap(int i, int size) { return i & (size - 1); }

}  // namespace

Texture::Texture(std::vector<float> texels, int width, int height, double tile_width_m)
    : tile_width_m_(tile_width_m), texels_per_m_(width / tile_width_m) {
  assert(IsPowerOfTwo(width) && IsPowerOfTwo(height));
  assert(texels.size() == static_cast<size_t>(width) * height);
  levels_.push_back({width, height, std::move(texels)});
  // Box-filter each level from the previous one until a 1x1 level.
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Level& fine = levels_.back();
    Level coarse;
    coarse.width = std::max(1, fine.width / 2);
    coarse.height = std::max(1, fine.height / 2);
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

float Texture::SampleLevel(int level, double u_m, double v_m) const {
  const Level& l = levels_[level];
  const double scale = texels_per_m_ / (1 << level);
  // Texel centres sit at half-integers.
  const double x = u_m * scale - 0.5;
  const double y = v_m * scale - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const float ax = static_cast<float>(x - fx), ay = static_cast<float>(y - fy);
  // Wrapping by mask keeps the tile periodic for any (also negative) coordinate.
  const long long ix = static_cast<long long>(fx), iy = static_cast<long long>(fy);
  const int x0 = static_cast<int>(ix & (l.width - 1)), x1 = static_cast<int>((ix + 1) & (l.width - 1));
  const int y0 = static_cast<int>(iy & (l.height - 1)), y1 = static_cast<int>((iy + 1) & (l.height - 1));
  const float* t = l.texels.data();
  const float top = t[y0 * l.width + x0] + ax * (t[y0 * l.width + x1] - t[y0 * l.width + x0]);
  const float bottom = t[y1 * l.width + x0] + ax * (t[y1 * l.width + x1] - t[y1 * l.width + x0]);
  return top + ay * (bottom - top);
}

float Texture::Sample(double u_m, double v_m, double footprint_m) const {
  // Level of detail: log2 of texels covered by the footprint at level 0.
  const double texels = std::max(footprint_m * texels_per_m_, 1e-9);
  const double lod = std::clamp(std::log2(texels), 0.0, static_cast<double>(level_count() - 1));
  const int fine = static_cast<int>(lod);
  const int coarse = std::min(fine + 1, level_count() - 1);
  const float blend = static_cast<float>(lod - fine);
  const float a = SampleLevel(fine, u_m, v_m);
  if (blend <= 0.0f || coarse == fine) return a;
  return a + blend * (SampleLevel(coarse, u_m, v_m) - a);
}

}  // namespace uavrecon::world
