#include "sim/camera/renderer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "sim/camera/ray_batch.h"
#include "sim/camera/round_object.h"
#include "sim/camera/row_classes.h"
#include "sim/camera/shading.h"
#include "sim/camera/silhouette.h"
#include "sim/spec/validate.h"

namespace uavrecon::camera {
namespace {

using internal::kInf;
using internal::SampleClass;

constexpr int kTile = 4;  // 4x4 pixels = one 16-wide packet
constexpr int kPacket = kTile * kTile;
static_assert(kTile == internal::kSilhouetteTile, "anti-aliasing's packets are the silhouette's tiles");

static_assert(static_cast<int>(SampleClass::kSky) == static_cast<int>(SurfaceClass::kSky) &&
              static_cast<int>(SampleClass::kGround) == static_cast<int>(SurfaceClass::kGround) &&
              static_cast<int>(SampleClass::kObject) == static_cast<int>(SurfaceClass::kObject));

uint64_t Mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// The rays of one view: all start at `origin`; the ray through image point (px, py) has the
// world direction column[0] * (px - cx) / fx + column[1] * (py - cy) / fy + column[2].
struct ViewRays {
  float origin[3];
  float column[3][3];

  ViewRays(const Eigen::Isometry3d& T_world_camera) {
    for (int i = 0; i < 3; ++i) {
      origin[i] = static_cast<float>(T_world_camera.translation()[i]);
      for (int j = 0; j < 3; ++j) column[j][i] = static_cast<float>(T_world_camera.linear()(i, j));
    }
  }
  // Direction for optical-frame (a, b, 1).
  void Direction(float a, float b, float* dx, float* dy, float* dz) const {
    *dx = column[0][0] * a + column[1][0] * b + column[2][0];
    *dy = column[0][1] * a + column[1][1] * b + column[2][1];
    *dz = column[0][2] * a + column[1][2] * b + column[2][2];
  }
  // Direction for (a[i], b[i], 1), i in [0, n): the same operations, four rays at a time with
  // SSE (the same bits: a product and two sums in Direction's order, no fused multiply-add).
  void Directions(const float* a, const float* b, int n, float* dx, float* dy, float* dz) const {
    int i = 0;
#if defined(__SSE2__)
    for (; i + 4 <= n; i += 4) {
      const __m128 va = _mm_loadu_ps(a + i), vb = _mm_loadu_ps(b + i);
      float* out[3] = {dx, dy, dz};
      for (int k = 0; k < 3; ++k) {
        const __m128 sum = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(column[0][k]), va), _mm_mul_ps(_mm_set1_ps(column[1][k]), vb));
        _mm_storeu_ps(out[k] + i, _mm_add_ps(sum, _mm_set1_ps(column[2][k])));
      }
    }
#endif
    for (; i < n; ++i) Direction(a[i], b[i], &dx[i], &dy[i], &dz[i]);
  }
};

// One 16-wide packet of rays from a common origin, SoA, and what Embree found.
struct Packet {
  alignas(64) RTCRayHit16 rays;
  alignas(64) int valid[kPacket];

  // Traces the rays with valid[i] != 0 (directions already in rays.ray.dir_*); returns false
  // without calling Embree when none is valid. Afterwards Hit(i) tells whether ray i hit.
  bool Trace(RTCScene scene, RTCIntersectContext* context, const float origin[3]) {
    bool any = false;
    for (int i = 0; i < kPacket; ++i) {
      any |= valid[i] != 0;
      rays.ray.org_x[i] = origin[0];
      rays.ray.org_y[i] = origin[1];
      rays.ray.org_z[i] = origin[2];
      rays.ray.tnear[i] = 0.0f;
      rays.ray.tfar[i] = kInf;
      rays.ray.time[i] = 0.0f;
      rays.ray.mask[i] = 0xffffffffu;
      rays.ray.id[i] = static_cast<unsigned>(i);
      rays.ray.flags[i] = 0;
      rays.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    }
    if (any) rtcIntersect16(valid, scene, context, &rays);
    return any;
  }
  bool Hit(int i) const { return valid[i] != 0 && rays.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID; }
};

