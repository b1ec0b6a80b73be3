#include "sim/world/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string_view>

#include "absl/strings/str_cat.h"
#include "sim/geometry/angles.h"
#include "sim/numerics/numerics_mode.h"
#include "sim/world/mesh_loader.h"
#include "sim/world/portable_triangles.h"
#include "sim/world/shapes.h"

namespace uavrecon::world {
namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

struct PointQueryState {
  const TriangleMesh* mesh;
  const internal::PortableTriangles* triangles;  // null in native mode: primID is the triangle
  Eigen::Vector3d point;
  double best_distance;
};

bool ClosestTriangleCallback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<PointQueryState*>(args->userPtr);
  // A portable scene's primitives are pieces of triangles (portable_triangles.h).
  const uint32_t triangle = state->triangles != nullptr ? state->triangles->triangle_of_piece(args->primID) : args->primID;
  const auto& t = state->mesh->triangles[triangle];
  const Eigen::Vector3d closest = ClosestPointOnTriangle(
      state->point, state->mesh->vertices[t[0]].cast<double>(),
      state->mesh->vertices[t[1]].cast<double>(), state->mesh->vertices[t[2]].cast<double>());
  const double distance = (closest - state->point).norm();
  if (distance < state->best_distance) {
    state->best_distance = distance;
    // Rounded up, so that no box holding an equally close triangle is culled.
    args->query->radius = std::nextafter(static_cast<float>(distance), std::numeric_limits<float>::infinity());
    return true;  // the query radius shrank
  }
  return false;
}

}  // namespace

Scene::Scene(uavrecon::v1::SceneSpec spec, TriangleMesh mesh, Texture object_texture,
             std::optional<Texture> ground_texture)
    : spec_(std::move(spec)),
      mesh_(std::move(mesh)),
      object_texture_(std::move(object_texture)),
      ground_texture_(std::move(ground_texture)) {
  const double azimuth = geometry::DegToRad(spec_.light().azimuth_deg());
  const double elevation = geometry::DegToRad(spec_.light().elevation_deg());
  light_direction_ = Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                     std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  for (const auto& v : mesh_.vertices) {
    bounds_.extend(v.cast<double>());
    footprint_radius_m_ = std::max(footprint_radius_m_, std::hypot<double>(v.x(), v.y()));
  }
}

Scene::~Scene() {
  if (embree_scene_ != nullptr) rtcReleaseScene(embree_scene_);
  if (embree_device_ != nullptr) rtcReleaseDevice(embree_device_);
}

absl::StatusOr<std::unique_ptr<Scene>> Scene::Create(const uavrecon::v1::SceneSpec& spec,
                                                     uint64_t seed,
                                                     const std::filesystem::path& base_dir) {
  TriangleMesh mesh;
  const auto& object = spec.object();
  switch (object.shape()) {
    case uavrecon::v1::CYLINDER: mesh = CylinderMesh(object.cylinder(), spec.texture().tile_size_m()); break;
    case uavrecon::v1::CUBOID: mesh = CuboidMesh(object.cuboid()); break;
    case uavrecon::v1::DOME: mesh = DomeMesh(object.dome(), spec.texture().tile_size_m()); break;
    case uavrecon::v1::MESH: {
      std::filesystem::path path(object.mesh().path());
      if (path.is_relative() && !base_dir.empty()) path = base_dir / path;
      auto loaded = LoadMeshFile(path, object.mesh(), spec.texture().tile_size_m());
      if (!loaded.ok()) return loaded.status();
      mesh = std::move(*loaded);
      break;
    }
    default:
      return absl::InvalidArgumentError(absl::StrCat(
          "scene.object.shape must be set, got ", uavrecon::v1::ObjectShape_Name(object.shape())));
  }
  auto object_texture = Texture::FromSpec(spec.texture(), seed, base_dir);
  if (!object_texture.ok()) return object_texture.status();
  std::optional<Texture> ground_texture;
  if (spec.ground().enabled()) {
    auto texture = Texture::FromSpec(spec.ground().texture(), seed + 1, base_dir);
    if (!texture.ok()) return texture.status();
    ground_texture = std::move(*texture);
  }
  std::unique_ptr<Scene> scene(
      new Scene(spec, std::move(mesh), std::move(*object_texture), std::move(ground_texture)));
  if (absl::Status built = scene->BuildBvh(); !built.ok()) return built;
  return scene;
}

