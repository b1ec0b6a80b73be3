// Plain data of the round-object ray caster (round_object.h) and its row kernels'
// declarations, in a header of its own with no inline code, so that the file built for AVX2
// (round_object_avx2.cc) can include it.
#ifndef UAVRECON_SIM_CAMERA_ROUND_OBJECT_TYPES_H_
#define UAVRECON_SIM_CAMERA_ROUND_OBJECT_TYPES_H_

namespace uavrecon::camera::internal {

// A surface of revolution about world z standing on z = 0: a wall of `radius_m` from z = 0 to
// `wall_height_m`, closed at the top by a flat disk (cylinder) or a hemisphere of the same
// radius centred on the wall's top (dome). The bottom is open (it rests on the ground).
struct RoundObject {
  double radius_m = 0;
  double wall_height_m = 0;
  bool hemisphere_top = false;
  double u_radius_m = 0;  // u = u_radius_m * angle about z in [0, 2 pi)
};

// Where a row's surfaces go (RowSurfaces' columns): ObjectSurface split by member, by column.
struct SurfaceColumns {
  float* normal_x;
  float* normal_y;
  float* normal_z;
  float* u_m;
  float* v_m;
};

// The row kernels behind IntersectRoundObjectRow (round_object.h), for it and for tests: each
// does the rays of [x0, x1) that fill whole groups of its lanes, as IntersectRoundObject
// would, and returns the first x it left to the scalar loop. The AVX2 one requires
// base::CpuHasAvx2(); a kernel the build cannot make (no SSE4.1, not x86) does nothing and
// returns x0.
int IntersectRoundObjectRowSse41(const RoundObject& object, const float origin[3], const float* dx, const float* dy,
                                 const float* dz, int x0, int x1, float* t, const SurfaceColumns& surface);
int IntersectRoundObjectRowAvx2(const RoundObject& object, const float origin[3], const float* dx, const float* dy,
                                const float* dz, int x0, int x1, float* t, const SurfaceColumns& surface);

}  // namespace uavrecon::camera::internal

#endif  // UAVRECON_SIM_CAMERA_ROUND_OBJECT_TYPES_H_
