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
int Wrap(int i, int size) { return i & (size - 1); }

}  // namespace

Texture::Texture(std::vector<float> texels, int width, int height, double tile_width_m)
    : tile_width_m_(tile_width_m), texels_per_m_(static_cast<float>(width / tile_width_m)) {
  assert(IsPowerOfTwo(width) && IsPowerOfTwo(height));
  assert(texels.size() == static_cast<size_t>(width) * height);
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
