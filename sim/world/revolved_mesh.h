// Objects made by revolving a profile about the z axis, written as OBJ files without texture
// coordinates: the test objects of issue 18 (shapes the defaults were not designed around,
// e.g. a narrow top over an overhang), and a way for a user to make their own.
#ifndef UAVRECON_SIM_WORLD_REVOLVED_MESH_H_
#define UAVRECON_SIM_WORLD_REVOLVED_MESH_H_

#include <filesystem>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "sim/world/mesh.h"

namespace uavrecon::world {

// One point of a profile: distance from the axis and height, metres.
struct ProfilePoint {
  double radius_m = 0.0;
  double z_m = 0.0;
};

// The closed surface swept by `profile` about z in `segments` steps: side bands between
// consecutive profile points, and flat discs closing the first and last points where their
// radius is above zero (bottom facing down, top facing up). Normals point out of the solid;
// texture coordinates are left zero (a loader without UVs chooses its own projection).
// INVALID_ARGUMENT, naming the point, when the profile has fewer than 2 points, a radius
// that is negative or not finite, heights that do not increase, or segments < 3.
absl::StatusOr<TriangleMesh> RevolveProfile(const std::vector<ProfilePoint>& profile, int segments);

// The issue-18 test object: 3.4 m tall, a 0.6 m radius stem to 1.2 m, an overhang widening to
// 1.1 m at 1.6 m, then narrowing to a 0.1 m tip (a vase or a tree on its trunk, upside down).
std::vector<ProfilePoint> OverhangNarrowTopProfile();

// Writes `mesh` as a Wavefront OBJ with vertices and faces only (no normals, no UVs), as a
// mesh from a scanner or a CAD export often comes. INTERNAL when the file cannot be written.
absl::Status WriteObjFile(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace uavrecon::world

#endif  // UAVRECON_SIM_WORLD_REVOLVED_MESH_H_
