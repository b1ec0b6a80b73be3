// What a mission produces, how it reports progress, and how it is cancelled.
#ifndef UAVRECON_SIM_MISSION_MISSION_RESULT_H_
#define UAVRECON_SIM_MISSION_MISSION_RESULT_H_

#include <atomic>
#include <span>
#include <string>
#include <vector>

#include <functional>

#include <Eigen/Geometry>

#include "sim/dense/tsdf_model.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::mission {

// Set from any thread; the mission stops within one camera period of sim time.
class CancelToken {
 public:
  void Cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> cancelled_{false};
};

// `cancel` as the poll the long set-up stages take (empty when `cancel` is null).
inline std::function<bool()> CancelPoll(const CancelToken* cancel) {
  if (cancel == nullptr) return nullptr;
  return [cancel] { return cancel->cancelled(); };
}

struct CloudPoint {
  Eigen::Vector3f position_m;
  int observations = 0;  // keyframes observing the point
};

// Receives every MissionEvent of a mission, in order, on the mission's thread. Implementations
// must not block for long (the server queues and fans out); they may be called from several
// missions' threads at once if shared.
class MissionObserver {
 public:
  virtual ~MissionObserver() = default;
  virtual void OnEvent(const uavrecon::v1::MissionEvent& event) = 0;
  // Observers that show a mission while it flies return true to get OnMapSnapshot.
  virtual bool WantsMapSnapshots() const { return false; }
  // Every metrics period (after that period's metrics event): the current SLAM map, ordered
  // by map point id. Called on the mission's thread; must not block for long.
  virtual void OnMapSnapshot(std::span<const CloudPoint> cloud) { (void)cloud; }
};



struct TimedPose {
  double timestamp_s = 0;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
};

// Wall-clock seconds spent in each stage of the loop (for the real-time-factor benchmark and
// `run`'s report); `total_s` is the whole loop, so the rest is bookkeeping and events.
struct StageTimes {
  double render_s = 0;
  double orb_s = 0;
  double stereo_s = 0;
  double tracking_s = 0;
  double local_mapping_s = 0;     // keyframe insertion, culling, triangulation and BA
  double bundle_adjustment_s = 0; // the BA part of local_mapping_s
  double planner_s = 0;
  double eval_s = 0;
  double physics_s = 0;           // controller and Bullet
  double dense_s = 0;             // keyframe depth and fusion, final re-fusion and extraction
  double total_s = 0;
};

struct MissionResult {
  uavrecon::v1::Mission::State state = uavrecon::v1::Mission::STATE_UNSPECIFIED;
  std::string error;  // why it failed; empty otherwise
  uavrecon::v1::MissionSummary summary;
  // Final SLAM map, ordered by map point id.
  std::vector<CloudPoint> cloud;
  // Left camera poses at every camera frame (true), and where SLAM had a pose (estimated).
  std::vector<TimedPose> true_trajectory;
  std::vector<TimedPose> estimated_trajectory;
  std::vector<uavrecon::v1::NbvPlan> nbv_plans;
  std::vector<uavrecon::v1::MetricsSample> metrics;
  // The dense model (spec.dense), empty when it is off.
  dense::DenseCloud dense_cloud;
  dense::DenseMesh dense_mesh;
  // Not deterministic (wall clock); not written to the result files.
  StageTimes stage_times;
};

}  // namespace uavrecon::mission

#endif  // UAVRECON_SIM_MISSION_MISSION_RESULT_H_
