#include "sim/mission/frame_pipeline.h"

#include <atomic>
#include <memory>
#include <utility>

#include "sim/mission/stage_clock.h"

namespace uavrecon::mission::internal {
namespace {

// SLAM's own stage timings of one frame (orb_ms is 0 for TrackFeatures: the pipeline timed it).
void AddSlamTimes(const slam::FrameResult& r, StageTimes* times) {
  times->orb_s += r.timings.orb_ms * 1e-3;
  times->stereo_s += r.timings.stereo_ms * 1e-3;
  times->tracking_s += r.timings.tracking_ms * 1e-3;
  times->local_mapping_s += r.timings.local_mapping_ms * 1e-3;
  times->bundle_adjustment_s += r.timings.bundle_adjustment_ms * 1e-3;
}

// The right image of one frame, rendered and its features extracted by whichever thread
// claims it first.
struct RightSide {
  void Make(const camera::StereoRenderer& renderer, const slam::StereoSlam& slam, const Eigen::Isometry3d& T_world_body,
            double t_s, int64_t index, camera::StereoFrame* frame) {
    const Clock::time_point render_start = Clock::now();
    renderer.RenderStereoSide(T_world_body, t_s, index, camera::StereoRenderer::Side::kRight, false, frame);
    render_s = SecondsSince(render_start);
    const Clock::time_point orb_start = Clock::now();
    features = slam.ExtractFeatures(frame->right);
    orb_s = SecondsSince(orb_start);
  }
  std::atomic<bool> claimed{false};
  slam::OrbFeatures features;
  double render_s = 0, orb_s = 0;
};

}  // namespace

FramePipeline::FramePipeline(const camera::StereoRenderer* renderer, slam::StereoSlam* slam,
                             int threads, FrameSink sink, StageTimes* times)
    : renderer_(renderer),
      slam_(slam),
      threads_(threads),
      sink_(std::move(sink)),
      times_(times),
      helper_(threads == 2 ? std::make_unique<SerialWorker>() : nullptr) {}

FramePipeline::~FramePipeline() {
  if (in_flight_) in_flight_->result.wait();
}

bool FramePipeline::Process(const vehicle::VehicleState& state, double t_s, int64_t index,
                            const ApplyTracking& apply, const SlamIdle& idle) {
  const Eigen::Isometry3d T_world_body = state.T_world_body();
  camera::StereoFrame& frame = frames_[buffer_];
  const Eigen::Isometry3d T_world_camera_true = T_world_body * renderer_->T_body_camera();

  if (threads_ == 1) {
    const Clock::time_point render_start = Clock::now();
    renderer_->RenderStereo(T_world_body, t_s, index, false, &frame);
    times_->render_s += SecondsSince(render_start);
    if (!Settle(apply)) return false;
    if (idle) idle();
    if (sink_) sink_(frame, state, T_world_camera_true);
    std::promise<slam::FrameResult> tracked;
    tracked.set_value(slam_->Track(frame.left, frame.right, t_s));
    in_flight_ = InFlight{tracked.get_future(), T_world_camera_true, index, &frame};
    buffer_ = 1 - buffer_;
    return true;
  }

  // The right image, rendered and its features extracted, by whichever thread comes to it
  // first: the helper after the previous frame's tracking, or this one after the left image
  // when the helper is still mapping (local mapping comes in bursts at keyframes). Rendering
  // and extraction are pure functions of the pose and the image, so either gives the same bytes.
  auto right = std::make_shared<RightSide>();
  std::future<void> helper_did_right = helper_->Submit([this, &frame, right, T_world_body, t_s, index] {
    if (!right->claimed.exchange(true)) right->Make(*renderer_, *slam_, T_world_body, t_s, index, &frame);
  });
  const Clock::time_point render_start = Clock::now();
  renderer_->RenderStereoSide(T_world_body, t_s, index, camera::StereoRenderer::Side::kLeft, false, &frame);
  times_->render_s += SecondsSince(render_start);
  const Clock::time_point orb_start = Clock::now();
  slam::OrbFeatures left_features = slam_->ExtractFeatures(frame.left);
  times_->orb_s += SecondsSince(orb_start);
  if (!right->claimed.exchange(true)) {
    right->Make(*renderer_, *slam_, T_world_body, t_s, index, &frame);
  } else {
    helper_did_right.get();
  }
  times_->render_s += right->render_s;
  times_->orb_s += right->orb_s;
  if (!Settle(apply)) return false;
  if (idle) idle();
  if (sink_) sink_(frame, state, T_world_camera_true);
  in_flight_ = InFlight{helper_->Submit([this, l = std::move(left_features), r = std::move(right->features), t_s]() mutable {
                          return slam_->TrackFeatures(std::move(l), std::move(r), t_s);
                        }),
                        T_world_camera_true, index, &frame};
  buffer_ = 1 - buffer_;
  return true;
}

bool FramePipeline::Settle(const ApplyTracking& apply) {
  if (!in_flight_) return true;
  TrackedFrame done{in_flight_->result.get(), in_flight_->T_world_camera_true, in_flight_->index,
                    in_flight_->images};
  in_flight_.reset();
  AddSlamTimes(done.slam, times_);
  return apply(done);
}

}  // namespace uavrecon::mission::internal
