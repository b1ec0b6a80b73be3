#include "sim/mission/frame_pipeline.h"

#include <atomic>
#include <memory>
#include <utility>

#include "sim/mission/image_work.h"
#include "sim/mission/stage_clock.h"

namespace uavrecon::mission::internal {
namespace {

// Each image's pyramid levels are extracted in this many parts, so that the thread that
// finishes its own work first can share the rest (each about a quarter of an image's 4.7 ms
// extraction on the reference mission).
constexpr int kImageChunks = 4;
// Each image is rendered in this many bands of rows, so that a thread that would wait for the
// other's render joins in instead (the object's rows cost the most, so more bands than
// threads even out the share).
constexpr int kImageBands = 8;

// SLAM's own stage timings of one frame (orb_ms is 0 for TrackFeatures: the pipeline timed it).
void AddSlamTimes(const slam::FrameResult& r, StageTimes* times) {
  times->orb_s += r.timings.orb_ms * 1e-3;
  times->stereo_s += r.timings.stereo_ms * 1e-3;
  times->tracking_s += r.timings.tracking_ms * 1e-3;
  times->local_mapping_s += r.timings.local_mapping_ms * 1e-3;
  times->bundle_adjustment_s += r.timings.bundle_adjustment_ms * 1e-3;
}

}  // namespace

FramePipeline::FramePipeline(const camera::StereoRenderer* renderer, slam::StereoSlam* slam,
                             int threads, FrameSink sink, StageTimes* times)
    : renderer_(renderer),
      slam_(slam),
      threads_(threads),
      sink_(std::move(sink)),
      times_(times),
      helper_(threads == 2 ? std::make_unique<SerialWorker>() : nullptr),
      row_bands_(RowBands(renderer->intrinsics().height_px, kImageBands, camera::StereoRenderer::kViewRowAlignment)),
      level_chunks_(LevelChunks(slam->extractor().scales().scale, kImageChunks)) {}

FramePipeline::~FramePipeline() {
  if (in_flight_) in_flight_->result.wait();
}

bool FramePipeline::Process(const vehicle::VehicleState& state, double t_s, int64_t index,
                            const ApplyTracking& apply, const SlamIdle& idle, const WhileSlamBusy& busy) {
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

  // Both images, their bands rendered and their levels extracted by whichever thread comes to
  // them first: this one starts on the left image, the helper on the right once it has
  // tracked the previous frame (local mapping comes in bursts at keyframes, when this thread
  // does it all), and each then joins the other's image for what is left. Rendering and
  // extraction are pure functions of the pose and the image, so the bytes are the same.
  using Side = camera::StereoRenderer::Side;
  auto progress = std::make_shared<std::atomic<int>>(0);
  auto left = std::make_shared<ImageWork>(renderer_, &slam_->extractor(), T_world_body, t_s, index, Side::kLeft,
                                          &frame, row_bands_, level_chunks_, progress.get());
  auto right = std::make_shared<ImageWork>(renderer_, &slam_->extractor(), T_world_body, t_s, index, Side::kRight,
                                           &frame, row_bands_, level_chunks_, progress.get());
  auto helper_began = std::make_shared<std::atomic<bool>>(false);
  std::future<void> helper_helped = helper_->Submit([left, right, progress, helper_began] {
    *helper_began = true;
    HelpWithBoth(right.get(), left.get(), progress.get());
  });
  HelpWithBoth(left.get(), right.get(), progress.get());
  // This thread has done both images while the helper never came to them: the helper is
  // still tracking the frame in flight (mapping a keyframe), so its time is free.
  if (busy && in_flight_ && !*helper_began) busy(in_flight_->index, *in_flight_->images);
  // The helper's part is done (or it found nothing left), so every part is; rethrows the
  // helper's own failure. When it had not begun, this waits for it to end frame k's
  // tracking, which Settle waits for anyway.
  helper_helped.get();
  slam::OrbFeatures left_features = left->Finish();
  slam::OrbFeatures right_features = right->Finish();
  times_->render_s += left->render_s() + right->render_s();
  times_->orb_s += left->orb_s() + right->orb_s();
  if (!Settle(apply)) return false;
  if (idle) idle();
  if (sink_) sink_(frame, state, T_world_camera_true);
  in_flight_ = InFlight{helper_->Submit([this, l = std::move(left_features), r = std::move(right_features), t_s]() mutable {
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
