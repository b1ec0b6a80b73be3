// Procedural surface textures with the character of the thesis's samples (section 5.1.1):
// scratched metal and bark are rich in corners at several scales (they track well), brick is
// repetitive with few distinctive corners, plywood is low-contrast grain, glass is nearly
// uniform with soft reflections, checker is for tests, gravel is for the ground.
// Every texture is seamless (it tiles) and deterministic from the seed.
#ifndef UAVRECON_SIM_WORLD_PROCEDURAL_TEXTURES_H_
#define UAVRECON_SIM_WORLD_PROCEDURAL_TEXTURES_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::world {

// Texels per side of a generated tile.
inline constexpr int kProceduralTextureSize = 1024;

// Row-major `size` x `size` albedo texels in [0, 1]. `size` must be a power of two >= 64.
// INVALID_ARGUMENT for IMAGE or an unspecified kind. Thread-safe.
absl::StatusOr<std::vector<float>> GenerateProceduralTexture(uavrecon::v1::TextureKind kind,
                                                             int size, uint64_t seed);

}  // namespace uavrecon::world

#endif  // UAVRECON_SIM_WORLD_PROCEDURAL_TEXTURES_H_
