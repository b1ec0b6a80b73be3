#include "sim/mission/cloud_evaluation.h"

namespace uavrecon::mission {

world::SurfaceSamples MissionGroundTruth(const uavrecon::v1::MissionSpec& spec, const world::Scene& scene,
                                         const CancelToken* cancel) {
  // A seed of its own, so the samples do not repeat the scene's texture or noise streams.
  return scene.SampleSurface(spec.eval().ground_truth_density_per_m2(), spec.seed() ^ 0x5a5a5a5aull,
                             CancelPoll(cancel));
}

world::SurfaceSamples CropSamplesForEvaluation(const world::SurfaceSamples& samples,
                                               const uavrecon::v1::PlannerSpec& planner) {
  world::SurfaceSamples inside;
  for (size_t i = 0; i < samples.points_m.size(); ++i) {
    if (!InsideEvaluationCrop(samples.points_m[i], planner)) continue;
    inside.points_m.push_back(samples.points_m[i]);
    inside.normals.push_back(samples.normals[i]);
  }
  return inside;
}

std::unique_ptr<eval::SurfaceMetrics> MissionSurfaceMetrics(const uavrecon::v1::MissionSpec& spec,
                                                            const world::Scene& scene,
                                                            std::vector<Eigen::Vector3f> samples) {
  const world::Scene* scene_ptr = &scene;
  return std::make_unique<eval::SurfaceMetrics>(
      std::move(samples), [scene_ptr](const Eigen::Vector3d& p) { return scene_ptr->DistanceToSurface_m(p); },
      spec.eval().recall_threshold_m(), spec.eval().precision_threshold_m());
}

}  // namespace uavrecon::mission