// Samples `texture` for `count` textured hits and writes albedo * light as grey levels at
// image_row[x[i]]; `x` is strictly increasing (the row's columns in order, as ClassifyRow
// compacts them). `albedo` needs room for `count` values.
void SampleTextured(const world::Texture& texture, const internal::TexturedHit* hits, const int* x, int count,
                    float* albedo, uint8_t* image_row) {
  static_assert(sizeof(internal::TexturedHit) == 4 * sizeof(float) && offsetof(internal::TexturedHit, u_m) == 0 &&
                offsetof(internal::TexturedHit, v_m) == 4 && offsetof(internal::TexturedHit, lod) == 8);
  texture.SampleAtLodInterleaved(&hits[0].u_m, count, albedo);
  int i = 0;
#if defined(__SSE4_1__)
  for (; i + 4 <= count; i += 4) {
    const __m128 light = _mm_setr_ps(hits[i].light, hits[i + 1].light, hits[i + 2].light, hits[i + 3].light);
    const __m128i grey = internal::ToGrey4(_mm_mul_ps(_mm_loadu_ps(albedo + i), light));
    if (x[i + 3] - x[i] == 3) {
      // Four neighbouring pixels (the usual case: the hits of a run of columns, in order): one
      // 4-byte store of the four levels (each in 0..255, so the packs keep them).
      const __m128i bytes = _mm_packus_epi16(_mm_packs_epi32(grey, grey), grey);
      const int32_t four = _mm_cvtsi128_si32(bytes);
      std::memcpy(image_row + x[i], &four, sizeof four);
      continue;
    }
    image_row[x[i]] = static_cast<uint8_t>(_mm_cvtsi128_si32(grey));
    image_row[x[i + 1]] = static_cast<uint8_t>(_mm_extract_epi32(grey, 1));
    image_row[x[i + 2]] = static_cast<uint8_t>(_mm_extract_epi32(grey, 2));
    image_row[x[i + 3]] = static_cast<uint8_t>(_mm_extract_epi32(grey, 3));
  }
#endif
  for (; i < count; ++i) image_row[x[i]] = internal::ToGrey(albedo[i] * hits[i].light);
}

// The object hits of rays [first, first + n) of `batch` (n <= 16), one packet through Embree:
// object_t (+inf for a miss) and, for a hit, the triangle's surface.
void TraceMeshSamples(RTCScene scene, const internal::ObjectBound& bound, const internal::ShadeParams& shade,
                      const float origin[3], int first, int n, RTCIntersectContext* context,
                      internal::RayBatch* batch) {
  Packet packet;
  for (int i = 0; i < kPacket; ++i) {
    const bool in = i < n;
    packet.rays.ray.dir_x[i] = in ? batch->rays.dx[first + i] : 0.0f;
    packet.rays.ray.dir_y[i] = in ? batch->rays.dy[first + i] : 0.0f;
    packet.rays.ray.dir_z[i] = in ? batch->rays.dz[first + i] : 1.0f;
    packet.valid[i] = in ? -1 : 0;
  }
  internal::CullRays(bound, origin, packet.rays.ray.dir_x, packet.rays.ray.dir_y,
                     packet.rays.ray.dir_z, kPacket, packet.valid);
  packet.Trace(scene, context, origin);
  for (int i = 0; i < n; ++i) {
    if (!packet.Hit(i)) {
      batch->object_t[first + i] = kInf;
      continue;
    }
    batch->object_t[first + i] = packet.rays.ray.tfar[i];
    batch->surfaces.Set(first + i, internal::TriangleSurface(shade, packet.rays.hit.primID[i],
                                                             packet.rays.hit.u[i], packet.rays.hit.v[i]));
  }
}

}  // namespace

absl::StatusOr<std::unique_ptr<StereoRenderer>> StereoRenderer::Create(
    const uavrecon::v1::CameraSpec& spec, const world::Scene* scene, uint64_t seed,
    bool cast_round_objects_as_meshes) {
  if (scene == nullptr) return absl::InvalidArgumentError("renderer needs a scene");
  // The spec's rules for the camera section (sim/spec/section_rules.cc).
  if (absl::Status rules = spec::ValidateCameraSpec(spec); !rules.ok()) return rules;
  return std::unique_ptr<StereoRenderer>(
      new StereoRenderer(spec, scene, seed, cast_round_objects_as_meshes));
}

