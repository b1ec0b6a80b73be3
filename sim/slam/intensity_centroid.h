// The intensity centroid of ORB's circular patch (Rublee et al., ICCV 2011, section 3.2; the
// row-pair form of ORB-SLAM2's IC_Angle): the moments m10 = sum x I(x, y) and m01 = sum y I(x, y)
// over the pixels within radius 15 of a keypoint, whose angle atan2(m01, m10) orients the
// keypoint. Integer sums, so the vector forms (SSE2, 16 columns of two rows at a time; AVX2,
// 32, where the CPU has it) give exactly the scalar one's values; it took most of the
// descriptor stage's time per keypoint.
#ifndef UAVRECON_SIM_SLAM_INTENSITY_CENTROID_H_
#define UAVRECON_SIM_SLAM_INTENSITY_CENTROID_H_

#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

namespace uavrecon::slam {

class IntensityCentroid {
 public:
  static constexpr int kHalfPatch = 15;  // ORB's 31x31 patch

  IntensityCentroid();

  struct Moments {
    int m10 = 0, m01 = 0;
    bool operator==(const Moments&) const = default;
  };
  // Moments of the patch centred at pixel (x, y) of `image` (CV_8UC1), which must lie at least
  // kHalfPatch + 1 pixels from every border (the vector forms read one column beyond): the
  // AVX2 form where the CPU has it (base::CpuHasAvx2), else the SSE2 one.
  Moments Of(const cv::Mat& image, int x, int y) const;
  // The SSE2 form (the scalar one in a build without SSE2), whatever the CPU; for tests.
  Moments OfSse2(const cv::Mat& image, int x, int y) const;
  // The same sums, one pixel at a time (the reference the vector form is tested against).
  Moments OfScalar(const cv::Mat& image, int x, int y) const;

 private:
  // The patch's centre pixel in `image`, checking Of's preconditions.
  static const uint8_t* PatchCentre(const cv::Mat& image, int x, int y);
  // The two forms on the patch centred at `centre`, rows `step` bytes apart.
  Moments MomentsScalar(const uint8_t* centre, int step) const;
  Moments MomentsSse2(const uint8_t* centre, int step) const;

  // Half-width of the circle at each row offset v = 0..15.
  std::array<int, kHalfPatch + 1> half_width_;
  // Per row offset v = 0..15, one after another, 32 columns u = -16..15: u inside the circle
  // (else 0), for m10, and v inside it (else 0), for m01.
  static constexpr int kColumns = 32;
  std::array<int16_t, kColumns * (kHalfPatch + 1)> u_weight_, v_weight_;
};

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_INTENSITY_CENTROID_H_
