#include "sim/world/portable_triangles.h"

#include <emmintrin.h>

#include <algorithm>
#include <limits>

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
__m128d LoadLanes(const float* ray, unsigned n, RayField field, unsigned base, unsigned count) {
  const float* f = ray + static_cast<unsigned>(field) * n + base;
  return _mm_set_pd(count > 1 ? static_cast<double>(f[1]) : 0.0, static_cast<double>(f[0]));
}

__m128d Dot(__m128d ax, __m128d ay, __m128d az, __m128d bx, __m128d by, __m128d bz) {
  return _mm_add_pd(_mm_add_pd(_mm_mul_pd(ax, bx), _mm_mul_pd(ay, by)), _mm_mul_pd(az, bz));
}

// Moller-Trumbore for up to two rays of a packet against one triangle (packed as v0, e1, e2).
// Returns a bit per lane that hits within [tnear, tfar]; fills t, u and v of those lanes.
int TestLanes(const double* tri, const float* ray, unsigned n, unsigned base, unsigned count,
              double t[2], double u[2], double v[2]) {
  const __m128d ox = _mm_sub_pd(LoadLanes(ray, n, kOrgX, base, count), _mm_set1_pd(tri[0]));
  const __m128d oy = _mm_sub_pd(LoadLanes(ray, n, kOrgY, base, count), _mm_set1_pd(tri[1]));
  const __m128d oz = _mm_sub_pd(LoadLanes(ray, n, kOrgZ, base, count), _mm_set1_pd(tri[2]));
  const __m128d dx = LoadLanes(ray, n, kDirX, base, count);
  const __m128d dy = LoadLanes(ray, n, kDirY, base, count);
  const __m128d dz = LoadLanes(ray, n, kDirZ, base, count);
  const __m128d e1x = _mm_set1_pd(tri[3]), e1y = _mm_set1_pd(tri[4]), e1z = _mm_set1_pd(tri[5]);
  const __m128d e2x = _mm_set1_pd(tri[6]), e2y = _mm_set1_pd(tri[7]), e2z = _mm_set1_pd(tri[8]);
  // p = d x e2, q = o x e1; det = e1 . p; u = o . p / det, v = d . q / det, t = e2 . q / det.
  const __m128d px = _mm_sub_pd(_mm_mul_pd(dy, e2z), _mm_mul_pd(dz, e2y));
  const __m128d py = _mm_sub_pd(_mm_mul_pd(dz, e2x), _mm_mul_pd(dx, e2z));
  const __m128d pz = _mm_sub_pd(_mm_mul_pd(dx, e2y), _mm_mul_pd(dy, e2x));
  const __m128d qx = _mm_sub_pd(_mm_mul_pd(oy, e1z), _mm_mul_pd(oz, e1y));
  const __m128d qy = _mm_sub_pd(_mm_mul_pd(oz, e1x), _mm_mul_pd(ox, e1z));
  const __m128d qz = _mm_sub_pd(_mm_mul_pd(ox, e1y), _mm_mul_pd(oy, e1x));
  const __m128d det = Dot(e1x, e1y, e1z, px, py, pz);
  const __m128d inverse = _mm_div_pd(_mm_set1_pd(1.0), det);
  const __m128d uu = _mm_mul_pd(Dot(ox, oy, oz, px, py, pz), inverse);
  const __m128d vv = _mm_mul_pd(Dot(dx, dy, dz, qx, qy, qz), inverse);
  const __m128d tt = _mm_mul_pd(Dot(e2x, e2y, e2z, qx, qy, qz), inverse);
  const __m128d slack = _mm_set1_pd(-kBarycentricSlack);
  __m128d hit = _mm_cmpneq_pd(det, _mm_setzero_pd());
  hit = _mm_and_pd(hit, _mm_cmpge_pd(uu, slack));
  hit = _mm_and_pd(hit, _mm_cmpge_pd(vv, slack));
  hit = _mm_and_pd(hit, _mm_cmple_pd(_mm_add_pd(uu, vv), _mm_set1_pd(1.0 + kBarycentricSlack)));
  hit = _mm_and_pd(hit, _mm_cmpge_pd(tt, LoadLanes(ray, n, kTnear, base, count)));
  hit = _mm_and_pd(hit, _mm_cmple_pd(tt, LoadLanes(ray, n, kTfar, base, count)));
  _mm_storeu_pd(t, tt);
  _mm_storeu_pd(u, uu);
  _mm_storeu_pd(v, vv);
  return _mm_movemask_pd(hit) & ((1 << count) - 1);
}

