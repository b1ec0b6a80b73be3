// Loading OBJ, PLY and STL files (Assimp) as placed, textured triangle meshes.
#ifndef UAVRECON_SIM_WORLD_MESH_LOADER_H_
#define UAVRECON_SIM_WORLD_MESH_LOADER_H_

#include <filesystem>

#include "absl/status/statusor.h"
#include "sim/spec/validate.h"
#include "sim/world/mesh.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::world {

// Loads `path` and applies the spec's scale, rotation (roll about x, pitch about y, yaw about
// z, applied in that order), translation, and rest-on-ground shift. Surface coordinates: the
// file's UVs scaled so one UV unit is one texture tile (`tile_size_m`), or, when the file has
// none, a box (triplanar) projection by face normal in metres: each triangle takes the two
// world coordinates across the axis its normal is nearest to (vertices on the seams between
// axes are duplicated, so the mesh may hold more vertices than the file).
// NOT_FOUND for a missing file; INVALID_ARGUMENT, with the importer's reason, for a file that
// does not parse or holds no triangles. Thread-safe (one importer per call).
absl::StatusOr<TriangleMesh> LoadMeshFile(const std::filesystem::path& path,
                                          const uavrecon::v1::MeshSpec& mesh, double tile_size_m);

// A spec::MeshInspector that loads the mesh and measures its footprint (for validation).
absl::StatusOr<spec::MeshFacts> InspectMeshFile(const std::filesystem::path& path,
                                                const uavrecon::v1::MeshSpec& mesh);

}  // namespace uavrecon::world

#endif  // UAVRECON_SIM_WORLD_MESH_LOADER_H_
