// The AVX2 kernel of ClassifyRow (row_classes.h), declared in a header with no inline code
// so that the file built for AVX2 (row_classes_avx2.cc) can include it.
#ifndef UAVRECON_SIM_CAMERA_ROW_CLASSES_KERNELS_H_
#define UAVRECON_SIM_CAMERA_ROW_CLASSES_KERNELS_H_

#include <cstdint>

namespace uavrecon::camera::internal {

// What ClassifyRow reads, by column: the row's ground hits (RowRays), the object's distance
// and, where it is in front, its textured hit (RowSurfaces' u_m, v_m, lod, light).
struct ClassColumns {
  const float *ground_t, *ground_x, *ground_y, *ground_lod;
  const float *object_t, *u_m, *v_m, *lod, *light;
};

// ShadeParams' values ClassifyRow needs: the patch half size, the ground's light factor and
// the sky's grey level.
struct ClassConstants {
  float ground_half_m, ground_light;
  uint8_t sky_grey;
};

// ClassifiedRow (row_classes.h) with its hits as groups of four floats (TexturedHit's layout).
struct ClassOutputs {
  uint8_t* image_row;
  uint8_t* class_row;
  float* depth_row;  // null: not wanted
  float* object_hits;
  int* object_x;
  int* object_count;
  float* ground_hits;
  int* ground_x;
  int* ground_count;
};

// ClassifyRow's blocks of eight columns of one kind (all object, all textured ground or all
// sky) from x on, in AVX2's eight lanes: the same bytes as column by column. Stops at the
// first block that is mixed (or holds plain ground) or would pass `width`, and returns its
// first column, which the caller classifies before calling again. Requires
// base::CpuHasAvx2(); returns x and does nothing when the build cannot make it.
int ClassifyRowBlocksAvx2(const ClassConstants& constants, const ClassColumns& in, int x, int width,
                          const ClassOutputs& out);

}  // namespace uavrecon::camera::internal

#endif  // UAVRECON_SIM_CAMERA_ROW_CLASSES_KERNELS_H_
