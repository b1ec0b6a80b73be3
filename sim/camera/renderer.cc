#include "sim/camera/renderer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "absl/strings/str_cat.h"

namespace uavrecon::camera {
namespace {

constexpr int kTile = 4;  // 4x4 pixels = one 16-wide packet
constexpr float kInf = std::numeric_limits<float>::infinity();

uint64_t Mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Slab test of a ray against an axis-aligned box (t >= 0).
bool RayHitsBox(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                const Eigen::AlignedBox3d& box) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    const double inv = 1.0 / direction[axis];
    double near = (box.min()[axis] - origin[axis]) * inv;
    double far = (box.max()[axis] - origin[axis]) * inv;
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1) return false;
  }
  return true;
}

uint8_t ToGrey(float shade_01) {
  return static_cast<uint8_t>(std::clamp(std::lround(255.0f * shade_01), 0l, 255l));
}

}  // namespace

absl::StatusOr<std::unique_ptr<StereoRenderer>> StereoRenderer::Create(
    const uavrecon::v1::CameraSpec& spec, const world::Scene* scene, uint64_t seed) {
  if (scene == nullptr) return absl::InvalidArgumentError("renderer needs a scene");
  if (spec.width_px() < 1 || spec.height_px() < 1 || spec.width_px() > 8192 || spec.height_px() > 8192) {
    return absl::InvalidArgumentError(absl::StrCat("camera size must be 1..8192 px, got ",
                                                   spec.width_px(), "x", spec.height_px()));
  }
  if (!(spec.horizontal_fov_deg() > 0 && spec.horizontal_fov_deg() < 180)) {
    return absl::InvalidArgumentError(
        absl::StrCat("camera.horizontal_fov_deg must be in (0, 180), got ", spec.horizontal_fov_deg()));
  }
  if (!(spec.baseline_m() > 0)) {
    return absl::InvalidArgumentError(absl::StrCat("camera.baseline_m must be > 0, got ", spec.baseline_m()));
  }
  return std::unique_ptr<StereoRenderer>(new StereoRenderer(spec, scene, seed));
}

StereoRenderer::StereoRenderer(const uavrecon::v1::CameraSpec& spec, const world::Scene* scene,
                               uint64_t seed)
    : spec_(spec),
      scene_(scene),
      seed_(seed),
      intrinsics_(IntrinsicsFromSpec(spec)),
      T_body_camera_(CameraMountFromSpec(spec)) {
  object_bounds_ = scene->object_bounds();
  object_bounds_.min().array() -= 1e-3;
  object_bounds_.max().array() += 1e-3;
  if (const world::Texture* ground = scene->ground_texture()) {
    // Beyond the textured patch the ground is plain, at the texture's mean albedo.
    ground_mean_albedo_ = ground->SampleLevel(ground->level_count() - 1, 0, 0);
  }
  light_direction_ = scene->light_direction().cast<float>();
}

