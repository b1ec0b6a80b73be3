// The view planning of COVERAGE_NBV (issue 19, docs/planner.md "COVERAGE_NBV"): candidate
// views on the polar cylinder and on a ring above the observed top, each scored by the
// surface frontier voxels of the occupancy map it would see (sim/occupancy), picked greedily by
// new gain over flight time, and flown as one tour of cylinder and ring legs.
//
// The gain/cost choice follows Bircher et al. (ICRA 2016, eq. 1, gain discounted by path cost)
// in its ratio form; the greedy pick of the view that adds the most unseen voxels is the
// classic set-cover greedy, so two views of the same hole are not both flown. Candidates are
// object-centred (Vasquez-Gomez et al. 2014) on the thesis's polar cylinder (3.1), so every
// view keeps the standoff the first flight measured.
//
// Pure functions; thread-safe.
#ifndef UAVRECON_SIM_PLANNER_COVERAGE_VIEWS_H_
#define UAVRECON_SIM_PLANNER_COVERAGE_VIEWS_H_

#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/geometry/setpoint.h"
#include "sim/occupancy/frontier.h"
#include "sim/occupancy/occupancy_map.h"
#include "sim/occupancy/view_gain.h"
#include "sim/planner/nbv_positioning.h"
#include "sim/planner/planner.h"
#include "sim/planner/polar_trajectory.h"

namespace uavrecon::planner {

// Where candidate views are placed.
struct CoverageCandidateOptions {
  double polar_radius_m = 4.0;
  double bearing_step_rad = 0.349;  // 20 deg
  double min_z_m = 0.5;             // lowest view (planner.initial_height_m)
  double max_z_m = 5.0;             // highest view on the cylinder
  double height_step_m = 0.5;
  std::vector<double> pitches_rad = {0.0};  // positive looks down
  // The ring above the top (no ring when ring_radius_m <= 0).
  double ring_radius_m = 0.0;
  double ring_z_m = 0.0;
  double ring_pitch_rad = 0.436;  // 25 deg down
  // Tracking: a candidate that could be picked (at least min_gain_voxels visible) but whose
  // view would hold close structure (occupied voxels within camera.close_range_m) in less than
  // min_close_share of the image is dropped: stereo SLAM loses track looking past the object
  // (a seed-1 dome mission lost it climbing above the top pitched up, 12% of the image close).
  int min_gain_voxels = 10;
  double min_close_share = 0.25;
};

struct CoverageView {
  ViewPose view;                // the body's pose (yaw faces the axis)
  bool on_ring = false;         // on the ring above the top, else on the polar cylinder
  std::vector<int> visible;     // indices into the frontier it was evaluated against; empty
                                // when dropped for tracking
  double close_share = -1.0;    // CloseStructureShare of its view; -1 when not computed
};

// Every candidate pose of `options`, without visibility (`visible` empty): cylinder views in
// (height, bearing, pitch) order, then ring views by bearing; deterministic.
std::vector<CoverageView> CandidateViewPoses(const CoverageCandidateOptions& options);

// The world pose of the camera (T_world_camera) when the body holds `view`.
Eigen::Isometry3d CameraPoseOfView(const ViewPose& view, const PlannerCamera& camera);

// Every candidate of `options`, with the frontier voxels its camera would see (none for one
// dropped for tracking). Cylinder views in (height, bearing, pitch) order, then ring views by
// bearing; deterministic.
std::vector<CoverageView> EvaluateCandidateViews(const occupancy::OccupancyGrid& grid,
                                                 std::span<const occupancy::FrontierVoxel> frontier,
                                                 const CoverageCandidateOptions& options,
                                                 const PlannerCamera& camera,
                                                 const occupancy::ViewGainOptions& gain);

struct CoverageSelectionOptions {
  int max_views = 6;
  int min_gain_voxels = 30;
  double cost_offset_s = 10.0;
  MotionLimits limits;  // of the polar cylinder
  double polar_radius_m = 4.0;
  double ring_radius_m = 0.0;
  double ring_z_m = 0.0;
};

struct CoverageSelection {
  std::vector<int> order;      // indices into the candidates, in flight order
  std::vector<int> new_gain;   // the unseen frontier voxels each added when picked
  int best_gain = 0;           // the largest gain of any single candidate
};

// Estimated time to fly from view `a` to view `b` (at rest to at rest, without blends): on one
// surface the slowest coordinate's time; between the cylinder and the ring, the climb on the
// cylinder to the ring's height, the radial move and the turn.
double CoverageFlightTime_s(const CoverageView& a, const CoverageView& b, const CoverageSelectionOptions& options);

// Greedy tour from `from`: repeatedly the candidate with the largest (new gain) / (flight time
// from the previous pick + cost_offset_s), until max_views are picked or no candidate adds
// min_gain_voxels. Ties go to the lower index. Empty when even the best candidate is below
// min_gain_voxels.
CoverageSelection SelectCoverageViews(std::span<const CoverageView> candidates, int frontier_size,
                                      const CoverageView& from, const CoverageSelectionOptions& options);

// A short flight order of all `views` from `from` (an open path: no return): nearest neighbour
// by CoverageFlightTime_s, then 2-opt until no reversal shortens it. Indices into `views`;
// deterministic. O(n^2) memory and O(n^2) per 2-opt pass: meant for tens to a few hundred views.
std::vector<int> OrderCoverageViews(std::span<const CoverageView> views, const CoverageView& from,
                                    const CoverageSelectionOptions& options);

// The estimated flight time of `views` in `order` from `from` (sum of CoverageFlightTime_s).
double CoverageTourTime_s(std::span<const CoverageView> views, std::span<const int> order, const CoverageView& from,
                          const CoverageSelectionOptions& options);

// The tour as paths to append back to back, from `from` (at rest on the polar cylinder):
// cylinder legs on the polar cylinder, ring legs on the ring reached by climbing on the
// cylinder to ring_z_m and moving radially in at that height, and radially out again before
// the next cylinder leg and at the end, so every tour ends on the polar cylinder.
struct CoverageTourFlight {
  std::vector<Trajectory::Path> paths;
  std::vector<double> arrival_s;  // per view, from the start of the first path
};
CoverageTourFlight BuildCoverageTour(const geometry::PoseSetpoint& from, std::span<const CoverageView> views,
                                     const CoverageSelectionOptions& options, const MotionLimits& ring_limits);

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_COVERAGE_VIEWS_H_
