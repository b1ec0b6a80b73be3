// The right image of one camera frame as work two threads share (internal to sim/mission,
// frame_pipeline.h): render it and build its ORB pyramid, then extract its pyramid levels in
// a few chunks of about equal cost. Each part is done by whichever thread claims it first, so
// the thread that comes free first starts and the other joins in for the levels that are
// left. Rendering and extraction are pure functions of the pose and the image, and every
// part writes its own slot, so the features are the same bytes whoever did what (the
// levels are concatenated in order at the end, as OrbExtractor::Extract does).
#ifndef UAVRECON_SIM_MISSION_RIGHT_IMAGE_WORK_H_
#define UAVRECON_SIM_MISSION_RIGHT_IMAGE_WORK_H_

#include <atomic>
#include <cstdint>
#include <exception>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "sim/camera/renderer.h"
#include "sim/slam/orb_extractor.h"

namespace uavrecon::mission::internal {

// Pyramid levels split into at most `chunks` consecutive ranges [first, last) of about equal
// area (a level's extraction costs about its pixel count): for 8 levels at 1.2 and 4 chunks,
// {0}, {1}, {2, 3}, {4..7}. `scales` is the pyramid's per-level scale (PyramidScales::scale).
std::vector<std::pair<int, int>> LevelChunks(const std::vector<double>& scales, int chunks);

class RightImageWork {
 public:
  // Renders frame `frame_index`'s right image of the vehicle at `T_world_body` into
  // `frame->right` (StereoRenderer::RenderStereoSide) and extracts it with `extractor` in
  // `level_chunks` (LevelChunks). Everything passed must outlive the work.
  RightImageWork(const camera::StereoRenderer* renderer, const slam::OrbExtractor* extractor,
                 const Eigen::Isometry3d& T_world_body, double timestamp_s, int64_t frame_index,
                 camera::StereoFrame* frame, std::vector<std::pair<int, int>> level_chunks);

  // Called by each thread that may help, any number of times: does the render if no thread
  // has claimed it yet (else waits until it is done), then extracts chunks until none is left
  // to claim. Rethrows what its own parts threw; a part that threw on another thread makes the
  // others stop claiming. A thread that comes after everything is done (even after Finish: a
  // helper that was still mapping) finds nothing to do and returns.
  void Help();

  // How many threads have called Help so far (a hint: another thread may be entering it).
  int helpers_entered() const { return helpers_entered_; }

  // Waits until every chunk is extracted (by any thread) and returns the features. Call once,
  // after Help() on the same thread. Throws when a part failed (the failing thread reports
  // the exception itself).
  slam::OrbFeatures Finish();

  // Wall time of the render and of the extraction (pyramid and every chunk, summed over the
  // threads): valid after Finish.
  double render_s() const { return render_s_; }
  double orb_s() const;

 private:
  void Render();
  void Fail();

  const camera::StereoRenderer* renderer_;
  const slam::OrbExtractor* extractor_;
  Eigen::Isometry3d T_world_body_;
  double timestamp_s_;
  int64_t frame_index_;
  camera::StereoFrame* frame_;
  std::vector<std::pair<int, int>> level_chunks_;

  std::atomic<int> helpers_entered_{0};
  std::atomic<bool> render_claimed_{false};
  std::atomic<bool> rendered_{false};  // set (and notified) when the render is done or failed
  std::atomic<int> next_chunk_{0};
  std::atomic<int> chunks_done_{0};  // set to all (and notified) on failure
  std::atomic<bool> failed_{false};

  slam::OrbExtraction extraction_;  // the levels' slots, written by the chunks' threads
  double render_s_ = 0, pyramid_s_ = 0;
  std::vector<double> chunk_s_;
};

}  // namespace uavrecon::mission::internal

#endif  // UAVRECON_SIM_MISSION_RIGHT_IMAGE_WORK_H_
