// Surface textures with a physical scale, mip-mapped and sampled with trilinear filtering.
//
// A texture is one tile of `tile_width_m` x `tile_height_m` that repeats over the surface.
// Surface coordinates (u, v) are in metres. Levels halve the resolution down to one texel, so a
// sample whose footprint covers many texels reads a pre-filtered level instead of aliasing.
#ifndef UAVRECON_SIM_WORLD_TEXTURE_H_
#define UAVRECON_SIM_WORLD_TEXTURE_H_

#include <cstdint>
#include <filesystem>
#include <vector>

#include "absl/status/statusor.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::world {

class Texture {
 public:
  // A texture from greyscale albedo texels in [0, 1], row-major `width` x `height` (each a power
  // of two >= 1). Requires texels.size() == width * height.
  Texture(std::vector<float> texels, int width, int height, double tile_width_m);

  // The texture a spec names: procedural kinds are generated deterministically from `seed`;
  // IMAGE loads a PNG/JPEG (resolved against `base_dir`) as greyscale. INVALID_ARGUMENT or
  // NOT_FOUND, naming the file, when an image cannot be read.
  static absl::StatusOr<Texture> FromSpec(const uavrecon::v1::TextureSpec& spec, uint64_t seed,
                                          const std::filesystem::path& base_dir = {});

  // Albedo in [0, 1] at surface coordinates (u_m, v_m) for a sample that covers `footprint_m`
  // of surface (the pixel's size projected onto the surface). Trilinear: bilinear within the
  // two mip levels that bracket the footprint, blended. Thread-safe (const).
  float Sample(double u_m, double v_m, double footprint_m) const;

  // Bilinear sample of one level (0 = full resolution). Exposed for tests.
  float SampleLevel(int level, double u_m, double v_m) const;

  int level_count() const { return static_cast<int>(levels_.size()); }
  int width() const { return levels_.front().width; }
  int height() const { return levels_.front().height; }
  double tile_width_m() const { return tile_width_m_; }
  double tile_height_m() const { return tile_width_m_ * height() / width(); }
  // Texel at full resolution (for tests and image export).
  float Texel(int x, int y) const { return levels_.front().texels[y * width() + x]; }

 private:
  struct Level {
    int width;
    int height;
    std::vector<float> texels;
  };
  std::vector<Level> levels_;
  double tile_width_m_;
  double texels_per_m_;  // at level 0, along u
};

}  // namespace uavrecon::world

#endif  // UAVRECON_SIM_WORLD_TEXTURE_H_
