// One image of a camera frame's stereo pair as work two threads share (internal to
// sim/mission, frame_pipeline.h): render it in bands of rows, then (on the thread that ends the last
// band) anti-alias it and build its ORB pyramid, then extract its pyramid levels in a few
// chunks of about equal cost. Each band and chunk is done by whichever thread claims it
// first, so the thread that comes free first starts and the other joins in for what is left.
// Rendering and extraction are pure functions of the pose and the image, and every part
// writes its own rows or slot, so the image and the features are the same bytes whoever did
// what (StereoRenderer::RenderViewRows; the levels are concatenated in order at the end, as
// OrbExtractor::Extract does).
#ifndef UAVRECON_SIM_MISSION_IMAGE_WORK_H_
#define UAVRECON_SIM_MISSION_IMAGE_WORK_H_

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

// Image rows [0, height) split into at most `bands` consecutive ranges [y0, y1) of equal
// height, each y0 a multiple of `alignment` (StereoRenderer::kViewRowAlignment); the last
// ends at `height`. Requires height >= 1, bands >= 1 and alignment >= 1.
std::vector<std::pair<int, int>> RowBands(int height, int bands, int alignment);

class ImageWork {
 public:
  // Renders `side` of frame `frame_index` (at `timestamp_s`) of the vehicle at `T_world_body`
  // into `frame` (the bytes StereoRenderer::RenderStereoSide writes without depth) in
  // `row_bands` (RowBands) and extracts it with `extractor` in `level_chunks` (LevelChunks).
  // Sizes the side's image (and for kLeft sets the frame's timestamp and index, and empties
  // its depth) at once. Everything passed must outlive the work.
  ImageWork(const camera::StereoRenderer* renderer, const slam::OrbExtractor* extractor,
            const Eigen::Isometry3d& T_world_body, double timestamp_s, int64_t frame_index,
            camera::StereoRenderer::Side side, camera::StereoFrame* frame, std::vector<std::pair<int, int>> row_bands,
            std::vector<std::pair<int, int>> level_chunks);

  // Called by each thread that may help, any number of times: renders bands until none is
  // left to claim (the thread that ends the last one also anti-aliases the image and builds
  // its pyramid), waits until that is done, then extracts chunks until none is left to claim. Rethrows what its own parts threw; a part that threw on another thread makes the
  // others stop claiming. A thread that comes after everything is done (even after Finish: a
  // helper that was still mapping) finds nothing to do and returns.
  void Help();

  // How many threads have called Help so far (a hint: another thread may be entering it).
  int helpers_entered() const { return helpers_entered_; }

  // Waits until every chunk is extracted (by any thread) and returns the features. Call once,
  // after Help() on the same thread. Throws when a part failed (the failing thread reports
  // the exception itself).
  slam::OrbFeatures Finish();

  // Wall time of the render (every band and the anti-aliasing) and of the extraction
  // (pyramid and every chunk), summed over the threads: valid after Finish.
  double render_s() const;
  double orb_s() const;

 private:
  void RenderBands();
  // The last band's thread: anti-aliasing, noise and the pyramid.
  void FinishRender();
  void Fail();

  const camera::StereoRenderer* renderer_;
  const slam::OrbExtractor* extractor_;
  Eigen::Isometry3d T_world_camera_;
  uint64_t noise_key_;
  cv::Mat* image_;             // the frame's image of the side
  camera::RenderedView view_;  // its image is *image_'s buffer
  std::vector<std::pair<int, int>> row_bands_;
  std::vector<std::pair<int, int>> level_chunks_;

  std::atomic<int> helpers_entered_{0};
  std::atomic<int> next_band_{0};
  std::atomic<int> bands_done_{0};
  std::atomic<bool> rendered_{false};  // set (and notified) when the render is done or failed
  std::atomic<int> next_chunk_{0};
  std::atomic<int> chunks_done_{0};  // set to all (and notified) on failure
  std::atomic<bool> failed_{false};

  slam::OrbExtraction extraction_;  // the levels' slots, written by the chunks' threads
  double finish_s_ = 0, pyramid_s_ = 0;
  std::vector<double> band_s_, chunk_s_;
};

}  // namespace uavrecon::mission::internal

#endif  // UAVRECON_SIM_MISSION_IMAGE_WORK_H_
