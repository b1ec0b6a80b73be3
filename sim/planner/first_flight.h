// The size-free first flight of the NBV strategies (issue 18, planner.first_flight SIZE_FREE).
//
// The thesis's initial helix (3.2) climbs a fixed helix_height_m, so it assumes the object's
// height: on a shorter object the camera ends above it looking at sky and far ground (SLAM is
// lost), on a taller one it never sees the top. This flight climbs on the same helix with
// helix_height_m as an upper bound and watches the map: while the object reaches the view's
// upper edge its observed top rises with the camera; once the top is inside the view (at most
// half the half field of view above the optical axis, and no longer rising), the climb stops, the vehicle rises to
// the top plus the margin, pitches down so the top stays in the upper third of the view, and
// goes once around at that height (docs/planner.md, "The first flight").
//
// Pure functions and one small value class; thread-compatible.
#ifndef UAVRECON_SIM_PLANNER_FIRST_FLIGHT_H_
#define UAVRECON_SIM_PLANNER_FIRST_FLIGHT_H_

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace uavrecon::planner {

// The top of the observed surface: of the points at or above `min_z_m` whose voxel of
// `resolution_m` has at least `min_support_points` points around it (NBV+ (f)'s rule, so one
// mismatched stereo point cannot raise it).
struct ObservedTop {
  int64_t points = 0;          // supported points counted
  double top_z_m = 0.0;        // the highest of them (meaningful when points > 0)
  double top_radius_m = 0.0;   // their largest distance from the z axis within one voxel of the top
};
ObservedTop MeasureObservedTop(const std::vector<Eigen::Vector3f>& cloud_m, double resolution_m,
                               int min_support_points, double min_z_m);

// Where the go-around flies once the top is found.
struct TopLoop {
  double z_m = 0.0;          // observed top + margin, within [min_z_m, max_z_m]
  double pitch_rad = 0.0;    // positive = down
  double top_z_m = 0.0;      // the observed top it was planned from
  double standoff_m = 0.0;   // horizontal distance from the loop to the top's widest point
};

struct SizeFreeClimbOptions {
  double top_margin_m = 0.5;               // planner.first_flight_top_margin_m
  double vertical_half_fov_rad = 0.5621;   // the camera's (default camera: 32.2 deg)
  double polar_radius_m = 4.0;
  double min_z_m = 0.5;                    // the loop never below planner.initial_height_m
  double max_z_m = 5.0;                    // nor above initial_height_m + helix_height_m
  double max_pitch_rad = 0.7854;           // 45 deg: the steepest loop pitch
  int min_points = 20;                     // fewer supported points: too little to judge
  // The observed top counts as stopped when it rose less than this over `settle_s`.
  double settle_rise_m = 0.1;
  double settle_s = 2.0;
};

// Decides, tick by tick, when the climb has found the top.
class SizeFreeClimb {
 public:
  explicit SizeFreeClimb(const SizeFreeClimbOptions& options) : options_(options) {}

  // One planner tick of the climb: the map's observed top, the camera's height and pitch.
  // Returns the loop once the top is found (then keeps returning nothing new: call it no
  // more). Requires non-decreasing times.
  std::optional<TopLoop> Observe(double sim_time_s, const ObservedTop& top, double camera_z_m,
                                 double camera_pitch_rad);

  // The loop for an observed top (also the planner's cap for later views): the pitch puts
  // the top's rim a third of the half field of view above the optical axis.
  TopLoop LoopFor(const ObservedTop& top) const;

 private:
  SizeFreeClimbOptions options_;
  std::deque<std::pair<double, double>> history_;  // (time, observed top z) within settle_s
};

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_FIRST_FLIGHT_H_
