// ClassifyRow's blocks of four (SSE4.1) and of eight (AVX2, where the CPU has it) columns against
// the column-by-column form, byte for byte, on rows that mix runs of object, textured and plain
// ground, and sky (and a NaN distance), at widths with and without a partial block at the end.
#include "sim/camera/row_classes.h"

#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "gtest/gtest.h"

namespace uavrecon::camera::internal {
namespace {

struct Outputs {
  std::vector<uint8_t> image, classes;
  std::vector<float> depth;
  std::vector<TexturedHit> object_hits, ground_hits;
  std::vector<int> object_x, ground_x;
  ClassifiedRow row;

  explicit Outputs(int width)
      : image(width, 7), classes(width, 9), depth(width, -1), object_hits(width), ground_hits(width),
        object_x(width), ground_x(width) {
    row.image_row = image.data();
    row.class_row = classes.data();
    row.depth_row = depth.data();
    row.object_hits = object_hits.data();
    row.object_x = object_x.data();
    row.ground_hits = ground_hits.data();
    row.ground_x = ground_x.data();
  }
};

bool SameHits(const std::vector<TexturedHit>& a, const std::vector<TexturedHit>& b, int count) {
  return std::memcmp(a.data(), b.data(), sizeof(TexturedHit) * count) == 0;
}

TEST(RowClassesTest, BlocksOfFourAndOfEightGiveTheColumnByColumnBytes) {
  ShadeParams shade;
  shade.ground_half_m = 5;
  shade.ground_light = 0.8f;
  shade.ground_plain_albedo = 0.4f;
  shade.sky = 0.9f;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> run_length(1, 23), kind_of(0, 4);
  std::uniform_real_distribution<float> value(-1, 1);
  int blocks_of_each_kind[4] = {0, 0, 0, 0}, blocks_of_eight = 0;
  for (int width : {3, 4, 61, 640}) {
    for (int trial = 0; trial < 20; ++trial) {
      RowRays row(width);
      RowSurfaces surfaces(width);
      std::vector<float> object_t(width);
      for (int x = 0; x < width;) {
        const int kind = kind_of(rng), end = std::min(width, x + run_length(rng));
        for (; x < end; ++x) {
          row.ground_t[x] = kind == 3 ? kInf : 5 + value(rng);
          row.ground_x[x] = (kind == 2 ? 8 : 2) * value(rng);
          row.ground_y[x] = (kind == 2 ? 8 : 2) * value(rng);
          row.ground_lod[x] = value(rng);
          object_t[x] = kind == 0 ? 2 + value(rng) : kInf;
          if (kind == 4) row.ground_t[x] = std::numeric_limits<float>::quiet_NaN();
          surfaces.u_m[x] = value(rng), surfaces.v_m[x] = value(rng);
          surfaces.lod[x] = value(rng), surfaces.light[x] = value(rng);
        }
      }
      Outputs scalar(width);
      ClassifyRow(shade, row, object_t.data(), &surfaces, width, RowLanes::kColumns, &scalar.row);
      for (RowLanes mode : {RowLanes::kFours, RowLanes::kBest}) {
      Outputs lanes(width);
      ClassifyRow(shade, row, object_t.data(), &surfaces, width, mode, &lanes.row);
      ASSERT_EQ(lanes.image, scalar.image) << width;
      ASSERT_EQ(lanes.classes, scalar.classes) << width;
      ASSERT_EQ(std::memcmp(lanes.depth.data(), scalar.depth.data(), sizeof(float) * width), 0) << width;
      ASSERT_EQ(lanes.row.object_count, scalar.row.object_count);
      ASSERT_EQ(lanes.row.ground_count, scalar.row.ground_count);
      ASSERT_TRUE(SameHits(lanes.object_hits, scalar.object_hits, scalar.row.object_count));
      ASSERT_TRUE(SameHits(lanes.ground_hits, scalar.ground_hits, scalar.row.ground_count));
      for (int i = 0; i < scalar.row.object_count; ++i) ASSERT_EQ(lanes.object_x[i], scalar.object_x[i]);
      for (int i = 0; i < scalar.row.ground_count; ++i) ASSERT_EQ(lanes.ground_x[i], scalar.ground_x[i]);
      }
      for (int x = 0; x + 8 <= width; x += 8) {
        const uint8_t c = scalar.classes[x];
        blocks_of_eight += std::memcmp(&scalar.classes[x], std::vector<uint8_t>(8, c).data(), 8) == 0;
      }
      for (int x = 0; x + 4 <= width; x += 4) {
        const uint8_t c = scalar.classes[x];
        if (std::memcmp(&scalar.classes[x], std::vector<uint8_t>(4, c).data(), 4) == 0) ++blocks_of_each_kind[c];
      }
      for (int x = 0; x < width; ++x) blocks_of_each_kind[3] += scalar.classes[x] == 1 && scalar.image[x] != 7;
    }
  }
  // Every kind of uniform block (sky, ground, object) and some plain ground occurred.
  EXPECT_GT(blocks_of_each_kind[0], 10);
  EXPECT_GT(blocks_of_each_kind[1], 10);
  EXPECT_GT(blocks_of_each_kind[2], 10);
  EXPECT_GT(blocks_of_each_kind[3], 10);
  EXPECT_GT(blocks_of_eight, 100);  // uniform blocks of eight, which AVX2 does as one
}

}  // namespace
}  // namespace uavrecon::camera::internal
