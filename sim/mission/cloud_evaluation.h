// How a mission scores a map cloud against ground truth, shared by RunMission and
// `uavrecon evaluate` (which re-scores a result folder): the map points inside the planner's
// crop box (thesis 3.3) count as the object's model, and the ground truth is the spec's scene
// sampled at eval.ground_truth_density_per_m2 with a seed derived from the spec's seed.
#ifndef UAVRECON_SIM_MISSION_CLOUD_EVALUATION_H_
#define UAVRECON_SIM_MISSION_CLOUD_EVALUATION_H_

#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "sim/eval/surface_metrics.h"
#include "sim/mission/mission_result.h"
#include "sim/world/ground_truth.h"
#include "sim/world/scene.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::mission {

// Inside the crop box of `planner`: radius below polar_radius_m - crop_box.radial_margin_m,
// crop_box.min_z_m < z < crop_box.max_z_m.
inline bool InsideEvaluationCrop(const Eigen::Vector3f& p, const uavrecon::v1::PlannerSpec& planner) {
  const double radius = planner.polar_radius_m() - planner.crop_box().radial_margin_m();
  return std::hypot(p.x(), p.y()) < radius && p.z() > planner.crop_box().min_z_m() &&
         p.z() < planner.crop_box().max_z_m();
}

// The positions of `points` (anything with a Eigen::Vector3f position_m) inside the crop box,
// in order, into `cloud` (cleared first).
template <typename Points>
void CropForEvaluation(const Points& points, const uavrecon::v1::PlannerSpec& planner,
                       std::vector<Eigen::Vector3f>* cloud) {
  cloud->clear();
  for (const auto& p : points) {
    if (InsideEvaluationCrop(p.position_m, planner)) cloud->push_back(p.position_m);
  }
}

// The ground-truth samples (with normals) a mission of `spec` is scored against; `scene` is
// built from spec.scene(). Deterministic for a spec. A `cancel` that fires while sampling
// stops it early (incomplete samples: the caller checks the token and discards them).
world::SurfaceSamples MissionGroundTruth(const uavrecon::v1::MissionSpec& spec, const world::Scene& scene,
                                         const CancelToken* cancel = nullptr);

// The samples of `samples` (points with their normals) inside the crop box of `planner`
// (InsideEvaluationCrop), in order: what dense recall is scored on, and what the known-model
// baseline covers.
world::SurfaceSamples CropSamplesForEvaluation(const world::SurfaceSamples& samples,
                                               const uavrecon::v1::PlannerSpec& planner);

// The metrics a mission of `spec` reports, over `samples` (MissionGroundTruth's points) with
// the exact distance to `scene`'s surface and the spec's thresholds. `scene` must outlive it.
std::unique_ptr<eval::SurfaceMetrics> MissionSurfaceMetrics(const uavrecon::v1::MissionSpec& spec,
                                                            const world::Scene& scene,
                                                            std::vector<Eigen::Vector3f> samples);

}  // namespace uavrecon::mission

#endif  // UAVRECON_SIM_MISSION_CLOUD_EVALUATION_H_