float StereoRenderer::ShadeRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                               float object_t, uint32_t prim_id, float bary_u, float bary_v,
                               SurfaceClass* surface, float* depth) const {
  float ground_t = kInf;
  if (scene_->has_ground() && direction.z() < 0 && origin.z() > 0) ground_t = -origin.z() / direction.z();
  const float ambient = static_cast<float>(scene_->ambient());
  const float inverse_fx = static_cast<float>(1.0 / intrinsics_.fx_px);

  if (object_t < ground_t) {
    const world::TriangleMesh& mesh = scene_->object_mesh();
    const auto& tri = mesh.triangles[prim_id];
    const float w0 = 1.0f - bary_u - bary_v;
    const Eigen::Vector3f n =
        (w0 * mesh.normals[tri[0]] + bary_u * mesh.normals[tri[1]] + bary_v * mesh.normals[tri[2]]).normalized();
    const Eigen::Vector2f uv =
        w0 * mesh.uvs_m[tri[0]] + bary_u * mesh.uvs_m[tri[1]] + bary_v * mesh.uvs_m[tri[2]];
    const float cos_incidence = std::abs(n.dot(direction)) / direction.norm();
    // Pixel size on a fronto-parallel plane at this depth, stretched by the incidence (the
    // geometric mean of the two footprint axes: sharp without aliasing at grazing angles).
    const float footprint_m = object_t * inverse_fx / std::sqrt(std::max(cos_incidence, 0.05f));
    const float albedo = scene_->object_texture().Sample(uv.x(), uv.y(), footprint_m);
    const float diffuse = std::max(0.0f, n.dot(light_direction_));
    *surface = SurfaceClass::kObject;
    *depth = object_t;
    return albedo * (ambient + (1.0f - ambient) * diffuse);
  }
  if (ground_t < kInf) {
    const Eigen::Vector3f p = origin + ground_t * direction;
    const float cos_incidence = -direction.z() / direction.norm();
    const float footprint_m = ground_t * inverse_fx / std::sqrt(std::max(cos_incidence, 0.05f));
    const float half = static_cast<float>(scene_->ground_half_size_m());
    float albedo = ground_mean_albedo_;
    if (std::abs(p.x()) <= half && std::abs(p.y()) <= half) {
      albedo = scene_->ground_texture()->Sample(p.x(), p.y(), footprint_m);
    }
    const float diffuse = std::max(0.0f, light_direction_.z());
    *surface = SurfaceClass::kGround;
    *depth = ground_t;
    return albedo * (ambient + (1.0f - ambient) * diffuse);
  }
  *surface = SurfaceClass::kSky;
  *depth = kInf;
  return static_cast<float>(scene_->sky_brightness());
}

void StereoRenderer::ObjectPixelRect(const Eigen::Isometry3d& T_world_camera, int* x0, int* y0,
                                     int* x1, int* y1) const {
  const StereoIntrinsics& k = intrinsics_;
  *x0 = 0, *y0 = 0, *x1 = k.width_px, *y1 = k.height_px;
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  double min_u = std::numeric_limits<double>::infinity(), max_u = -min_u, min_v = min_u, max_v = -min_u;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p = T_camera_world * object_bounds_.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner));
    if (p.z() <= 1e-3) return;  // behind the camera: keep the whole image
    const Eigen::Vector2d uv = k.Project(p);
    min_u = std::min(min_u, uv.x());
    max_u = std::max(max_u, uv.x());
    min_v = std::min(min_v, uv.y());
    max_v = std::max(max_v, uv.y());
  }
  // The box's projection contains the object's; one pixel of margin covers sub-sample offsets.
  *x0 = static_cast<int>(std::clamp(std::floor(min_u) - 1, 0.0, static_cast<double>(k.width_px)));
  *x1 = static_cast<int>(std::clamp(std::ceil(max_u) + 2, 0.0, static_cast<double>(k.width_px)));
  *y0 = static_cast<int>(std::clamp(std::floor(min_v) - 1, 0.0, static_cast<double>(k.height_px)));
  *y1 = static_cast<int>(std::clamp(std::ceil(max_v) + 2, 0.0, static_cast<double>(k.height_px)));
}

float StereoRenderer::TraceAndShade(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                    SurfaceClass* surface) const {
  RTCRayHit rayhit;
  rayhit.ray.org_x = static_cast<float>(origin.x());
  rayhit.ray.org_y = static_cast<float>(origin.y());
  rayhit.ray.org_z = static_cast<float>(origin.z());
  rayhit.ray.dir_x = static_cast<float>(direction.x());
  rayhit.ray.dir_y = static_cast<float>(direction.y());
  rayhit.ray.dir_z = static_cast<float>(direction.z());
  rayhit.ray.tnear = 0.0f;
  rayhit.ray.tfar = kInf;
  rayhit.ray.time = 0.0f;
  rayhit.ray.mask = 0xffffffffu;
  rayhit.ray.id = 0;
  rayhit.ray.flags = 0;
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(scene_->embree_scene(), &context, &rayhit);
  const bool hit = rayhit.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  float depth;
  return ShadeRay(origin.cast<float>(), direction.cast<float>(), hit ? rayhit.ray.tfar : kInf,
                  hit ? rayhit.hit.primID : 0, rayhit.hit.u, rayhit.hit.v, surface, &depth);
}

