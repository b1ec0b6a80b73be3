#include "sim/slam/intensity_centroid.h"

#include <cmath>
#include <cstdlib>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "base/check.h"
#include "base/cpu_features.h"
#include "sim/slam/intensity_centroid_kernels.h"

namespace uavrecon::slam {

IntensityCentroid::IntensityCentroid() {
  for (int v = 0; v <= kHalfPatch; ++v) {
    half_width_[v] = static_cast<int>(std::floor(std::sqrt(kHalfPatch * kHalfPatch - v * v + 0.5)));
    for (int lane = 0; lane < kColumns; ++lane) {
      const int u = lane - 16;
      const bool inside = std::abs(u) <= half_width_[v];
      u_weight_[kColumns * v + lane] = static_cast<int16_t>(inside ? u : 0);
      v_weight_[kColumns * v + lane] = static_cast<int16_t>(inside ? v : 0);
    }
  }
}

const uint8_t* IntensityCentroid::PatchCentre(const cv::Mat& image, int x, int y) {
  UAVRECON_CHECK(image.type() == CV_8UC1 && x > kHalfPatch && y > kHalfPatch && x + kHalfPatch < image.cols &&
                 y + kHalfPatch < image.rows);
  return image.ptr<uint8_t>(y) + x;
}

IntensityCentroid::Moments IntensityCentroid::OfScalar(const cv::Mat& image, int x, int y) const {
  return MomentsScalar(PatchCentre(image, x, y), static_cast<int>(image.step1()));
}

IntensityCentroid::Moments IntensityCentroid::OfSse2(const cv::Mat& image, int x, int y) const {
  return MomentsSse2(PatchCentre(image, x, y), static_cast<int>(image.step1()));
}

IntensityCentroid::Moments IntensityCentroid::Of(const cv::Mat& image, int x, int y) const {
  const uint8_t* centre = PatchCentre(image, x, y);
  const int step = static_cast<int>(image.step1());
  Moments avx2;
  if (base::CpuHasAvx2() &&
      internal::IntensityCentroidAvx2(centre, step, u_weight_.data(), v_weight_.data(), &avx2.m10, &avx2.m01)) {
    return avx2;
  }
  return MomentsSse2(centre, step);
}

IntensityCentroid::Moments IntensityCentroid::MomentsScalar(const uint8_t* centre, int step) const {
  Moments m;
  for (int u = -kHalfPatch; u <= kHalfPatch; ++u) m.m10 += u * centre[u];
  for (int v = 1; v <= kHalfPatch; ++v) {
    int v_sum = 0;
    const int d = half_width_[v];
    for (int u = -d; u <= d; ++u) {
      const int plus = centre[u + v * step], minus = centre[u - v * step];
      v_sum += plus - minus;
      m.m10 += u * (plus + minus);
    }
    m.m01 += v * v_sum;
  }
  return m;
}

IntensityCentroid::Moments IntensityCentroid::MomentsSse2(const uint8_t* centre, int step) const {
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  auto load = [](const void* p) { return _mm_loadu_si128(static_cast<const __m128i*>(p)); };
  // Columns u = -16..15 of a row as four vectors of eight 16-bit values.
  auto widen = [&](const uint8_t* row, __m128i (&out)[4]) {
    const __m128i left = load(row - 16), right = load(row);
    out[0] = _mm_unpacklo_epi8(left, zero);
    out[1] = _mm_unpackhi_epi8(left, zero);
    out[2] = _mm_unpacklo_epi8(right, zero);
    out[3] = _mm_unpackhi_epi8(right, zero);
  };
  __m128i m10 = zero, m01 = zero;
  __m128i row[4];
  widen(centre, row);
  for (int k = 0; k < 4; ++k) m10 = _mm_add_epi32(m10, _mm_madd_epi16(row[k], load(&u_weight_[8 * k])));
  for (int v = 1; v <= kHalfPatch; ++v) {
    __m128i plus[4], minus[4];
    widen(centre + v * step, plus);
    widen(centre - v * step, minus);
    for (int k = 0; k < 4; ++k) {
      // 16-bit sums and differences (|.| <= 510), multiplied and paired into 32 bits.
      const int w = kColumns * v + 8 * k;
      m10 = _mm_add_epi32(m10, _mm_madd_epi16(_mm_add_epi16(plus[k], minus[k]), load(&u_weight_[w])));
      m01 = _mm_add_epi32(m01, _mm_madd_epi16(_mm_sub_epi16(plus[k], minus[k]), load(&v_weight_[w])));
    }
  }
  alignas(16) int32_t sums10[4], sums01[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(sums10), m10);
  _mm_store_si128(reinterpret_cast<__m128i*>(sums01), m01);
  return {sums10[0] + sums10[1] + sums10[2] + sums10[3], sums01[0] + sums01[1] + sums01[2] + sums01[3]};
#else
  return MomentsScalar(centre, step);
#endif
}

}  // namespace uavrecon::slam
