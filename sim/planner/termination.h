// End of reconstruction (thesis 3.7): the map is saturated when the number of map points grew
// by fewer than a threshold over a time window.
#ifndef UAVRECON_SIM_PLANNER_TERMINATION_H_
#define UAVRECON_SIM_PLANNER_TERMINATION_H_

#include <cstdint>
#include <deque>

namespace uavrecon::planner {

// Keeps the point-count history needed for one growth window. Not thread-safe.
class PointGrowthMonitor {
 public:
  // Requires growth_window_s > 0, points_growth_threshold >= 0.
  PointGrowthMonitor(int64_t points_growth_threshold, double growth_window_s);

  // Records the map size at time_s (non-decreasing times).
  void Add(double time_s, int64_t map_points);
  // True when the history spans the window and the map grew by fewer than the threshold
  // since the newest sample at least one window old (thesis 3.7; a shrinking map counts as
  // no growth). False before any sample is a window old.
  bool Saturated() const;
  // Growth since that reference sample, or -1 when the history is too short.
  int64_t GrowthOverWindow() const;

 private:
  struct Sample {
    double time_s;
    int64_t points;
  };
  int64_t threshold_;
  double window_s_;
  std::deque<Sample> samples_;
};

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_TERMINATION_H_