void StereoRenderer::RenderView(const Eigen::Isometry3d& T_world_camera, bool with_depth,
                                uint64_t noise_key, RenderedView* view) const {
  const StereoIntrinsics& k = intrinsics_;
  const int width = k.width_px, height = k.height_px;
  view->image.create(height, width, CV_8UC1);
  view->surface_class.create(height, width, CV_8UC1);
  if (with_depth) view->depth_m.create(height, width, CV_32FC1);
  const Eigen::Matrix3d rotation = T_world_camera.linear();
  const Eigen::Vector3d origin = T_world_camera.translation();
  const float ox = static_cast<float>(origin.x()), oy = static_cast<float>(origin.y()),
              oz = static_cast<float>(origin.z());
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;

  int rect_x0, rect_y0, rect_x1, rect_y1;
  ObjectPixelRect(T_world_camera, &rect_x0, &rect_y0, &rect_x1, &rect_y1);
  const Eigen::Matrix3f rotation_f = rotation.cast<float>();
  const Eigen::Vector3f origin_f = origin.cast<float>();
  const float inverse_fx = static_cast<float>(1.0 / k.fx_px), inverse_fy = static_cast<float>(1.0 / k.fy_px);

  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  Eigen::Vector3f directions[16];
  for (int ty = 0; ty < height; ty += kTile) {
    for (int tx = 0; tx < width; tx += kTile) {
      // Tiles outside the object's projected bounds see only ground and sky (analytic).
      const bool tile_may_see_object =
          tx + kTile > rect_x0 && tx < rect_x1 && ty + kTile > rect_y0 && ty < rect_y1;
      bool any_object = false;
      for (int i = 0; i < 16; ++i) {
        const int x = tx + i % kTile, y = ty + i / kTile;
        const bool inside = x < width && y < height;
        // Optical-frame direction with z = 1, so the hit distance t is the z-depth.
        const Eigen::Vector3f d_camera((x - static_cast<float>(k.cx_px)) * inverse_fx,
                                       (y - static_cast<float>(k.cy_px)) * inverse_fy, 1.0f);
        directions[i] = rotation_f * d_camera;
        valid[i] = inside && tile_may_see_object &&
                           RayHitsBox(origin, directions[i].cast<double>(), object_bounds_)
                       ? -1
                       : 0;
        any_object |= valid[i] != 0;
      }
      if (any_object) {
        for (int i = 0; i < 16; ++i) {
          packet.ray.org_x[i] = ox;
          packet.ray.org_y[i] = oy;
          packet.ray.org_z[i] = oz;
          packet.ray.dir_x[i] = directions[i].x();
          packet.ray.dir_y[i] = directions[i].y();
          packet.ray.dir_z[i] = directions[i].z();
          packet.ray.tnear[i] = 0.0f;
          packet.ray.tfar[i] = kInf;
          packet.ray.time[i] = 0.0f;
          packet.ray.mask[i] = 0xffffffffu;
          packet.ray.id[i] = i;
          packet.ray.flags[i] = 0;
          packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, scene_->embree_scene(), &context, &packet);
      }
      for (int i = 0; i < 16; ++i) {
        const int x = tx + i % kTile, y = ty + i / kTile;
        if (x >= width || y >= height) continue;
        const bool hit = valid[i] != 0 && packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
        SurfaceClass surface;
        float depth;
        const float shade = ShadeRay(origin_f, directions[i], hit ? packet.ray.tfar[i] : kInf,
                                     hit ? packet.hit.primID[i] : 0, hit ? packet.hit.u[i] : 0.0f,
                                     hit ? packet.hit.v[i] : 0.0f, &surface, &depth);
        view->image.ptr<uint8_t>(y)[x] = ToGrey(shade);
        view->surface_class.ptr<uint8_t>(y)[x] = static_cast<uint8_t>(surface);
        if (with_depth) view->depth_m.ptr<float>(y)[x] = depth;
      }
    }
  }

  // Anti-aliasing at silhouettes: stratified sub-samples where the class changes.
  const int samples_per_axis =
      std::max(1, static_cast<int>(std::lround(std::sqrt(spec_.edge_samples_per_pixel()))));
  if (samples_per_axis > 1) {
    for (int y = 0; y < height; ++y) {
      const uint8_t* row = view->surface_class.ptr<uint8_t>(y);
      const uint8_t* next_row = y + 1 < height ? view->surface_class.ptr<uint8_t>(y + 1) : row;
      const uint8_t* previous_row = y > 0 ? view->surface_class.ptr<uint8_t>(y - 1) : row;
      for (int x = 0; x < width; ++x) {
        const uint8_t c = row[x];
        const bool edge = (x + 1 < width && row[x + 1] != c) || (x > 0 && row[x - 1] != c) ||
                          next_row[x] != c || previous_row[x] != c;
        if (!edge) continue;
        float sum = 0;
        for (int sy = 0; sy < samples_per_axis; ++sy) {
          for (int sx = 0; sx < samples_per_axis; ++sx) {
            const double px = x - 0.5 + (sx + 0.5) / samples_per_axis;
            const double py = y - 0.5 + (sy + 0.5) / samples_per_axis;
            const Eigen::Vector3d d = rotation * Eigen::Vector3d((px - k.cx_px) / k.fx_px,
                                                                 (py - k.cy_px) / k.fy_px, 1.0);
            SurfaceClass surface;
            sum += TraceAndShade(origin, d, &surface);
          }
        }
        view->image.at<uint8_t>(y, x) = ToGrey(sum / (samples_per_axis * samples_per_axis));
      }
    }
  }

  // Additive Gaussian noise (Box-Muller on a per-pixel hash: deterministic, no shared state).
  const double sigma = spec_.noise_stddev_levels();
  if (sigma > 0) {
    const uint64_t key = Mix(seed_ ^ Mix(noise_key));
    for (int y = 0; y < height; ++y) {
      uint8_t* row = view->image.ptr<uint8_t>(y);
      for (int x = 0; x < width; x += 2) {
        const uint64_t h = Mix(key + static_cast<uint64_t>(y) * width + x);
        const double u1 = ((h >> 11) + 1) * (1.0 / 9007199254740993.0);
        const double u2 = (Mix(h) >> 11) * (1.0 / 9007199254740992.0);
        const double radius = sigma * std::sqrt(-2.0 * std::log(u1));
        const double angle = 2.0 * std::numbers::pi * u2;
        row[x] = static_cast<uint8_t>(std::clamp(std::lround(row[x] + radius * std::cos(angle)), 0l, 255l));
        if (x + 1 < width) {
          row[x + 1] = static_cast<uint8_t>(
              std::clamp(std::lround(row[x + 1] + radius * std::sin(angle)), 0l, 255l));
        }
      }
    }
  }
}

void StereoRenderer::RenderStereo(const Eigen::Isometry3d& T_world_body, double timestamp_s,
                                  int64_t frame_index, bool with_depth, StereoFrame* frame) const {
  const Eigen::Isometry3d T_world_left = T_world_body * T_body_camera_;
  Eigen::Isometry3d T_left_right = Eigen::Isometry3d::Identity();
  T_left_right.translation().x() = intrinsics_.baseline_m;
  RenderedView left, right;
  left.image = frame->left;
  right.image = frame->right;
  left.depth_m = frame->left_depth_m;
  RenderView(T_world_left, with_depth, 2 * static_cast<uint64_t>(frame_index), &left);
  RenderView(T_world_left * T_left_right, false, 2 * static_cast<uint64_t>(frame_index) + 1, &right);
  frame->timestamp_s = timestamp_s;
  frame->frame_index = frame_index;
  frame->left = left.image;
  frame->right = right.image;
  frame->left_depth_m = with_depth ? left.depth_m : cv::Mat();
}

}  // namespace uavrecon::camera
