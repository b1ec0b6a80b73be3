// Admission by cost: what a valid spec would take to run, estimated before it runs, and the
// limits a server (or the CLI) refuses specs beyond. Each field may be in range on its own
// while their product is not: a 100 m x 200 m cylinder sampled at 1e5 points per m^2 asks
// for 1.6e10 ground-truth samples (hundreds of GB), which crashed the server (issue 22).
#ifndef UAVRECON_SIM_SPEC_COST_H_
#define UAVRECON_SIM_SPEC_COST_H_

#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::spec {

struct CostLimits {
  // Ground-truth samples with their kd-tree. Measured (`uavrecon run`, 0.5 s of the default
  // spec): 3.1e6 samples raised the peak memory by 93 MB (~30 bytes each) and the set-up by
  // 5.5 s, so 5e6 is ~150 MB and ~9 s. The reference cylinder at 400 per m^2 takes 1.3e4.
  double max_ground_truth_samples = 5e6;
  // Camera frames over the sim-time limit: the trajectories keep one pose each (2e6 frames
  // is 9 h at 60 Hz).
  double max_camera_frames = 2e6;
  // Rays cast for one stereo frame at most (two images, width x height x edge samples; the
  // reference camera's bound is 2.5e6).
  double max_rays_per_frame = 6e7;
  // Physics steps over the sim-time limit (the reference spec allows 9e5).
  double max_physics_steps = 2e9;
};

struct MissionCost {
  double surface_area_m2 = -1;       // the object's; -1 when unknown (a mesh not inspected)
  double ground_truth_samples = -1;  // surface area x density; -1 when the area is unknown
  double camera_frames = 0;
  double rays_per_frame = 0;
  double physics_steps = 0;
};

// The area of a built-in shape's surface that ground truth samples (the face on the ground
// left out); -1 for a mesh, whose area only its file knows (MeshFacts).
double AnalyticSurfaceArea_m2(const uavrecon::v1::ObjectSpec& object);

// The estimate for `spec`, taking the object's area as `surface_area_m2` (-1: unknown). Only
// meaningful for a spec whose fields are each in range.
MissionCost EstimateMissionCost(const uavrecon::v1::MissionSpec& spec, double surface_area_m2);

}  // namespace uavrecon::spec

#endif  // UAVRECON_SIM_SPEC_COST_H_
