// The per-pixel step of RenderView between tracing a row and sampling its textures: each
// pixel's class (object, ground or sky) and depth, the sky's and the plain ground's grey level,
// and the textured hits of the object and of the ground patch, compacted for the batch
// samplers (internal to sim/camera).
#ifndef UAVRECON_SIM_CAMERA_ROW_CLASSES_H_
#define UAVRECON_SIM_CAMERA_ROW_CLASSES_H_

#include <cstdint>

#include "sim/camera/shading.h"

namespace uavrecon::camera::internal {

// Where ClassifyRow writes. Each array has room for the row's width.
struct ClassifiedRow {
  uint8_t* image_row = nullptr;   // grey level of sky and plain ground pixels (others untouched)
  uint8_t* class_row = nullptr;   // SampleClass of every pixel
  float* depth_row = nullptr;     // z-depth (+inf for sky); null: not wanted
  TexturedHit* object_hits = nullptr;
  int* object_x = nullptr;        // the column of each object hit
  int object_count = 0;
  TexturedHit* ground_hits = nullptr;
  int* ground_x = nullptr;
  int ground_count = 0;
};

// Classifies columns [0, width) of `row` (TraceRowToGround's output) given the object's
// distance `object_t` per column (+inf where none): object where object_t < ground_t, with
// its hit from `round` (PrepareSurfaceRow's lod and light with the surface's u, v); else
// ground where ground_t is finite, textured inside the patch and plain beyond; else sky. The
// hits of each kind are appended in column order. `round` may be null only when no column
// has object_t < ground_t. `lanes` chooses how: column by column, blocks of four columns of
// one kind done as one (SSE4.1), or (kBest, the renderer's choice) blocks of eight with AVX2
// where the CPU has it, then of four; the result is the same bytes every way (RowClassesTest).
enum class RowLanes { kColumns, kFours, kBest };
void ClassifyRow(const ShadeParams& shade, const RowRays& row, const float* object_t, const RowSurfaces* round,
                 int width, RowLanes lanes, ClassifiedRow* out);

}  // namespace uavrecon::camera::internal

#endif  // UAVRECON_SIM_CAMERA_ROW_CLASSES_H_
