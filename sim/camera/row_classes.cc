#include "sim/camera/row_classes.h"

#include <cmath>
#include <cstring>

#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif

#include "base/cpu_features.h"
#include "sim/camera/row_classes_kernels.h"

namespace uavrecon::camera::internal {
namespace {

// Column x, as RenderView's loop did it one pixel at a time.
inline void ClassifyColumn(const ShadeParams& shade, const RowRays& row, const float* object_t,
                           const RowSurfaces* round, int x, ClassifiedRow* out) {
  const float ground_t = row.ground_t[x];
  const float t = object_t[x];
  SampleClass surface = SampleClass::kSky;
  float depth = kInf;
  if (t < ground_t) {
    surface = SampleClass::kObject;
    depth = t;
    out->object_hits[out->object_count] = TexturedHit{round->u_m[x], round->v_m[x], round->lod[x], round->light[x]};
    out->object_x[out->object_count++] = x;
  } else if (ground_t < kInf) {
    surface = SampleClass::kGround;
    depth = ground_t;
    const float gx = row.ground_x[x], gy = row.ground_y[x];
    if (std::abs(gx) <= shade.ground_half_m && std::abs(gy) <= shade.ground_half_m) {
      out->ground_hits[out->ground_count] = {gx, gy, row.ground_lod[x], shade.ground_light};
      out->ground_x[out->ground_count++] = x;
    } else {
      out->image_row[x] = ToGrey(shade.ground_plain_albedo * shade.ground_light);
    }
  } else {
    out->image_row[x] = ToGrey(shade.sky);
  }
  out->class_row[x] = static_cast<uint8_t>(surface);
  if (out->depth_row != nullptr) out->depth_row[x] = depth;
}

#if defined(__SSE4_1__)
// Four hits from the columns of four (u, v, lod, light) vectors, as TexturedHits.
inline void StoreHits(__m128 u, __m128 v, __m128 lod, __m128 light, TexturedHit* hits, int* columns, int x) {
  _MM_TRANSPOSE4_PS(u, v, lod, light);
  float* out = &hits[0].u_m;
  _mm_storeu_ps(out, u);
  _mm_storeu_ps(out + 4, v);
  _mm_storeu_ps(out + 8, lod);
  _mm_storeu_ps(out + 12, light);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(columns), _mm_add_epi32(_mm_set1_epi32(x), _mm_setr_epi32(0, 1, 2, 3)));
}

inline void StoreClass(SampleClass surface, uint8_t* class_row, int x) {
  const uint32_t four = 0x01010101u * static_cast<uint8_t>(surface);
  std::memcpy(class_row + x, &four, sizeof(four));
}

// Columns [x, x + 4) when all four are of one kind (object, textured ground or sky): the
// same values as ClassifyColumn, four at a time. False, doing nothing, for a mixed block.
inline bool ClassifyFour(const ShadeParams& shade, const RowRays& row, const float* object_t,
                         const RowSurfaces* round, int x, ClassifiedRow* out) {
  const __m128 ground_t = _mm_loadu_ps(&row.ground_t[x]);
  const __m128 t = _mm_loadu_ps(object_t + x);
  const int object = _mm_movemask_ps(_mm_cmplt_ps(t, ground_t));
  if (object == 0xf) {
    StoreHits(_mm_loadu_ps(&round->u_m[x]), _mm_loadu_ps(&round->v_m[x]), _mm_loadu_ps(&round->lod[x]),
              _mm_loadu_ps(&round->light[x]), out->object_hits + out->object_count, out->object_x + out->object_count, x);
    out->object_count += 4;
    StoreClass(SampleClass::kObject, out->class_row, x);
    if (out->depth_row != nullptr) _mm_storeu_ps(out->depth_row + x, t);
    return true;
  }
  if (object != 0) return false;
  const __m128 infinity = _mm_set1_ps(kInf);
  const int ground = _mm_movemask_ps(_mm_cmplt_ps(ground_t, infinity));
  if (ground == 0) {  // all sky: ground_t is +inf (or NaN, which the scalar test also calls sky)
    const uint32_t four = 0x01010101u * ToGrey(shade.sky);
    std::memcpy(out->image_row + x, &four, sizeof(four));
    StoreClass(SampleClass::kSky, out->class_row, x);
    if (out->depth_row != nullptr) _mm_storeu_ps(out->depth_row + x, infinity);
    return true;
  }
  if (ground != 0xf) return false;
  const __m128 gx = _mm_loadu_ps(&row.ground_x[x]), gy = _mm_loadu_ps(&row.ground_y[x]);
  const __m128 half = _mm_set1_ps(shade.ground_half_m);
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128 inside =
      _mm_and_ps(_mm_cmple_ps(_mm_and_ps(gx, abs_mask), half), _mm_cmple_ps(_mm_and_ps(gy, abs_mask), half));
  if (_mm_movemask_ps(inside) != 0xf) return false;
  StoreHits(gx, gy, _mm_loadu_ps(&row.ground_lod[x]), _mm_set1_ps(shade.ground_light),
            out->ground_hits + out->ground_count, out->ground_x + out->ground_count, x);
  out->ground_count += 4;
  StoreClass(SampleClass::kGround, out->class_row, x);
  if (out->depth_row != nullptr) _mm_storeu_ps(out->depth_row + x, ground_t);
  return true;
}
#endif

#if defined(__SSE4_1__)
// Columns [x, x + 4): one block of four, or column by column when it is mixed.
inline void ClassifyBlockOfFour(const ShadeParams& shade, const RowRays& row, const float* object_t,
                                const RowSurfaces* round, int x, ClassifiedRow* out) {
  if (ClassifyFour(shade, row, object_t, round, x, out)) return;
  for (int i = x; i < x + 4; ++i) ClassifyColumn(shade, row, object_t, round, i, out);
}

// Blocks of eight from x on with AVX2 (row_classes_avx2.cc), each block it stops at done as
// two blocks of four; returns the first column of the tail shorter than eight.
int ClassifyByEights(const ShadeParams& shade, const RowRays& row, const float* object_t, const RowSurfaces* round,
                     int width, ClassifiedRow* out) {
  static_assert(sizeof(TexturedHit) == 4 * sizeof(float));
  const ClassConstants constants{shade.ground_half_m, shade.ground_light, ToGrey(shade.sky)};
  // `round` is read only where the object is in front, so it may be null when it is never.
  const bool has_round = round != nullptr;
  const ClassColumns in{row.ground_t.data(),
                        row.ground_x.data(),
                        row.ground_y.data(),
                        row.ground_lod.data(),
                        object_t,
                        has_round ? round->u_m.data() : nullptr,
                        has_round ? round->v_m.data() : nullptr,
                        has_round ? round->lod.data() : nullptr,
                        has_round ? round->light.data() : nullptr};
  const ClassOutputs outputs{out->image_row,   out->class_row,           out->depth_row,
                             &out->object_hits[0].u_m, out->object_x, &out->object_count,
                             &out->ground_hits[0].u_m, out->ground_x, &out->ground_count};
  int x = 0;
  while (true) {
    x = ClassifyRowBlocksAvx2(constants, in, x, width, outputs);
    if (x + 8 > width) return x;
    ClassifyBlockOfFour(shade, row, object_t, round, x, out);
    ClassifyBlockOfFour(shade, row, object_t, round, x + 4, out);
    x += 8;
  }
}
#endif

}  // namespace

void ClassifyRow(const ShadeParams& shade, const RowRays& row, const float* object_t, const RowSurfaces* round,
                 int width, RowLanes lanes, ClassifiedRow* out) {
  out->object_count = 0;
  out->ground_count = 0;
  int x = 0;
#if defined(__SSE4_1__)
  if (lanes == RowLanes::kBest && base::CpuHasAvx2()) x = ClassifyByEights(shade, row, object_t, round, width, out);
  if (lanes != RowLanes::kColumns) {
    for (; x + 4 <= width; x += 4) ClassifyBlockOfFour(shade, row, object_t, round, x, out);
  }
#else
  (void)lanes;
#endif
  for (; x < width; ++x) ClassifyColumn(shade, row, object_t, round, x, out);
}

}  // namespace uavrecon::camera::internal