namespace {

absl::StatusOr<std::string> EmbreeDeviceConfig() {
  // One build thread: the BVH is the same on every run (not that hits depend on it).
  std::string config = "threads=1";
  const char* max_isa = std::getenv("UAVRECON_EMBREE_MAX_ISA");
  if (max_isa == nullptr || *max_isa == '\0') return config;
  const absl::string_view value(max_isa);
  for (absl::string_view known : {"sse2", "sse4.2", "avx", "avx2", "avx512"}) {
    if (value == known) return absl::StrCat(config, ",max_isa=", value);
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "UAVRECON_EMBREE_MAX_ISA must be sse2, sse4.2, avx, avx2 or avx512, got '", value, "'"));
}

// UAVRECON_NUMERICS=native: Embree's own triangles decide the hits (machine-specific).
absl::Status BuildEmbreeTriangles(const TriangleMesh& mesh, RTCDevice device, RTCScene scene) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
  auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), mesh.triangles.size()));
  if (vertices == nullptr || indices == nullptr) {
    rtcReleaseGeometry(geometry);
    return absl::InternalError("Embree could not allocate the object's triangles");
  }
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) vertices[3 * i + k] = mesh.vertices[i][k];
  }
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = mesh.triangles[i][k];
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(scene, geometry, 0);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene);
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE) {
    return absl::InternalError("Embree could not build the object's BVH");
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status Scene::BuildBvh() {
  auto config = EmbreeDeviceConfig();
  if (!config.ok()) return config.status();
  embree_device_ = rtcNewDevice(config->c_str());
  if (embree_device_ == nullptr) return absl::InternalError("Embree device could not be created");
  embree_scene_ = rtcNewScene(embree_device_);
  // Robust traversal and padded boxes (portable_triangles.h): no candidate is ever skipped.
  rtcSetSceneFlags(embree_scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(embree_scene_, RTC_BUILD_QUALITY_HIGH);
  if (numerics::ProcessNumericsMode() == numerics::NumericsMode::kNative) {
    return BuildEmbreeTriangles(mesh_, embree_device_, embree_scene_);
  }
  triangles_ = std::make_unique<internal::PortableTriangles>(mesh_);
  return triangles_->BuildScene(embree_device_, embree_scene_);
}

std::string Scene::ray_kernels() const {
  if (rtcGetDeviceProperty(embree_device_, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)) return "avx512";
  if (rtcGetDeviceProperty(embree_device_, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED)) return "avx";
  return "sse";
}

double Scene::DistanceToSurface_m(const Eigen::Vector3d& point_m) const {
  const auto& object = spec_.object();
  switch (object.shape()) {
    case uavrecon::v1::CYLINDER: return CylinderDistance_m(object.cylinder(), point_m);
    case uavrecon::v1::CUBOID: return CuboidDistance_m(object.cuboid(), point_m);
    case uavrecon::v1::DOME: return DomeDistance_m(object.dome(), point_m);
    default: break;
  }
  PointQueryState state{&mesh_, triangles_.get(), point_m, std::numeric_limits<double>::infinity()};
  RTCPointQuery query;
  query.x = static_cast<float>(point_m.x());
  query.y = static_cast<float>(point_m.y());
  query.z = static_cast<float>(point_m.z());
  query.time = 0.0f;
  query.radius = std::numeric_limits<float>::infinity();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(embree_scene_, &query, &context, ClosestTriangleCallback, &state);
  return state.best_distance;
}

bool Scene::SegmentBlocked(const Eigen::Vector3d& from_m, const Eigen::Vector3d& to_m, double end_clearance_m) const {
  const Eigen::Vector3d delta = to_m - from_m;
  const double length_m = delta.norm();
  if (!(length_m > end_clearance_m)) return false;
  const Eigen::Vector3d direction = delta / length_m;
  RTCRay ray;
  ray.org_x = static_cast<float>(from_m.x());
  ray.org_y = static_cast<float>(from_m.y());
  ray.org_z = static_cast<float>(from_m.z());
  ray.dir_x = static_cast<float>(direction.x());
  ray.dir_y = static_cast<float>(direction.y());
  ray.dir_z = static_cast<float>(direction.z());
  ray.tnear = 0.0f;
  ray.tfar = static_cast<float>(length_m - end_clearance_m);
  ray.time = 0.0f;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1(embree_scene_, &context, &ray);
  return ray.tfar < 0.0f;  // Embree marks an occluded ray with tfar = -inf
}

SurfaceSamples Scene::SampleSurface(double density_per_m2, uint64_t seed,
                                    const std::function<bool()>& cancelled) const {
  return SampleMeshSurface(mesh_, density_per_m2, seed, cancelled);
}

}  // namespace uavrecon::world
