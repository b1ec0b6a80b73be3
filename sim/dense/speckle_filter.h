// The speckle filter of dense stereo depth: small blobs of disparity that stand apart from
// their surroundings (mismatches) are dropped. What cv::filterSpeckles computes, by another
// algorithm: OpenCV grows each blob pixel by pixel from a raster scan (a wavefront per blob,
// a label per pixel); we label runs of a row and join the runs of neighbouring rows with a
// union-find (Rosenfeld and Pfaltz's two-pass labelling, on runs as in He et al., "Fast
// connected-component labeling", Pattern Recognition 42, 2009). A blob is a connected
// component of a relation on pixels, so any labelling finds the same blobs, and the output
// is the same bytes (speckle_filter_test.cc); ours is about 4x faster (docs/dense.md).
#ifndef UAVRECON_SIM_DENSE_SPECKLE_FILTER_H_
#define UAVRECON_SIM_DENSE_SPECKLE_FILTER_H_

#include <cstdint>

#include <opencv2/core.hpp>

namespace uavrecon::dense {

// Equals cv::filterSpeckles(*disparity, no_disparity, max_speckle_size_px, max_difference):
// a blob is a set of 4-connected pixels other than `no_disparity` whose neighbours differ by
// at most `max_difference`; every pixel of a blob of at most `max_speckle_size_px` pixels
// becomes `no_disparity`. Requires a CV_16SC1 `disparity`, max_speckle_size_px >= 0 and
// max_difference >= 0.
void FilterSpeckles(int16_t no_disparity, int max_speckle_size_px, int max_difference, cv::Mat* disparity);

}  // namespace uavrecon::dense

#endif  // UAVRECON_SIM_DENSE_SPECKLE_FILTER_H_
