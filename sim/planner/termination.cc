#include "sim/planner/termination.h"

#include <algorithm>

namespace uavrecon::planner {

PointGrowthMonitor::PointGrowthMonitor(int64_t points_growth_threshold, double growth_window_s)
    : threshold_(points_growth_threshold), window_s_(growth_window_s) {}

void PointGrowthMonitor::Add(double time_s, int64_t map_points) {
  samples_.push_back({time_s, map_points});
  // Keep exactly one sample that is at least a window older than the newest.
  while (samples_.size() >= 2 && samples_[1].time_s <= time_s - window_s_) samples_.pop_front();
}

int64_t PointGrowthMonitor::GrowthOverWindow() const {
  if (samples_.empty()) return -1;
  const Sample& newest = samples_.back();
  const Sample& oldest = samples_.front();
  if (oldest.time_s > newest.time_s - window_s_) return -1;
  return std::max<int64_t>(newest.points - oldest.points, 0);
}

bool PointGrowthMonitor::Saturated() const {
  const int64_t growth = GrowthOverWindow();
  return growth >= 0 && growth < threshold_;
}

}  // namespace uavrecon::planner