struct StereoRenderer::Shading {
  // Set for the cylinder and the dome unless the mesh is asked for: their rays are cast
  // analytically instead of through Embree (round_object.h).
  std::optional<internal::RoundObject> round;
  internal::ObjectBound object_bound;
  std::vector<internal::TriangleShading> triangle_shading;
  internal::ShadeParams shade;
};

StereoRenderer::~StereoRenderer() = default;

StereoRenderer::StereoRenderer(const uavrecon::v1::CameraSpec& spec, const world::Scene* scene,
                               uint64_t seed, bool cast_round_objects_as_meshes)
    : spec_(spec),
      scene_(scene),
      seed_(seed),
      intrinsics_(IntrinsicsFromSpec(spec)),
      T_body_camera_(CameraMountFromSpec(spec)),
      shading_(std::make_unique<Shading>()) {
  shading_->triangle_shading = internal::BuildTriangleShading(scene->object_mesh());
  if (!cast_round_objects_as_meshes) shading_->round = internal::RoundObjectOf(scene->spec());
  internal::ObjectBound& bound = shading_->object_bound;
  internal::ShadeParams& shade = shading_->shade;
  object_bounds_ = scene->object_bounds();
  object_bounds_.min().array() -= 1e-3;
  object_bounds_.max().array() += 1e-3;
  // 1 cm of margin: well above float rounding of the culling test for cameras within ~100 m.
  for (int axis = 0; axis < 3; ++axis) {
    bound.lo[axis] = static_cast<float>(object_bounds_.min()[axis] - 0.01);
    bound.hi[axis] = static_cast<float>(object_bounds_.max()[axis] + 0.01);
  }
  const double radius_m = scene->object_footprint_radius_m() + 0.01;
  bound.radius_sq = static_cast<float>(radius_m * radius_m);

  const float inverse_fx = static_cast<float>(1.0 / intrinsics_.fx_px);
  shade.triangles = shading_->triangle_shading.data();
  shade.object_texture = &scene->object_texture();
  shade.object_lod_offset = std::log2(inverse_fx) + scene->object_texture().log2_texels_per_m();
  shade.ambient = static_cast<float>(scene->ambient());
  for (int i = 0; i < 3; ++i) shade.light[i] = static_cast<float>(scene->light_direction()[i]);
  shade.ground_light = shade.ambient + (1.0f - shade.ambient) * std::max(0.0f, shade.light[2]);
  shade.sky = static_cast<float>(scene->sky_brightness());
  if (scene->has_ground()) {
    const world::Texture* ground = scene->ground_texture();
    shade.ground_texture = ground;
    shade.ground_half_m = static_cast<float>(scene->ground_half_size_m());
    // Beyond the textured patch the ground is plain, at the texture's mean albedo.
    shade.ground_plain_albedo = ground->SampleLevel(ground->level_count() - 1, 0, 0);
    shade.ground_lod_offset = std::log2(inverse_fx) + ground->log2_texels_per_m();
  }
}

