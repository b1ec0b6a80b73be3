#include "sim/mission/right_image_work.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "sim/mission/stage_clock.h"

namespace uavrecon::mission::internal {

std::vector<std::pair<int, int>> LevelChunks(const std::vector<double>& scales, int chunks) {
  std::vector<double> area(scales.size());
  for (size_t l = 0; l < scales.size(); ++l) area[l] = 1.0 / (scales[l] * scales[l]);
  const double total = std::accumulate(area.begin(), area.end(), 0.0);
  // Level l joins the chunk its cumulative area share starts in.
  std::vector<std::pair<int, int>> ranges;
  int current = -1;
  double before = 0;
  for (int l = 0; l < static_cast<int>(scales.size()); ++l) {
    const int chunk = std::min(chunks - 1, static_cast<int>(chunks * before / total));
    if (chunk != current) {
      ranges.push_back({l, l + 1});
      current = chunk;
    } else {
      ranges.back().second = l + 1;
    }
    before += area[l];
  }
  return ranges;
}

RightImageWork::RightImageWork(const camera::StereoRenderer* renderer, const slam::OrbExtractor* extractor,
                               const Eigen::Isometry3d& T_world_body, double timestamp_s, int64_t frame_index,
                               camera::StereoFrame* frame, std::vector<std::pair<int, int>> level_chunks)
    : renderer_(renderer),
      extractor_(extractor),
      T_world_body_(T_world_body),
      timestamp_s_(timestamp_s),
      frame_index_(frame_index),
      frame_(frame),
      level_chunks_(std::move(level_chunks)),
      chunk_s_(level_chunks_.size(), 0.0) {}

void RightImageWork::Render() {
  const Clock::time_point render_start = Clock::now();
  renderer_->RenderStereoSide(T_world_body_, timestamp_s_, frame_index_, camera::StereoRenderer::Side::kRight,
                              false, frame_);
  render_s_ = SecondsSince(render_start);
  const Clock::time_point pyramid_start = Clock::now();
  extraction_ = extractor_->BeginExtraction(frame_->right);
  pyramid_s_ = SecondsSince(pyramid_start);
}

void RightImageWork::Fail() {
  failed_ = true;
  rendered_ = true;
  rendered_.notify_all();
  chunks_done_ = static_cast<int>(level_chunks_.size());
  chunks_done_.notify_all();
}

void RightImageWork::Help() {
  ++helpers_entered_;
  try {
    if (!render_claimed_.exchange(true)) {
      Render();
      rendered_ = true;
      rendered_.notify_all();
    } else {
      rendered_.wait(false);
    }
    const int chunks = static_cast<int>(level_chunks_.size());
    for (int c = next_chunk_++; c < chunks && !failed_; c = next_chunk_++) {
      const Clock::time_point start = Clock::now();
      for (int level = level_chunks_[c].first; level < level_chunks_[c].second; ++level) {
        extractor_->ExtractLevel(level, &extraction_);
      }
      chunk_s_[c] = SecondsSince(start);
      ++chunks_done_;
      chunks_done_.notify_all();
    }
  } catch (...) {
    Fail();
    throw;
  }
}

slam::OrbFeatures RightImageWork::Finish() {
  const int chunks = static_cast<int>(level_chunks_.size());
  for (int done = chunks_done_; done < chunks; done = chunks_done_) chunks_done_.wait(done);
  if (failed_) throw std::runtime_error("the right image's render or extraction failed on the other thread");
  return extractor_->FinishExtraction(std::move(extraction_));
}

double RightImageWork::orb_s() const {
  return pyramid_s_ + std::accumulate(chunk_s_.begin(), chunk_s_.end(), 0.0);
}

}  // namespace uavrecon::mission::internal