void Bounds(const RTCBoundsFunctionArguments* args) {
  const auto* triangles = static_cast<const PortableTriangles*>(args->geometryUserPtr);
  const double* tri = triangles->packed(static_cast<int>(args->primID));
  float lower[3], upper[3];
  for (int k = 0; k < 3; ++k) {
    // The vertices as they were given (floats): v0 and v0 + e exactly.
    const float a = static_cast<float>(tri[k]);
    const float b = static_cast<float>(tri[k] + tri[3 + k]);
    const float c = static_cast<float>(tri[k] + tri[6 + k]);
    lower[k] = std::min({a, b, c}) - kBoundsPadding_m;
    upper[k] = std::max({a, b, c}) + kBoundsPadding_m;
  }
  RTCBounds* box = args->bounds_o;
  box->lower_x = lower[0], box->lower_y = lower[1], box->lower_z = lower[2];
  box->upper_x = upper[0], box->upper_y = upper[1], box->upper_z = upper[2];
}

void Intersect(const RTCIntersectFunctionNArguments* args) {
  const auto* triangles = static_cast<const PortableTriangles*>(args->geometryUserPtr);
  const double* tri = triangles->packed(static_cast<int>(args->primID));
  const unsigned n = args->N;
  float* ray = reinterpret_cast<float*>(RTCRayHitN_RayN(args->rayhit, n));
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
  for (unsigned base = 0; base < n; base += 2) {
    const unsigned count = std::min(2u, n - base);
    if (args->valid[base] != -1 && (count < 2 || args->valid[base + 1] != -1)) continue;
    double t[2], u[2], v[2];
    const int lanes = TestLanes(tri, ray, n, base, count, t, u, v);
    for (unsigned j = 0; j < count; ++j) {
      const unsigned i = base + j;
      if ((lanes >> j & 1) == 0 || args->valid[i] != -1) continue;
      const float t_m = static_cast<float>(t[j]);
      float& tfar = ray[kTfar * n + i];
      if (!(t_m >= ray[kTnear * n + i])) continue;
      if (!(t_m < tfar || (t_m == tfar && args->primID < RTCHitN_primID(hit, n, i)))) continue;
      tfar = t_m;
      RTCHitN_u(hit, n, i) = static_cast<float>(u[j]);
      RTCHitN_v(hit, n, i) = static_cast<float>(v[j]);
      RTCHitN_Ng_x(hit, n, i) = static_cast<float>(tri[4] * tri[8] - tri[5] * tri[7]);
      RTCHitN_Ng_y(hit, n, i) = static_cast<float>(tri[5] * tri[6] - tri[3] * tri[8]);
      RTCHitN_Ng_z(hit, n, i) = static_cast<float>(tri[3] * tri[7] - tri[4] * tri[6]);
      RTCHitN_primID(hit, n, i) = args->primID;
      RTCHitN_geomID(hit, n, i) = args->geomID;
      RTCHitN_instID(hit, n, i, 0) = args->context->instID[0];
    }
  }
}

void Occluded(const RTCOccludedFunctionNArguments* args) {
  const auto* triangles = static_cast<const PortableTriangles*>(args->geometryUserPtr);
  const double* tri = triangles->packed(static_cast<int>(args->primID));
  const unsigned n = args->N;
  float* ray = reinterpret_cast<float*>(args->ray);
  for (unsigned base = 0; base < n; base += 2) {
    const unsigned count = std::min(2u, n - base);
    double t[2], u[2], v[2];
    const int lanes = TestLanes(tri, ray, n, base, count, t, u, v);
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
  }
}

absl::Status PortableTriangles::AttachTo(RTCDevice device, RTCScene scene,
                                         unsigned geometry_id) const {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  if (geometry == nullptr)
    return absl::InternalError("Embree could not create the object's geometry");
  rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned>(size()));
  rtcSetGeometryUserData(geometry, const_cast<PortableTriangles*>(this));
  rtcSetGeometryBoundsFunction(geometry, Bounds, nullptr);
  rtcSetGeometryIntersectFunction(geometry, Intersect);
  rtcSetGeometryOccludedFunction(geometry, Occluded);
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(scene, geometry, geometry_id);
  rtcReleaseGeometry(geometry);
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE) {
    return absl::InternalError("Embree could not attach the object's triangles");
  }
  return absl::OkStatus();
}

}  // namespace uavrecon::world::internal
