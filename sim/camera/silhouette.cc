#include "sim/camera/silhouette.h"

#include <algorithm>
#include <cstring>
#include <memory>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "base/check.h"

namespace uavrecon::camera::internal {
namespace {

// One row of SilhouettePixels' mask: m[x] = 1 where row[x] differs from a 4-neighbour (the
// row's end pixels repeated beyond it, `previous_row` and `next_row` the rows above and
// below), else 0; 16 columns at a time with SSE2. (A per-byte loop left to the compiler, and
// a scan of every tile's four rows, took 5 instructions a pixel for the whole silhouette in
// camera_bench's reference pair; this form takes 2.3.)
void SilhouetteMaskRow(const uint8_t* previous_row, const uint8_t* row, const uint8_t* next_row, int width,
                       uint8_t* m) {
  auto one_pixel = [&](int x) {
    const uint8_t left = row[x > 0 ? x - 1 : 0], right = row[x + 1 < width ? x + 1 : width - 1];
    m[x] = static_cast<uint8_t>((next_row[x] != row[x]) | (previous_row[x] != row[x]) | (left != row[x]) |
                                (right != row[x]));
  };
  one_pixel(0);
  int x = 1;
#if defined(__SSE2__)
  auto load = [](const uint8_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); };
  const __m128i ones = _mm_set1_epi8(1);
  auto block = [&](int at) {  // columns at .. at + 15; reads at - 1 .. at + 16
    const __m128i c = load(row + at);
    const __m128i same = _mm_and_si128(_mm_and_si128(_mm_cmpeq_epi8(c, load(previous_row + at)),
                                                     _mm_cmpeq_epi8(c, load(next_row + at))),
                                       _mm_and_si128(_mm_cmpeq_epi8(c, load(row + at - 1)),
                                                     _mm_cmpeq_epi8(c, load(row + at + 1))));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(m + at), _mm_andnot_si128(same, ones));
  };
  for (; x + 16 < width; x += 16) block(x);
  // The rest but the last column: one more block ending there (it redoes some columns).
  if (x < width - 1 && width >= 18) {
    block(width - 17);
    x = width - 1;
  }
#endif
  for (; x < width; ++x) one_pixel(x);
}

}  // namespace

// The mask is made one band of kSilhouetteTile rows at a time, with the OR of the band's rows
// padded with zeros to a multiple of 4 bytes, so that each tile is tested as one word first:
// most tiles have no edge.
std::vector<int> SilhouettePixels(const cv::Mat& surface_class) {
  static_assert(kSilhouetteTile == 4, "a tile's mask bytes are tested as one 32-bit word");
  UAVRECON_CHECK(surface_class.type() == CV_8UC1 && !surface_class.empty());
  const int width = surface_class.cols, height = surface_class.rows;
  const int mask_stride = (width + 3) / 4 * 4;
  // Every byte the loops read is written first, so nothing is zeroed in advance.
  const std::unique_ptr<uint8_t[]> band = std::make_unique_for_overwrite<uint8_t[]>(static_cast<size_t>(mask_stride) * kSilhouetteTile);
  const std::unique_ptr<uint8_t[]> band_any = std::make_unique_for_overwrite<uint8_t[]>(mask_stride);
  std::fill(band_any.get() + width, band_any.get() + mask_stride, uint8_t{0});
  std::vector<int> edges;
  for (int ty = 0; ty < height; ty += kSilhouetteTile) {
    const int rows = std::min(kSilhouetteTile, height - ty);
    for (int r = 0; r < rows; ++r) {
      const int y = ty + r;
      const uint8_t* row = surface_class.ptr<uint8_t>(y);
      const uint8_t* next_row = y + 1 < height ? surface_class.ptr<uint8_t>(y + 1) : row;
      const uint8_t* previous_row = y > 0 ? surface_class.ptr<uint8_t>(y - 1) : row;
      SilhouetteMaskRow(previous_row, row, next_row, width, band.get() + static_cast<size_t>(r) * mask_stride);
    }
    uint8_t* any = band_any.get();
    std::copy(band.get(), band.get() + width, any);
    for (int r = 1; r < rows; ++r) {
      const uint8_t* m = band.get() + static_cast<size_t>(r) * mask_stride;
      for (int x = 0; x < width; ++x) any[x] |= m[x];
    }
    for (int tx = 0; tx < width; tx += kSilhouetteTile) {
      uint32_t word;
      std::memcpy(&word, any + tx, sizeof(word));
      if (word == 0) continue;
      for (int r = 0; r < rows; ++r) {
        const uint8_t* m = band.get() + static_cast<size_t>(r) * mask_stride;
        for (int x = tx; x < std::min(tx + kSilhouetteTile, width); ++x) {
          if (m[x] != 0) edges.push_back((ty + r) * width + x);
        }
      }
    }
  }
  return edges;
}

}  // namespace uavrecon::camera::internal
