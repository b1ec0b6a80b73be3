#include "sim/world/portable_triangles.h"

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace uavrecon::world::internal {
namespace {

// Barycentric slack: a ray on a shared edge passes at least one of the two tests (the error of
// u and v in double is below 1e-12 for rays from within 100 m of triangles down to 1 mm).
constexpr double kBarycentricSlack = 1e-9;
// Box padding, well above the rounding of Embree's traversal (float, relative 1e-7) for rays
// within 100 m of the object.
constexpr float kBoundsPadding_m = 1e-4f;

// RTCRayN's structure-of-arrays fields (embree3/rtcore_ray.h).
enum RayField {
  kOrgX = 0,
  kOrgY = 1,
  kOrgZ = 2,
  kTnear = 3,
  kDirX = 4,
  kDirY = 5,
  kDirZ = 6,
  kTfar = 8
};

// Lanes `base` and `base + 1` (if count is 2) of one field, as doubles.
inline __attribute__((always_inline)) __m128d LoadLanes(const float* ray, unsigned n, RayField field,
                                                        unsigned base, unsigned count) {
  const float* f = ray + static_cast<unsigned>(field) * n + base;
  return _mm_set_pd(count > 1 ? static_cast<double>(f[1]) : 0.0, static_cast<double>(f[0]));
}

__m128d Dot(__m128d ax, __m128d ay, __m128d az, __m128d bx, __m128d by, __m128d bz) {
  return _mm_add_pd(_mm_add_pd(_mm_mul_pd(ax, bx), _mm_mul_pd(ay, by)), _mm_mul_pd(az, bz));
}

// What Moller-Trumbore found for two rays; u = u_num / det, v = v_num / det, t = t_num / det.
struct LaneHits {
  int lanes;  // bit j: ray base + j hits within the triangle (with slack) and [tnear, tfar]
  double det[2], u_num[2], v_num[2], t_num[2];
};

// Moller-Trumbore for up to two rays of a packet against one triangle (packed as v0, e1, e2),
// comparing numerators against det so that nothing is divided for the many candidates that
// miss (Intersect divides for the hits).
inline __attribute__((always_inline)) LaneHits TestLanes(const double* tri, const float* ray, unsigned n,
                                                        unsigned base, unsigned count) {
  LaneHits hits{0, {}, {}, {}, {}};
  const __m128d ox = _mm_sub_pd(LoadLanes(ray, n, kOrgX, base, count), _mm_set1_pd(tri[0]));
  const __m128d oy = _mm_sub_pd(LoadLanes(ray, n, kOrgY, base, count), _mm_set1_pd(tri[1]));
  const __m128d oz = _mm_sub_pd(LoadLanes(ray, n, kOrgZ, base, count), _mm_set1_pd(tri[2]));
  const __m128d dx = LoadLanes(ray, n, kDirX, base, count);
  const __m128d dy = LoadLanes(ray, n, kDirY, base, count);
  const __m128d dz = LoadLanes(ray, n, kDirZ, base, count);
  const __m128d e1x = _mm_set1_pd(tri[3]), e1y = _mm_set1_pd(tri[4]), e1z = _mm_set1_pd(tri[5]);
  const __m128d e2x = _mm_set1_pd(tri[6]), e2y = _mm_set1_pd(tri[7]), e2z = _mm_set1_pd(tri[8]);
  // p = d x e2, det = e1 . p, u_num = o . p; then q = o x e1, v_num = d . q, t_num = e2 . q.
  const __m128d px = _mm_sub_pd(_mm_mul_pd(dy, e2z), _mm_mul_pd(dz, e2y));
  const __m128d py = _mm_sub_pd(_mm_mul_pd(dz, e2x), _mm_mul_pd(dx, e2z));
  const __m128d pz = _mm_sub_pd(_mm_mul_pd(dx, e2y), _mm_mul_pd(dy, e2x));
  const __m128d det = Dot(e1x, e1y, e1z, px, py, pz);
  const __m128d u_num = Dot(ox, oy, oz, px, py, pz);
  // Multiplying by the sign of det (an xor of the sign bit) makes every test "numerator
  // against |det|".
  const __m128d sign_bit = _mm_set1_pd(-0.0);
  const __m128d sign = _mm_and_pd(det, sign_bit);
  const __m128d abs_det = _mm_andnot_pd(sign_bit, det);
  const __m128d slack = _mm_mul_pd(abs_det, _mm_set1_pd(kBarycentricSlack));
  const __m128d u_signed = _mm_xor_pd(u_num, sign);
  __m128d hit = _mm_cmpgt_pd(abs_det, _mm_setzero_pd());
  hit = _mm_and_pd(hit, _mm_cmpge_pd(u_signed, _mm_sub_pd(_mm_setzero_pd(), slack)));
  const int valid_lanes = (1 << count) - 1;
  if ((_mm_movemask_pd(hit) & valid_lanes) == 0) return hits;
  const __m128d qx = _mm_sub_pd(_mm_mul_pd(oy, e1z), _mm_mul_pd(oz, e1y));
  const __m128d qy = _mm_sub_pd(_mm_mul_pd(oz, e1x), _mm_mul_pd(ox, e1z));
  const __m128d qz = _mm_sub_pd(_mm_mul_pd(ox, e1y), _mm_mul_pd(oy, e1x));
  const __m128d v_num = Dot(dx, dy, dz, qx, qy, qz);
  const __m128d t_num = Dot(e2x, e2y, e2z, qx, qy, qz);
  const __m128d v_signed = _mm_xor_pd(v_num, sign), t_signed = _mm_xor_pd(t_num, sign);
  hit = _mm_and_pd(hit, _mm_cmpge_pd(v_signed, _mm_sub_pd(_mm_setzero_pd(), slack)));
  hit = _mm_and_pd(hit, _mm_cmple_pd(_mm_add_pd(u_signed, v_signed), _mm_add_pd(abs_det, slack)));
  hit = _mm_and_pd(hit, _mm_cmpge_pd(t_signed, _mm_mul_pd(LoadLanes(ray, n, kTnear, base, count), abs_det)));
  hit = _mm_and_pd(hit, _mm_cmple_pd(t_signed, _mm_mul_pd(LoadLanes(ray, n, kTfar, base, count), abs_det)));
  hits.lanes = _mm_movemask_pd(hit) & valid_lanes;
  if (hits.lanes == 0) return hits;
  _mm_storeu_pd(hits.det, det);
  _mm_storeu_pd(hits.u_num, u_num);
  _mm_storeu_pd(hits.v_num, v_num);
  _mm_storeu_pd(hits.t_num, t_num);
  return hits;
}

// A piece is at most this many times as long as its triangle is wide.
constexpr double kMaxPieceAspect = 16.0;
constexpr int kMaxPiecesPerTriangle = 256;

using Polygon = std::vector<Eigen::Vector3d>;

// The part of `polygon` with x[axis] >= bound (keep_above) or <= bound (Sutherland-Hodgman).
Polygon ClipAt(const Polygon& polygon, int axis, double bound, bool keep_above) {
  Polygon out;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector3d& a = polygon[i];
    const Eigen::Vector3d& b = polygon[(i + 1) % polygon.size()];
    const double da = keep_above ? a[axis] - bound : bound - a[axis];
    const double db = keep_above ? b[axis] - bound : bound - b[axis];
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

// Boxes (padded) covering triangle abc in pieces along its bounding box's longest axis.
void AppendPieces(uint32_t id, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  const Eigen::Vector3d& c, std::vector<uint32_t>* triangles, std::vector<float>* boxes) {
  const Eigen::AlignedBox3d box = Eigen::AlignedBox3d(a).extend(b).extend(c);
  int axis = 0;
  const double length = box.sizes().maxCoeff(&axis);
  const double longest_edge = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  const double width = longest_edge > 0 ? (b - a).cross(c - a).norm() / longest_edge : 0;
  int count = 1;
  if (width > 0 && length > kMaxPieceAspect * width) {
    count = static_cast<int>(std::min<double>(kMaxPiecesPerTriangle, std::ceil(length / (kMaxPieceAspect * width))));
  }
  const Polygon triangle = {a, b, c};
  for (int i = 0; i < count; ++i) {
    Polygon part = triangle;
    if (count > 1) {
      const double lo = box.min()[axis] + length * i / count;
      const double hi = i + 1 == count ? box.max()[axis] : box.min()[axis] + length * (i + 1) / count;
      part = ClipAt(ClipAt(part, axis, lo, true), axis, hi, false);
    }
    if (part.empty()) continue;
    Eigen::AlignedBox3d part_box;
    for (const Eigen::Vector3d& p : part) part_box.extend(p);
    triangles->push_back(id);
    for (int k = 0; k < 3; ++k) boxes->push_back(static_cast<float>(part_box.min()[k]) - kBoundsPadding_m);
    for (int k = 0; k < 3; ++k) boxes->push_back(static_cast<float>(part_box.max()[k]) + kBoundsPadding_m);
  }
}

void Bounds(const RTCBoundsFunctionArguments* args) {
  const auto* triangles = static_cast<const PortableTriangles*>(args->geometryUserPtr);
  const float* piece = triangles->piece_box(args->primID);
  RTCBounds* box = args->bounds_o;
  box->lower_x = piece[0], box->lower_y = piece[1], box->lower_z = piece[2];
  box->upper_x = piece[3], box->upper_y = piece[4], box->upper_z = piece[5];
}

void Intersect(const RTCIntersectFunctionNArguments* args) {
  const auto* triangles = static_cast<const PortableTriangles*>(args->geometryUserPtr);
  const uint32_t id = triangles->triangle_of_piece(args->primID);
  const double* tri = triangles->packed(id);
  const unsigned n = args->N;
  float* ray = reinterpret_cast<float*>(RTCRayHitN_RayN(args->rayhit, n));
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
  for (unsigned base = 0; base < n; base += 2) {
    const unsigned count = std::min(2u, n - base);
    if (args->valid[base] != -1 && (count < 2 || args->valid[base + 1] != -1)) continue;
    const LaneHits lane_hits = TestLanes(tri, ray, n, base, count);
    for (unsigned j = 0; j < count; ++j) {
      const unsigned i = base + j;
      if ((lane_hits.lanes >> j & 1) == 0 || args->valid[i] != -1) continue;
      const float t_m = static_cast<float>(lane_hits.t_num[j] / lane_hits.det[j]);
      float& tfar = ray[kTfar * n + i];
      if (!(t_m >= ray[kTnear * n + i])) continue;
      if (!(t_m < tfar || (t_m == tfar && id < RTCHitN_primID(hit, n, i)))) continue;
      tfar = t_m;
      RTCHitN_u(hit, n, i) = static_cast<float>(lane_hits.u_num[j] / lane_hits.det[j]);
      RTCHitN_v(hit, n, i) = static_cast<float>(lane_hits.v_num[j] / lane_hits.det[j]);
      RTCHitN_Ng_x(hit, n, i) = static_cast<float>(tri[4] * tri[8] - tri[5] * tri[7]);
      RTCHitN_Ng_y(hit, n, i) = static_cast<float>(tri[5] * tri[6] - tri[3] * tri[8]);
      RTCHitN_Ng_z(hit, n, i) = static_cast<float>(tri[3] * tri[7] - tri[4] * tri[6]);
      RTCHitN_primID(hit, n, i) = id;
      RTCHitN_geomID(hit, n, i) = args->geomID;
      RTCHitN_instID(hit, n, i, 0) = args->context->instID[0];
    }
  }
}

void Occluded(const RTCOccludedFunctionNArguments* args) {
  const auto* triangles = static_cast<const PortableTriangles*>(args->geometryUserPtr);
  const double* tri = triangles->packed(triangles->triangle_of_piece(args->primID));
  const unsigned n = args->N;
  float* ray = reinterpret_cast<float*>(args->ray);
  for (unsigned base = 0; base < n; base += 2) {
    const unsigned count = std::min(2u, n - base);
    const int lanes = TestLanes(tri, ray, n, base, count).lanes;
    for (unsigned j = 0; j < count; ++j) {
      const unsigned i = base + j;
      if ((lanes >> j & 1) != 0 && args->valid[i] == -1) {
        ray[kTfar * n + i] = -std::numeric_limits<float>::infinity();  // Embree's "occluded"
      }
    }
  }
}

}  // namespace

PortableTriangles::PortableTriangles(const TriangleMesh& mesh) {
  packed_.reserve(kDoublesPerTriangle * mesh.triangles.size());
  for (const auto& triangle : mesh.triangles) {
    const Eigen::Vector3d v0 = mesh.vertices[triangle[0]].cast<double>();
    const Eigen::Vector3d e1 = mesh.vertices[triangle[1]].cast<double>() - v0;
    const Eigen::Vector3d e2 = mesh.vertices[triangle[2]].cast<double>() - v0;
    for (const Eigen::Vector3d* vector : {&v0, &e1, &e2}) {
      packed_.insert(packed_.end(), vector->data(), vector->data() + 3);
    }
    AppendPieces(static_cast<uint32_t>(&triangle - mesh.triangles.data()), v0, v0 + e1, v0 + e2,
                 &piece_triangle_, &piece_boxes_);
  }
}

absl::Status PortableTriangles::BuildScene(RTCDevice device, RTCScene scene) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  if (geometry == nullptr) return absl::InternalError("Embree could not create the object's geometry");
  rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned>(piece_triangle_.size()));
  rtcSetGeometryUserData(geometry, this);
  rtcSetGeometryBoundsFunction(geometry, Bounds, nullptr);
  rtcSetGeometryIntersectFunction(geometry, Intersect);
  rtcSetGeometryOccludedFunction(geometry, Occluded);
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(scene, geometry, 0);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene);
  piece_boxes_ = {};  // Embree has its own copy in the BVH now
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE) {
    return absl::InternalError("Embree could not build the object's BVH");
  }
  return absl::OkStatus();
}

}  // namespace uavrecon::world::internal
