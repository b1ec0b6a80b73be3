// Exact ray casting of the spec's round objects, the cylinder and the dome (internal to
// sim/camera; issue 20). Their meshes have 720 segments about the axis (world/shapes.h), so
// Embree's BVH holds tens of thousands of thin pieces and every candidate is tested in
// double (world/portable_triangles.h): that was 57% of the render time of the reference
// mission. One quadratic per ray replaces it for these shapes; the cuboid (10 triangles) and
// meshes keep Embree.
//
// The surface cast here is the true cylinder or hemisphere, which the mesh approximates from
// inside within r (1 - cos(pi / 720)), 9.5 um at r = 1 m: below what a pixel resolves at any
// distance the spec allows. The shading inputs are those the mesh interpolates: the smooth
// radial normal, u = SeamlessRadius * angle about z, v = height on the wall, rim height plus
// arc length on the hemisphere, (x, y) on the flat top.
//
// Arithmetic is IEEE double with sqrt, our own AngleAboutZ and asin (glibc's non-FMA variant
// in the portable mode, docs/determinism.md), so a ray gives the same bits on every x86-64 CPU.
#ifndef UAVRECON_SIM_CAMERA_ROUND_OBJECT_H_
#define UAVRECON_SIM_CAMERA_ROUND_OBJECT_H_

#include <optional>

#include "sim/camera/round_object_types.h"
#include "sim/camera/shading.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::camera::internal {

// The round object of `spec` (CYLINDER or DOME, as validated by sim/spec); nullopt for the
// other shapes.
std::optional<RoundObject> RoundObjectOf(const uavrecon::v1::SceneSpec& spec);

// atan2(y, x) mapped to [0, 2 pi), within 1e-11 rad, from +, -, *, / only: the same bits on
// every CPU and compiler flags without FMA contraction, and several times cheaper than
// glibc's atan2, which was 7% of a mission's time when the wall's u used it. (0, 0) gives 0.
double AngleAboutZ(double x, double y);

// The nearest intersection with t >= 0 of the ray o + t d (d unnormalised; t is in units of
// d, so with the renderer's optical z = 1 it is the z-depth). t = +inf when the ray misses;
// then `surface` is unset.
struct RoundHit {
  float t = kInf;
  ObjectSurface surface{};
};
RoundHit IntersectRoundObject(const RoundObject& object, const float origin[3], float dx, float dy,
                              float dz);

// IntersectRoundObject for the rays x in [x0, x1) of one image row, bit for bit: t[x] (+inf
// for a miss) and, where t[x] is finite, column x of `surface`. `dx`, `dy`, `dz` and `t` are
// indexed by x. A ray is bound by its five to seven double divisions, which lanes share: four
// rays at a time with AVX2 where the CPU has it (chosen at run time), else two with SSE4.1
// (round_object_lanes.h); the same operations in the same order in every lane, so the same
// bits on every CPU.
void IntersectRoundObjectRow(const RoundObject& object, const float origin[3], const float* dx, const float* dy,
                             const float* dz, int x0, int x1, float* t, RowSurfaces* surface);
// (The row kernels it chooses between are declared in round_object_types.h.)

}  // namespace uavrecon::camera::internal

#endif  // UAVRECON_SIM_CAMERA_ROUND_OBJECT_H_
