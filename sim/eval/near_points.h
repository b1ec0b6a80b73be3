// "Has this query a cloud point within r?" for many queries: the recall of a map against the
// ground-truth samples at every metrics tick (issue 20: it was 3.4 ms of a 15 ms camera frame
// on a short mission, a PCL kd-tree rebuilt and searched for the nearest point each tick).
// A uniform grid of cells a little larger than r over the cloud's bounding box answers with
// at most 27 cell visits and stops at the first point within r.
//
// The answer is exact for the distance PCL's KdTreeFLANN computes (FLANN's L2_Simple: float
// differences, squared and summed x, y, z in that order, compared in float with r*r rounded
// to float), so recall is the same number as with the kd-tree, bit for bit.
//
// Immutable after construction: thread-safe for concurrent queries.
#ifndef UAVRECON_SIM_EVAL_NEAR_POINTS_H_
#define UAVRECON_SIM_EVAL_NEAR_POINTS_H_

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "absl/container/flat_hash_map.h"

namespace uavrecon::eval {

class NearPointIndex {
 public:
  // Requires radius_m > 0 and finite points (both hold for maps and sample sets; a non-finite
  // point is never within reach and is left out).
  NearPointIndex(std::span<const Eigen::Vector3f> points, double radius_m);

  // True when some point p has L2_Simple(query, p) <= float(radius_m^2).
  bool AnyWithin(const Eigen::Vector3f& query) const;

  size_t size() const { return points_.size(); }

 private:
  using CellKey = int64_t;
  CellKey KeyOf(int64_t ix, int64_t iy, int64_t iz) const { return (ix * ny_ + iy) * nz_ + iz; }
  bool CellHolds(CellKey key, const Eigen::Vector3f& query) const;

  std::vector<Eigen::Vector3f> points_;  // sorted by cell
  float radius_squared_;
  double cell_m_;
  Eigen::Vector3d origin_m_ = Eigen::Vector3d::Zero();
  int64_t nx_ = 0, ny_ = 0, nz_ = 0;
  // Cell -> [begin, end) in points_: a dense table while the box holds few enough cells, a
  // hash map otherwise (a far outlier must not make the table huge).
  std::vector<uint32_t> dense_begin_;  // nx*ny*nz + 1 entries when dense
  absl::flat_hash_map<CellKey, std::pair<uint32_t, uint32_t>> sparse_;
};

}  // namespace uavrecon::eval

#endif  // UAVRECON_SIM_EVAL_NEAR_POINTS_H_
