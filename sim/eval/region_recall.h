// Recall by region of the true surface: where a reconstruction is incomplete. The ground-truth
// samples are split by their normals and heights into
//   "top"      normal within 45 deg of +z (roofs, the top of a cylinder or cuboid)
//   "underside" normal within 45 deg of -z (overhangs; the face resting on the ground is never
//              sampled, world/ground_truth.h)
//   "sides z in [a, b) m" the rest, in `side_bands` equal height bands from the lowest to the
//              highest side sample
// and recall@tau (docs/architecture.md, "Metrics") is computed per region. Regions without samples are left out.
#ifndef UAVRECON_SIM_EVAL_REGION_RECALL_H_
#define UAVRECON_SIM_EVAL_REGION_RECALL_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"

namespace uavrecon::eval {

struct RegionRecall {
  std::string region;   // as above
  int64_t samples = 0;  // ground-truth samples in the region
  double share = 0;     // samples / all samples
  double recall = 0;    // in [0, 1]
};

// INVALID_ARGUMENT when `normals` does not match `samples` in size, tau <= 0 or side_bands < 1.
// Thread-safe (pure).
absl::StatusOr<std::vector<RegionRecall>> RecallByRegion(std::span<const Eigen::Vector3f> cloud,
                                                         std::span<const Eigen::Vector3f> samples,
                                                         std::span<const Eigen::Vector3f> normals,
                                                         double recall_threshold_m, int side_bands);

}  // namespace uavrecon::eval

#endif  // UAVRECON_SIM_EVAL_REGION_RECALL_H_
