// The epipolar band test of new-point triangulation (keyframe_triangulator.cc) over many
// keypoints, declared in a header with no inline code so that the file built for AVX2
// (epipolar_avx2.cc) can include it.
#ifndef UAVRECON_SIM_SLAM_EPIPOLAR_KERNELS_H_
#define UAVRECON_SIM_SLAM_EPIPOLAR_KERNELS_H_

namespace uavrecon::slam::internal {

// For keypoints k in [0, n) four at a time, in order: appends index[k] to `near` when
// (a x[k] + b y[k] + c)^2 * inverse is not above threshold[k], in that arithmetic, so each
// decision is the scalar test's ((a x + b y) + c, then e * e * inverse, no FMA). Returns how
// many it appended (`near` needs room for n) and sets *done to the first keypoint it left (n
// rounded down to a multiple of 4). Requires base::CpuHasAvx2(); a build without AVX2 does
// nothing (*done = 0).
int NearEpipolarLineAvx2(const double* x, const double* y, const double* threshold, const int* index, int n,
                         double a, double b, double c, double inverse, int* near, int* done);

}  // namespace uavrecon::slam::internal

#endif  // UAVRECON_SIM_SLAM_EPIPOLAR_KERNELS_H_
