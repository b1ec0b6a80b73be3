// Camera frames from the renderer to SLAM, on one thread or as a two-stage pipeline. Internal
// to sim/mission (mission_loop.h).
//
// Either way, frame k's result is handed back (applied) when frame k+1 has been rendered, just
// before frame k+1 goes to SLAM, or by Settle: the autonomy stack acts on SLAM one camera
// period late, as a real one would while the next image is processed.
// threads = 1: each frame is rendered and tracked on the calling thread; its result waits.
// threads = 2: frame k+1's left image is rendered and its features extracted on the calling
// thread while one long-lived helper thread finishes tracking and mapping frame k and then
// renders frame k+1's right image and extracts its features. Both images are work both
// threads share (image_work.h): each thread, done with its own image, renders the bands of
// rows of the other that are not yet claimed (all of the right one while the helper is still
// mapping a keyframe), then extracts the pyramid levels not yet reached.
// (The dense model's fusion runs on a lane of its own, mission_loop.h.)
// SLAM sees the same calls in the same order and results are applied at the same points either
// way, so the results are the same bytes (docs/mission.md, "The pipeline"); nothing but the
// endings of a mission waits for the helper.
#ifndef UAVRECON_SIM_MISSION_FRAME_PIPELINE_H_
#define UAVRECON_SIM_MISSION_FRAME_PIPELINE_H_

#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "sim/camera/renderer.h"
#include "sim/mission/mission_result.h"
#include "sim/mission/mission_runner.h"
#include "sim/mission/serial_worker.h"
#include "sim/slam/stereo_slam.h"
#include "sim/vehicle/hexarotor.h"

namespace uavrecon::mission::internal {

// SLAM's result for one frame, and the true left-camera pose it was rendered from.
struct TrackedFrame {
  slam::FrameResult slam;
  Eigen::Isometry3d T_world_camera_true = Eigen::Isometry3d::Identity();
  int64_t index = 0;
  // The frame's images, valid while `apply` runs (the dense model reads a keyframe's pair).
  const camera::StereoFrame* images = nullptr;
};

// Called with each frame's result, in frame order; returns false when the mission must end
// at that frame (SLAM without a pose for too long).
using ApplyTracking = std::function<bool(const TrackedFrame& frame)>;
// Called once per frame on the calling thread while SLAM is idle, after the previous frame was
// applied and before this one reaches SLAM: the one moment the map may be read safely (with
// two threads the helper tracks in the background otherwise). May be empty.
using SlamIdle = std::function<void()>;

// Called at most once per frame on the calling thread (threads = 2 only) when it has done its
// share of the next frame while the helper is still tracking frame `index` (mostly: mapping a
// keyframe), so it would otherwise wait idle. May read that frame's images, which stay valid
// until the frame is applied, and must not touch SLAM. May be empty.
using WhileSlamBusy = std::function<void(int64_t index, const camera::StereoFrame& images)>;

class FramePipeline {
 public:
  // `renderer` and `slam` must outlive the pipeline; `times` (render, ORB and SLAM wall time)
  // too. `threads` is 1 or 2 (RunOptions::threads, checked by the caller). `sink` may be empty.
  FramePipeline(const camera::StereoRenderer* renderer, slam::StereoSlam* slam, int threads,
                FrameSink sink, StageTimes* times);
  // Waits for the frame in flight, if any (its result is dropped).
  ~FramePipeline();

  // Renders frame `index` at sim time `t_s` from the vehicle's true state, calls `apply` for
  // the previous frame (if any), then `idle`, then passes this frame to the sink and to SLAM,
  // leaving its result in flight. Returns false, leaving this frame untracked, as soon as
  // `apply` does. `busy` (WhileSlamBusy) may run before the previous frame is applied.
  bool Process(const vehicle::VehicleState& state, double t_s, int64_t index, const ApplyTracking& apply,
               const SlamIdle& idle, const WhileSlamBusy& busy = WhileSlamBusy());

  // Waits for the frame in flight, if any, and applies it; returns what `apply` returned (true
  // when nothing was in flight). SLAM is idle afterwards.
  bool Settle(const ApplyTracking& apply);

 private:
  struct InFlight {
    std::future<slam::FrameResult> result;
    Eigen::Isometry3d T_world_camera_true;
    int64_t index = 0;
    const camera::StereoFrame* images = nullptr;  // its buffer, not rendered into before it is applied
  };

  const camera::StereoRenderer* renderer_;
  slam::StereoSlam* slam_;
  const int threads_;
  FrameSink sink_;
  StageTimes* times_;
  // Two buffers: with two threads SLAM may still read frame k's images (the ORB pyramid's
  // level 0 shares them) while frame k+1 is rendered into the other.
  camera::StereoFrame frames_[2];
  int buffer_ = 0;
  std::optional<InFlight> in_flight_;
  std::unique_ptr<SerialWorker> helper_;  // threads = 2 only
  std::vector<std::pair<int, int>> row_bands_;     // an image's row ranges (RowBands)
  std::vector<std::pair<int, int>> level_chunks_;  // an image's level ranges (LevelChunks)
};

}  // namespace uavrecon::mission::internal

#endif  // UAVRECON_SIM_MISSION_FRAME_PIPELINE_H_
