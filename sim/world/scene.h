// The simulated world of one mission: the object (triangle mesh, texture, exact distance), an
// optional textured ground plane at z = 0, a plain sky and one directional light plus ambient.
//
// The object's Embree BVH is built once here and shared by the camera's ray caster and by the
// exact distance queries of mesh objects. A Scene is immutable after Create(): all const
// methods are thread-safe.
#ifndef UAVRECON_SIM_WORLD_SCENE_H_
#define UAVRECON_SIM_WORLD_SCENE_H_

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "sim/world/ground_truth.h"
#include "sim/world/mesh.h"
#include "sim/world/texture.h"
#include "uavrecon/v1/mission.pb.h"

// Embree's two handles, declared as embree3/rtcore.h declares them, so that this header does
// not pull in Embree (only sim/world and the renderer's .cc include it).
typedef struct RTCDeviceTy* RTCDevice;
typedef struct RTCSceneTy* RTCScene;

namespace uavrecon::world {

namespace internal {
class PortableTriangles;
}  // namespace internal

class Scene {
 public:
  // Builds the scene of `spec` (object, textures, ground, light). Files named by the spec
  // resolve against `base_dir`. Texture patterns derive from `seed`. Errors name the file:
  // NOT_FOUND for missing files, INVALID_ARGUMENT for files that do not parse, and
  // INVALID_ARGUMENT for a value of UAVRECON_EMBREE_MAX_ISA other than sse2, sse4.2, avx,
  // avx2 or avx512. That environment variable limits Embree's kernels as on a CPU without
  // the newer extensions; images do not depend on it (docs/determinism.md), and the
  // portability test uses it to prove so.
  static absl::StatusOr<std::unique_ptr<Scene>> Create(const uavrecon::v1::SceneSpec& spec,
                                                       uint64_t seed,
                                                       const std::filesystem::path& base_dir = {});
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  const uavrecon::v1::SceneSpec& spec() const { return spec_; }
  const TriangleMesh& object_mesh() const { return mesh_; }
  const Texture& object_texture() const { return object_texture_; }
  // Null when the ground is disabled.
  const Texture* ground_texture() const { return ground_texture_ ? &*ground_texture_ : nullptr; }
  bool has_ground() const { return spec_.ground().enabled(); }
  double ground_half_size_m() const { return 0.5 * spec_.ground().size_m(); }
  // Unit vector pointing towards the light.
  const Eigen::Vector3d& light_direction() const { return light_direction_; }
  double ambient() const { return spec_.light().ambient(); }
  double sky_brightness() const { return spec_.light().sky_brightness(); }

  // Axis-aligned bounds of the object, and the radius of the smallest z-axis cylinder around it.
  const Eigen::AlignedBox3d& object_bounds() const { return bounds_; }
  double object_footprint_radius_m() const { return footprint_radius_m_; }
  double object_surface_area_m2() const { return mesh_.SurfaceArea_m2(); }

  // Exact distance from `point_m` to the object's visible surface: analytic for the built-in
  // shapes, closest point on the triangles (Embree point query) for meshes.
  double DistanceToSurface_m(const Eigen::Vector3d& point_m) const;

  // True when the object's triangles cross the segment from `from_m` towards `to_m`, short of
  // its last `end_clearance_m` (so a point on the surface does not hide itself). Hits decided
  // as embree_scene()'s (the known-model baseline's visibility, issue 24).
  bool SegmentBlocked(const Eigen::Vector3d& from_m, const Eigen::Vector3d& to_m, double end_clearance_m) const;
  // Uniform area samples of the visible surface (see ground_truth.h).
  SurfaceSamples SampleSurface(double density_per_m2, uint64_t seed,
                               const std::function<bool()>& cancelled = nullptr) const;

  // The committed Embree scene holding the object as geometry 0 (for ray casting). Hits are
  // decided by sim/world/portable_triangles.h, the same on every x86-64 CPU; with
  // UAVRECON_NUMERICS=native by Embree's own triangles (machine-specific).
  RTCScene embree_scene() const { return embree_scene_; }
  // Embree's ray kernels on this machine: "sse" (4-wide), "avx" (8-wide) or "avx512"
  // (16-wide). For reports; results do not depend on them.
  std::string ray_kernels() const;

 private:
  Scene(uavrecon::v1::SceneSpec spec, TriangleMesh mesh, Texture object_texture,
        std::optional<Texture> ground_texture);
  absl::Status BuildBvh();

  uavrecon::v1::SceneSpec spec_;
  TriangleMesh mesh_;
  Texture object_texture_;
  std::optional<Texture> ground_texture_;
  Eigen::Vector3d light_direction_;
  Eigen::AlignedBox3d bounds_;
  double footprint_radius_m_ = 0;
  std::unique_ptr<internal::PortableTriangles> triangles_;  // read by embree_scene_'s callbacks
  RTCDevice embree_device_ = nullptr;
  RTCScene embree_scene_ = nullptr;
};

}  // namespace uavrecon::world

#endif  // UAVRECON_SIM_WORLD_SCENE_H_
