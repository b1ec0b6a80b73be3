#include "sim/mission/cloud_evaluation.h"

namespace uavrecon::mission {

world::SurfaceSamples MissionGroundTruth(const uavrecon::v1::MissionSpec& spec, const world::Scene& scene) {
  // A seed of its own, so the samples do not repeat the scene's texture or noise streams.
  return scene.SampleSurface(spec.eval().ground_truth_density_per_m2(), spec.seed() ^ 0x5a5a5a5aull);
}

}  // namespace uavrecon::mission