void StereoRenderer::ObjectPixelRect(const Eigen::Isometry3d& T_world_camera, int* x0, int* y0,
                                     int* x1, int* y1) const {
  const geometry::StereoCameraModel& k = intrinsics_;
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

void StereoRenderer::RenderView(const Eigen::Isometry3d& T_world_camera, bool with_depth,
                                uint64_t noise_key, RenderedView* view) const {
  BeginView(with_depth, view);
  RenderViewRows(T_world_camera, with_depth, 0, intrinsics_.height_px, view);
  FinishView(T_world_camera, noise_key, view);
}

void StereoRenderer::BeginView(bool with_depth, RenderedView* view) const {
  const geometry::StereoCameraModel& k = intrinsics_;
  view->image.create(k.height_px, k.width_px, CV_8UC1);
  view->surface_class.create(k.height_px, k.width_px, CV_8UC1);
  if (with_depth) view->depth_m.create(k.height_px, k.width_px, CV_32FC1);
}

void StereoRenderer::RenderViewRows(const Eigen::Isometry3d& T_world_camera, bool with_depth, int y0, int y1,
                                    RenderedView* view) const {
  const geometry::StereoCameraModel& k = intrinsics_;
  const int width = k.width_px, height = k.height_px;
  UAVRECON_CHECK(y0 >= 0 && y0 % kViewRowAlignment == 0 && y0 <= y1 && y1 <= height);
  UAVRECON_CHECK(y1 % kViewRowAlignment == 0 || y1 == height);
  static_assert(kViewRowAlignment % kTile == 0, "bands must hold whole rows of tiles");
  const ViewRays rays(T_world_camera);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;

  int rect_x0, rect_y0, rect_x1, rect_y1;
  ObjectPixelRect(T_world_camera, &rect_x0, &rect_y0, &rect_x1, &rect_y1);
  // Optical-frame direction (a[x], b[y], 1) of each pixel centre.
  std::vector<float> a(width + 3), b(height);
  for (int x = 0; x < width; ++x) a[x] = static_cast<float>((x - k.cx_px) / k.fx_px);
  for (int y = 0; y < height; ++y) b[y] = static_cast<float>((y - k.cy_px) / k.fy_px);

  // Embree's hits for one row of tiles (kTile image rows); object_t = +inf where none.
  std::vector<float> object_t(static_cast<size_t>(kTile) * width, kInf);
  std::vector<float> hit_u(object_t.size()), hit_v(object_t.size());
  std::vector<uint32_t> hit_prim(object_t.size());
  const int tile_x0 = rect_x0 / kTile * kTile;
  // Textured hits of one row, compacted per texture and sampled as a batch (SampleTextured).
  std::vector<internal::TexturedHit> object_hits(width), ground_hits(width);
  std::vector<int> object_x(width), ground_x(width);
  std::vector<float> albedo(width);
  internal::RowRays row(width);
  const internal::RoundObject* round = shading_->round ? &*shading_->round : nullptr;
  internal::RowSurfaces surfaces(width);  // the object's hits of the row: round or a mesh's
  Packet packet;
  for (int ty = y0; ty < y1; ty += kTile) {
    const int rows = std::min(kTile, y1 - ty);
    const bool rows_may_see_object = ty + kTile > rect_y0 && ty < rect_y1;
    for (int tx = tile_x0; !round && rows_may_see_object && tx < rect_x1; tx += kTile) {
      float* dir_x = packet.rays.ray.dir_x;
      float* dir_y = packet.rays.ray.dir_y;
      float* dir_z = packet.rays.ray.dir_z;
      for (int i = 0; i < kPacket; ++i) {
        const int x = std::min(tx + i % kTile, width - 1), y = std::min(ty + i / kTile, height - 1);
        rays.Direction(a[x], b[y], &dir_x[i], &dir_y[i], &dir_z[i]);
      }
      for (int i = 0; i < kPacket; ++i) {
        packet.valid[i] = tx + i % kTile < width && ty + i / kTile < height ? -1 : 0;
      }
      internal::CullRays(shading_->object_bound, rays.origin, dir_x, dir_y, dir_z, kPacket, packet.valid);
      if (!packet.Trace(scene_->embree_scene(), &context, rays.origin)) continue;
      for (int i = 0; i < kPacket; ++i) {
        if (!packet.Hit(i)) continue;
        const size_t index = static_cast<size_t>(i / kTile) * width + tx + i % kTile;
        object_t[index] = packet.rays.ray.tfar[i];
        hit_prim[index] = packet.rays.hit.primID[i];
        hit_u[index] = packet.rays.hit.u[i];
        hit_v[index] = packet.rays.hit.v[i];
      }
    }
    for (int r = 0; r < rows; ++r) {
      const int y = ty + r;
      uint8_t* image_row = view->image.ptr<uint8_t>(y);
      uint8_t* class_row = view->surface_class.ptr<uint8_t>(y);
      float* depth_row = with_depth ? view->depth_m.ptr<float>(y) : nullptr;
      float* row_t = object_t.data() + static_cast<size_t>(r) * width;
      const uint32_t* row_prim = hit_prim.data() + static_cast<size_t>(r) * width;
      const float* row_u = hit_u.data() + static_cast<size_t>(r) * width;
      const float* row_v = hit_v.data() + static_cast<size_t>(r) * width;
      // The row's direction is base + column[0] * a[x].
      float base[3];
      rays.Direction(0.0f, b[y], &base[0], &base[1], &base[2]);
      internal::TraceRowToGround(shading_->shade, rays.origin, base, rays.column[0], a.data(), width, &row);
      if (round != nullptr && y >= rect_y0 && y < rect_y1) {
        internal::IntersectRoundObjectRow(*round, rays.origin, row.dx.data(), row.dy.data(), row.dz.data(), rect_x0,
                                          rect_x1, row_t, &surfaces);
        internal::PrepareSurfaceRow(shading_->shade, row, row_t, rect_x0, rect_x1, &surfaces);
      }
      if (round == nullptr) {
        // A mesh's hits, per column in front of the ground, laid out as the round object's.
        for (int x = 0; rows_may_see_object && x < width; ++x) {
          if (!(row_t[x] < row.ground_t[x])) continue;
          const internal::TexturedHit hit = internal::PrepareObject(
              shading_->shade, row.dx[x], row.dy[x], row.dz[x], row.inverse_norm[x], row_t[x], row_prim[x], row_u[x],
              row_v[x]);
          surfaces.u_m[x] = hit.u_m, surfaces.v_m[x] = hit.v_m, surfaces.lod[x] = hit.lod, surfaces.light[x] = hit.light;
        }
      }
      internal::ClassifiedRow classified;
      classified.image_row = image_row;
      classified.class_row = class_row;
      classified.depth_row = depth_row;
      classified.object_hits = object_hits.data();
      classified.object_x = object_x.data();
      classified.ground_hits = ground_hits.data();
      classified.ground_x = ground_x.data();
      internal::ClassifyRow(shading_->shade, row, row_t, &surfaces, width, internal::RowLanes::kBest, &classified);
      const int object_count = classified.object_count, ground_count = classified.ground_count;
      SampleTextured(*shading_->shade.object_texture, object_hits.data(), object_x.data(), object_count,
                     albedo.data(), image_row);
      if (ground_count > 0) {
        SampleTextured(*shading_->shade.ground_texture, ground_hits.data(), ground_x.data(), ground_count,
                       albedo.data(), image_row);
      }
      // Reset for the next row of tiles (only the traced span can hold hits).
      std::fill(row_t + std::min(tile_x0, width), row_t + std::min(rect_x1 + kTile, width), kInf);
    }
  }
}

void StereoRenderer::FinishView(const Eigen::Isometry3d& T_world_camera, uint64_t noise_key,
                                RenderedView* view) const {
  const int width = intrinsics_.width_px, height = intrinsics_.height_px;
  // Anti-aliasing at silhouettes: stratified sub-samples where the class changes.
  const int samples_per_axis =
      std::max(1, static_cast<int>(std::lround(std::sqrt(spec_.edge_samples_per_pixel()))));
  if (samples_per_axis > 1) AntiAliasEdges(T_world_camera, samples_per_axis, view);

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

void StereoRenderer::AntiAliasEdges(const Eigen::Isometry3d& T_world_camera, int samples_per_axis,
                                    RenderedView* view) const {
  const geometry::StereoCameraModel& k = intrinsics_;
  const int width = k.width_px;
  const std::vector<int> edges = internal::SilhouettePixels(view->surface_class);
  // Every sample of every edge pixel, in order, a batch of whole pixels at a time: its rays
  // are made, their object hits found (analytically or by Embree, 16 to a packet), then shaded
  // together (ray_batch.h). A pixel's samples are summed in order, as one at a time did.
  const ViewRays rays(T_world_camera);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const int per_pixel = samples_per_axis * samples_per_axis;
  const float inverse_fx = static_cast<float>(1.0 / k.fx_px), inverse_fy = static_cast<float>(1.0 / k.fy_px);
  const float cx = static_cast<float>(k.cx_px), cy = static_cast<float>(k.cy_px);
  const float step = 1.0f / samples_per_axis;
  const internal::RoundObject* round = shading_->round ? &*shading_->round : nullptr;
  constexpr int kBatch = 64 * kPacket;  // rays; a batch holds whole pixels' samples
  // The spec rules (camera.edge_samples_per_pixel <= 16, checked by Create) keep a pixel's
  // samples far below a batch; a zero here would loop forever.
  UAVRECON_CHECK(per_pixel <= kBatch);
  const int pixels_per_batch = kBatch / per_pixel;
  internal::RayBatch batch(kBatch);
  std::vector<float> radiance(kBatch), sample_a(kBatch), sample_b(kBatch);
  for (size_t first_edge = 0; first_edge < edges.size(); first_edge += pixels_per_batch) {
    const int pixels = static_cast<int>(std::min<size_t>(pixels_per_batch, edges.size() - first_edge));
    const int n = pixels * per_pixel;
    float* dx = batch.rays.dx.data();
    float* dy = batch.rays.dy.data();
    float* dz = batch.rays.dz.data();
    for (int j = 0, i = 0; j < pixels; ++j) {
      const int pixel = edges[first_edge + j], x = pixel % width, y = pixel / width;
      for (int sy = 0; sy < samples_per_axis; ++sy) {
        const float py = y - 0.5f + (sy + 0.5f) * step;
        for (int sx = 0; sx < samples_per_axis; ++sx, ++i) {
          const float px = x - 0.5f + (sx + 0.5f) * step;
          sample_a[i] = (px - cx) * inverse_fx;
          sample_b[i] = (py - cy) * inverse_fy;
        }
      }
    }
    rays.Directions(sample_a.data(), sample_b.data(), n, dx, dy, dz);
    if (round != nullptr) {
      internal::IntersectRoundObjectRow(*round, rays.origin, dx, dy, dz, 0, n, batch.object_t.data(), &batch.surfaces);
    } else {
      for (int first = 0; first < n; first += kPacket) {
        TraceMeshSamples(scene_->embree_scene(), shading_->object_bound, shading_->shade, rays.origin, first,
                         std::min(kPacket, n - first), &context, &batch);
      }
    }
    internal::ShadeRayBatch(shading_->shade, rays.origin, n, &batch, radiance.data());
    // Shading reads no image pixel, so each edge pixel's mean is written at once.
    for (int j = 0; j < pixels; ++j) {
      float sum = 0.0f;
      for (int i = j * per_pixel; i < (j + 1) * per_pixel; ++i) sum += radiance[i];
      const int pixel = edges[first_edge + j];
      view->image.ptr<uint8_t>(pixel / width)[pixel % width] = internal::ToGrey(sum / per_pixel);
    }
  }
}

void StereoRenderer::RenderStereo(const Eigen::Isometry3d& T_world_body, double timestamp_s,
                                  int64_t frame_index, bool with_depth, StereoFrame* frame) const {
  RenderStereoSide(T_world_body, timestamp_s, frame_index, Side::kLeft, with_depth, frame);
  RenderStereoSide(T_world_body, timestamp_s, frame_index, Side::kRight, false, frame);
}

Eigen::Isometry3d StereoRenderer::T_world_side(const Eigen::Isometry3d& T_world_body, Side side) const {
  const Eigen::Isometry3d T_world_left = T_world_body * T_body_camera_;
  if (side == Side::kLeft) return T_world_left;
  Eigen::Isometry3d T_left_right = Eigen::Isometry3d::Identity();
  T_left_right.translation().x() = intrinsics_.baseline_m;
  return T_world_left * T_left_right;
}

void StereoRenderer::RenderStereoSide(const Eigen::Isometry3d& T_world_body, double timestamp_s,
                                      int64_t frame_index, Side side, bool with_depth, StereoFrame* frame) const {
  RenderedView view;
  if (side == Side::kRight) {
    view.image = frame->right;
    RenderView(T_world_side(T_world_body, side), false, SideNoiseKey(frame_index, side), &view);
    frame->right = view.image;
    return;
  }
  view.image = frame->left;
  view.depth_m = frame->left_depth_m;
  RenderView(T_world_side(T_world_body, side), with_depth, SideNoiseKey(frame_index, side), &view);
  frame->timestamp_s = timestamp_s;
  frame->frame_index = frame_index;
  frame->left = view.image;
  frame->left_depth_m = with_depth ? view.depth_m : cv::Mat();
}

}  // namespace uavrecon::camera
