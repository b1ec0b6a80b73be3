#include "sim/planner/coverage_planner.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"
#include "sim/planner/coverage_views.h"
#include "sim/planner/nbv_ordering.h"
#include "sim/planner/plan_proto.h"
#include "sim/planner/takeoff_return.h"
#include "sim/occupancy/frontier.h"
#include "sim/spec/validate.h"
#include "absl/strings/str_format.h"

namespace uavrecon::planner {
namespace {

using uavrecon::v1::FlightPhase;
using uavrecon::v1::PlannerSpec;

// NBV+ (d): points this close to the ground plane (z = 0, where the vehicle took off) are not
// used to measure the object's extent: stereo depth noise on the ground reaches them.
constexpr double kGroundBand_m = 0.25;

// The occupancy voxel of a voxel centre, as a key that does not depend on the snapshot's box.
VoxelKey OccupancyKey(const Eigen::Vector3d& centre_m, double resolution_m) {
  return {static_cast<int>(std::floor(centre_m.x() / resolution_m)), static_cast<int>(std::floor(centre_m.y() / resolution_m)),
          static_cast<int>(std::floor(centre_m.z() / resolution_m))};
}

}  // namespace

absl::StatusOr<std::unique_ptr<CoveragePlanner>> CoveragePlanner::Create(
    const PlannerSpec& spec, const Eigen::Vector3d& start_position_m, double start_yaw_rad,
    double start_time_s, const PlannerCamera& camera) {
  if (absl::Status status = spec::ValidatePlannerSpec(spec); !status.ok()) return status;
  if (!start_position_m.allFinite() || !std::isfinite(start_yaw_rad) ||
      !std::isfinite(start_time_s)) {
    return absl::InvalidArgumentError("planner start pose and time must be finite");
  }
  if (!(camera.vertical_half_fov_rad > 0.0 && camera.vertical_half_fov_rad < 1.5)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "planner camera vertical half field of view must be in (0, 1.5) rad, got %g",
        camera.vertical_half_fov_rad));
  }
  if (spec.strategy() == uavrecon::v1::COVERAGE_NBV && camera.model.width_px <= 0) {
    return absl::InvalidArgumentError("planner COVERAGE_NBV needs the camera model to score views (PlannerCamera.model)");
  }
  return std::unique_ptr<CoveragePlanner>(
      new CoveragePlanner(spec, start_position_m, start_yaw_rad, start_time_s, camera));
}

CoveragePlanner::CoveragePlanner(const PlannerSpec& spec, const Eigen::Vector3d& start_position_m,
                                 double start_yaw_rad, double start_time_s,
                                 const PlannerCamera& camera)
    : spec_(spec),
      start_position_m_(start_position_m),
      start_yaw_rad_(start_yaw_rad),
      start_time_s_(start_time_s),
      radius_m_(spec.polar_radius_m()),
      crop_radius_m_(spec.polar_radius_m() - spec.crop_box().radial_margin_m()),
      flight_top_z_m_(spec.initial_height_m() + spec.helix_height_m() +
                      std::max(spec.nbv_z_offset_m(), 0.0)),
      limits_(LimitsForRadius(spec, spec.polar_radius_m())),
      trajectory_(RestAt(start_position_m, start_yaw_rad)),
      growth_(spec.termination().points_growth_threshold(), spec.termination().growth_window_s()),
      camera_(camera) {
  // Thesis Algorithm 1, U_INIT (takeoff_return.h).
  trajectory_.Append(TakeOffPath(start_position_m, start_yaw_rad, spec.initial_height_m(), radius_m_,
                                 geometry::DegToRad(spec.helix_pitch_deg()), limits_),
                     start_time_s);
}

std::optional<uavrecon::v1::NbvPlan> CoveragePlanner::TakeNewPlan() {
  std::optional<uavrecon::v1::NbvPlan> plan = std::move(new_plan_);
  new_plan_.reset();
  return plan;
}

int CoveragePlanner::pending_nbvs() const {
  return static_cast<int>(std::count_if(tour_.begin(), tour_.end(), [this](const TourStop& stop) {
    return stop.arrival_s > last_update_s_;
  }));
}

bool CoveragePlanner::PhaseFinished(const PlannerInput& input) const {
  return TrajectoryFlown(trajectory_, input.sim_time_s, input.vehicle_position_m);
}

void CoveragePlanner::Update(const PlannerInput& input) {
  last_update_s_ = input.sim_time_s;
  growth_.Add(input.sim_time_s, static_cast<int64_t>(input.map.size()));
  switch (phase_) {
    case uavrecon::v1::TAKEOFF:
    case uavrecon::v1::HELIX_UP:
    case uavrecon::v1::HELIX_DOWN:
    case uavrecon::v1::INSPECTION:
      if (phase_ == uavrecon::v1::INSPECTION) StopTourAtTimeLimit(input.sim_time_s);
      if (phase_ == uavrecon::v1::HELIX_UP && climb_.has_value()) WatchClimb(input);
      // Algorithm 1: every flight phase ends in U_WAIT, remembering itself in S_PREV.
      if (PhaseFinished(input)) {
        if (phase_ == uavrecon::v1::INSPECTION) CompleteTour(input.sim_time_s);
        previous_phase_ = phase_;
        phase_ = uavrecon::v1::WAIT;
      }
      break;
    case uavrecon::v1::WAIT:
      LeaveWait(input);
      break;
    case uavrecon::v1::RETURN:
      if (PhaseFinished(input)) phase_ = uavrecon::v1::DONE;
      break;
    default:
      break;
  }
}

void CoveragePlanner::LeaveWait(const PlannerInput& input) {
  const double now_s = input.sim_time_s;
  const auto strategy = spec_.strategy();
  switch (previous_phase_) {
    case uavrecon::v1::TAKEOFF: {
      const double rotations = strategy == uavrecon::v1::HELIX ? spec_.baseline_helix_rotations()
                               : strategy == uavrecon::v1::DOUBLE_HELIX
                                   ? spec_.double_helix_rotations_per_leg()
                                   : spec_.initial_helix_rotations();
      // The size-free first flight climbs the same helix, its height only a bound, and
      // watches for the top (WatchClimb).
      StartHelix(now_s, rotations, spec_.helix_height_m(), uavrecon::v1::HELIX_UP);
      if (size_free()) {
        SizeFreeClimbOptions options;
        options.top_margin_m = spec_.first_flight_top_margin_m();
        options.vertical_half_fov_rad = camera_.vertical_half_fov_rad;
        options.polar_radius_m = radius_m_;
        options.min_z_m = spec_.initial_height_m();
        options.max_z_m = spec_.initial_height_m() + spec_.helix_height_m();
        options.min_points = spec_.normal_neighbours();
        climb_.emplace(options);
      }
      return;
    }
    case uavrecon::v1::HELIX_UP:
      if (strategy == uavrecon::v1::HELIX) {
        termination_reason_ = uavrecon::v1::PLANNER_DONE;
        phase_ = uavrecon::v1::DONE;
      } else if (strategy == uavrecon::v1::DOUBLE_HELIX) {
        StartHelix(now_s, spec_.double_helix_rotations_per_leg(), -spec_.helix_height_m(),
                   uavrecon::v1::HELIX_DOWN);
      } else {
        if ((plus() && spec_.nbv_plus().adapt_geometry()) || coverage()) AdaptGeometry(input);
        InspectOrTerminate(input);
      }
      return;
    case uavrecon::v1::HELIX_DOWN:
      termination_reason_ = uavrecon::v1::PLANNER_DONE;
      phase_ = uavrecon::v1::DONE;
      return;
    default:  // after INSPECTION, or still waiting for NBVs
      InspectOrTerminate(input);
      return;
  }
}

void CoveragePlanner::StartHelix(double now_s, double rotations, double height_m,
                                 FlightPhase phase) {
  const geometry::PoseSetpoint& from = trajectory_.EndSetpoint();
  trajectory_.Append(
      CylinderPath::Helix(radius_m_, BearingAbout(from.position_m, 0.0), from.position_m.z(), rotations,
                          height_m, geometry::DegToRad(spec_.helix_pitch_deg()), limits_),
      now_s);
  phase_ = phase;
}

bool CoveragePlanner::size_free() const {
  const auto strategy = spec_.strategy();
  return (strategy == uavrecon::v1::DENSITY_NBV || strategy == uavrecon::v1::DENSITY_NBV_PLUS ||
          strategy == uavrecon::v1::COVERAGE_NBV) &&
         spec_.first_flight() == uavrecon::v1::SIZE_FREE;
}

ObservedTop CoveragePlanner::MeasureTop(std::span<const MapPoint> map) const {
  return MeasureObservedTop(
      CropToPolarBox(map, {crop_radius_m_, spec_.crop_box().min_z_m(), spec_.crop_box().max_z_m()}),
      spec_.voxel_resolution_m(), spec_.nbv_plus().min_support_points(),
      std::max(spec_.crop_box().min_z_m(), kGroundBand_m));
}

void CoveragePlanner::WatchClimb(const PlannerInput& input) {
  const double now_s = input.sim_time_s;
  if (now_s >= trajectory_.end_time_s()) {
    climb_.reset();  // the bound reached first: the helix ended where the thesis's does
    return;
  }
  const std::optional<TopLoop> loop = climb_->Observe(now_s, MeasureTop(input.map),
                                                      input.vehicle_position_m.z(),
                                                      trajectory_.At(now_s).pitch_rad);
  if (!loop.has_value()) return;
  climb_.reset();
  FlyTopLoop(now_s, *loop);
}

void CoveragePlanner::FlyTopLoop(double now_s, const TopLoop& loop) {
  // A smooth stop on the helix, then on to the loop's height and pitch while still turning,
  // and once around at that height (the rest of HELIX_UP).
  trajectory_.ReplaceFrom(now_s, CylinderPath::StopFrom(radius_m_, trajectory_.At(now_s), limits_));
  const geometry::PoseSetpoint from = trajectory_.EndSetpoint();
  const double theta = BearingAbout(from.position_m, 0.0);
  const double transition_s =
      std::max({std::abs(loop.z_m - from.position_m.z()) / limits_.vertical_velocity_m_s,
                std::abs(loop.pitch_rad - from.pitch_rad) / limits_.pitch_rate_rad_s,
                limits_.blend_time_s});
  const double theta_on_loop = theta + transition_s * limits_.angular_velocity_rad_s;
  trajectory_.Append(
      CylinderPath::Through(radius_m_,
                            {{theta, from.position_m.z(), from.pitch_rad, 0.0},
                             {theta_on_loop, loop.z_m, loop.pitch_rad, 0.0},
                             {theta_on_loop + 2.0 * std::numbers::pi, loop.z_m, loop.pitch_rad, 0.0}},
                            limits_),
      now_s);
  top_loop_ = loop;
  // Views above the loop would look past the observed top (issue 18).
  flight_top_z_m_ = std::min(flight_top_z_m_, loop.z_m + std::max(spec_.nbv_z_offset_m(), 0.0));
}

void CoveragePlanner::AdaptGeometry(const PlannerInput& input) {
  // NBV+ (d): the object's extent from the cloud of the initial helix, so the user need not
  // know its size. Never closer than the observed surface's farthest point plus the standoff.
  // NBV+ (f): only supported points above the ground band count, so one mismatched stereo
  // point or ground noise cannot widen the cylinder (a seed-1 run before this rule flew its NBVs
  // 6.4 m from the axis of a 1 m cylinder). The price: a real part seen by fewer than
  // min_support_points points around it (a thin pole) does not count either.
  const CloudExtent extent = MeasureSurfaceExtent(
      CropToPolarBox(input.map,
                     {crop_radius_m_, spec_.crop_box().min_z_m(), spec_.crop_box().max_z_m()}),
      spec_.voxel_resolution_m(), spec_.nbv_plus().min_support_points(),
      std::max(spec_.crop_box().min_z_m(), kGroundBand_m));
  if (extent.points < spec_.normal_neighbours()) return;  // too little to judge
  const double standoff_m = coverage() ? spec_.coverage().standoff_m() : spec_.nbv_plus().standoff_m();
  const double new_radius_m = extent.max_radius_m + standoff_m;
  flight_top_z_m_ =
      std::max(extent.max_z_m, spec_.initial_height_m()) + std::max(spec_.nbv_z_offset_m(), 0.0);
  if (std::abs(new_radius_m - radius_m_) < 1e-3) return;
  // Radial move at the current bearing and height onto the new cylinder.
  const geometry::PoseSetpoint from = trajectory_.EndSetpoint();
  const Eigen::Vector3d to(from.position_m.x() * new_radius_m / radius_m_,
                           from.position_m.y() * new_radius_m / radius_m_, from.position_m.z());
  radius_m_ = new_radius_m;
  // Keep the crop inside the flight cylinder but never inside the observed object.
  crop_radius_m_ = radius_m_ - std::min(spec_.crop_box().radial_margin_m(), 0.5 * standoff_m);
  limits_ = LimitsForRadius(spec_, radius_m_);
  trajectory_.Append(LinePath::Through({{from.position_m, from.yaw_rad, from.pitch_rad},
                                        {to, from.yaw_rad, from.pitch_rad}},
                                       limits_),
                     input.sim_time_s);
}

NbvPipelineOptions CoveragePlanner::PipelineOptions(std::span<const MapPoint> map) const {
  NbvPipelineOptions options;
  options.crop = {crop_radius_m_, spec_.crop_box().min_z_m(), spec_.crop_box().max_z_m()};
  options.voxel_resolution_m = spec_.voxel_resolution_m();
  options.nop_threshold = spec_.nop_threshold();
  options.normal_neighbours = spec_.normal_neighbours();
  options.placement.polar_radius_m = radius_m_;
  options.placement.z_offset_m = spec_.nbv_z_offset_m();
  options.placement.pitch_rad = geometry::DegToRad(spec_.nbv_pitch_deg());
  options.placement.min_z_m = spec_.initial_height_m();
  options.placement.max_z_m = flight_top_z_m_;
  if (size_free()) {
    // Issue 18: no view whose optical axis passes above the observed top at the standoff
    // (height plus pitch), so no view looks past the object into sky and far ground.
    const ObservedTop top = MeasureTop(map);
    if (top.points >= spec_.normal_neighbours()) {
      const double standoff_m = std::max(radius_m_ - top.top_radius_m, 0.5);
      const double pitch_rad = std::max(geometry::DegToRad(spec_.nbv_pitch_deg()), 0.0);
      options.placement.max_z_m =
          std::max(std::min(options.placement.max_z_m, top.top_z_m + standoff_m * std::tan(pitch_rad)),
                   options.placement.min_z_m);
    }
  }
  if (plus()) {
    options.max_visits_per_voxel = spec_.nbv_plus().max_visits_per_voxel();
    options.cover_top = spec_.nbv_plus().cover_top();
    options.top_pitch_rad = geometry::DegToRad(spec_.nbv_plus().top_pitch_deg());
    options.min_support_points = spec_.nbv_plus().min_support_points();
    options.top_view_max_distance_m = spec_.nbv_plus().top_view_max_distance_m();
    options.surface_min_z_m = std::max(spec_.crop_box().min_z_m(), kGroundBand_m);
  }
  options.fallback_theta_rad = BearingAbout(trajectory_.EndSetpoint().position_m, 0.0);
  return options;
}

void CoveragePlanner::InspectOrTerminate(const PlannerInput& input) {
  const double now_s = input.sim_time_s;
  // Thesis 3.7, checked between tours (a tour is held until flown, 3.5). The time limit also
  // cuts a tour short (StopTourAtTimeLimit) and ends here.
  if (now_s - start_time_s_ >= spec_.termination().max_mission_time_s()) {
    StartReturn(now_s, uavrecon::v1::MAX_SIM_TIME);
    return;
  }
  if (coverage()) {  // ends by its own rule, not by the sparse map's growth
    PlanCoverageTour(input);
    return;
  }
  if (growth_.Saturated()) {
    StartReturn(now_s, uavrecon::v1::POINTS_SATURATED);
    return;
  }
  NbvPipelineResult result = PlanNextBestViews(input.map, PipelineOptions(input.map), visits_);
  if (result.nbvs.empty()) {
    if (plus() && spec_.nbv_plus().stop_when_no_nbvs()) {
      StartReturn(now_s, uavrecon::v1::NO_NBVS_LEFT);  // NBV+ (b)
    } else {
      // The thesis waits for points (U_WAIT) until saturation or the time limit; any path
      // queued by AdaptGeometry is flown as inspection.
      phase_ = now_s < trajectory_.end_time_s() ? uavrecon::v1::INSPECTION : uavrecon::v1::WAIT;
      previous_phase_ = uavrecon::v1::WAIT;
    }
    return;
  }
  StartTour(now_s, std::move(result.nbvs), result.cropped.points);
}

void CoveragePlanner::StartTour(double now_s, std::vector<NbvCandidate> nbvs,
                                int64_t cropped_points) {
  const geometry::PoseSetpoint from = trajectory_.EndSetpoint();
  const CylinderPoint here{BearingAbout(from.position_m, 0.0), from.position_m.z()};
  std::vector<int> order(nbvs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  if (plus() && spec_.nbv_plus().optimise_order()) {
    // NBV+ (c): greedy nearest on the cylinder, then 2-opt.
    std::vector<CylinderPoint> points;
    points.reserve(nbvs.size());
    for (const NbvCandidate& nbv : nbvs) {
      points.push_back({BearingAbout(nbv.view.position_m, 0.0), nbv.view.position_m.z()});
    }
    order = OrderTour(here, points, radius_m_);
  }
  // Thesis 3.5: dwell at each NBV; NBV+ (c) flies through without stopping.
  const double dwell_s = plus() ? 0.0 : spec_.dwell_time_s();
  std::vector<CylinderWaypoint> waypoints = {{here.theta_rad, here.z_m, from.pitch_rad, 0.0}};
  for (const int index : order) {
    const ViewPose& view = nbvs[index].view;
    const double theta = BearingAbout(view.position_m, 0.0);
    // Thesis Algorithm 4: the shorter way round from the previous bearing.
    const double unwrapped =
        waypoints.back().theta_rad + ShorterTurn_rad(waypoints.back().theta_rad, theta);
    waypoints.push_back({unwrapped, view.position_m.z(), view.pitch_rad, dwell_s});
  }
  CylinderPath path = CylinderPath::Through(radius_m_, waypoints, limits_);
  uavrecon::v1::NbvPlan plan;
  plan.set_round(++plan_round_);
  plan.set_map_points(cropped_points);
  tour_.clear();
  const double start_s = std::max(now_s, trajectory_.end_time_s());
  for (size_t k = 0; k < order.size(); ++k) {
    const NbvCandidate& nbv = nbvs[order[k]];
    tour_.push_back({nbv.key, start_s + path.ArrivalTime_s(static_cast<int>(k) + 1)});
    AddPlannedView(nbv.view, nbv.voxel_centroid_m, nbv.voxel_points, &plan);
  }
  trajectory_.Append(std::move(path), now_s);
  new_plan_ = std::move(plan);
  phase_ = uavrecon::v1::INSPECTION;
}

void CoveragePlanner::PlanCoverageTour(const PlannerInput& input) {
  const double now_s = input.sim_time_s;
  const uavrecon::v1::CoverageSpec& options = spec_.coverage();
  const ObservedTop top = MeasureTop(input.map);
  const double top_z_m = top.points >= spec_.normal_neighbours() ? top.top_z_m : flight_top_z_m_;
  const double ring_z_m = top_z_m + options.above_top_m();
  std::vector<occupancy::FrontierVoxel> frontier;
  std::optional<occupancy::OccupancyGrid> grid;
  if (input.occupancy != nullptr) {
    // The crop cylinder's box, up to above the ring (rays from the ring cross it).
    grid = input.occupancy->Snapshot(Eigen::Vector3d(-crop_radius_m_, -crop_radius_m_, 0.0),
                                     Eigen::Vector3d(crop_radius_m_, crop_radius_m_, ring_z_m + 1.0));
    frontier = CoverageFrontier(*grid, top_z_m);
  }
  CoverageSelectionOptions selection_options;
  selection_options.max_views = options.max_views_per_tour();
  selection_options.min_gain_voxels = options.min_gain_voxels();
  selection_options.cost_offset_s = options.cost_offset_s();
  selection_options.limits = limits_;
  selection_options.polar_radius_m = radius_m_;
  CoverageCandidateOptions candidates;
  candidates.polar_radius_m = radius_m_;
  candidates.bearing_step_rad = geometry::DegToRad(options.bearing_step_deg());
  candidates.min_z_m = spec_.initial_height_m();
  candidates.max_z_m = std::max(flight_top_z_m_, candidates.min_z_m);
  candidates.height_step_m = options.height_step_m();
  candidates.pitches_rad.clear();
  for (const double pitch_deg : options.pitches_deg()) candidates.pitches_rad.push_back(geometry::DegToRad(pitch_deg));
  const double ring_radius_m = top.top_radius_m + options.ring_offset_m();
  if (options.views_from_above() && top.points >= spec_.normal_neighbours() && ring_radius_m < radius_m_) {
    candidates.ring_radius_m = selection_options.ring_radius_m = ring_radius_m;
    candidates.ring_z_m = selection_options.ring_z_m = ring_z_m;
    candidates.ring_pitch_rad = geometry::DegToRad(options.ring_pitch_deg());
  }
  candidates.min_gain_voxels = options.min_gain_voxels();
  candidates.min_close_share = options.min_close_view_share();
  occupancy::ViewGainOptions gain;
  gain.max_range_m = options.max_view_distance_m();
  gain.max_incidence_rad = geometry::DegToRad(options.max_incidence_deg());
  std::vector<CoverageView> views;
  if (grid.has_value() && !frontier.empty()) {
    views = EvaluateCandidateViews(*grid, frontier, candidates, camera_, gain);
  }
  const geometry::PoseSetpoint from = trajectory_.EndSetpoint();
  CoverageView here;
  here.view = {from.position_m, from.yaw_rad, from.pitch_rad};
  const CoverageSelection selection =
      SelectCoverageViews(views, static_cast<int>(frontier.size()), here, selection_options);
  if (selection.order.empty()) {
    StartReturn(now_s, uavrecon::v1::COVERAGE_COMPLETE);
    return;
  }
  // One visit to the ring per tour: its views where the first of them was picked.
  std::vector<CoverageView> tour;
  std::vector<int> gains;
  bool ring_added = false;
  for (size_t k = 0; k < selection.order.size(); ++k) {
    const CoverageView& view = views[selection.order[k]];
    if (view.on_ring && ring_added) continue;
    if (view.on_ring) {
      ring_added = true;
      for (size_t m = k; m < selection.order.size(); ++m) {
        if (!views[selection.order[m]].on_ring) continue;
        tour.push_back(views[selection.order[m]]);
        gains.push_back(selection.new_gain[m]);
      }
    } else {
      tour.push_back(view);
      gains.push_back(selection.new_gain[k]);
    }
  }
  const CoverageTourFlight flight =
      BuildCoverageTour(from, tour, selection_options, LimitsForRadius(spec_, std::max(candidates.ring_radius_m, 0.1)));
  StartCoverageTour(now_s, tour, gains, flight, frontier, grid->resolution_m());
}

std::vector<occupancy::FrontierVoxel> CoveragePlanner::CoverageFrontier(const occupancy::OccupancyGrid& grid,
                                                                        double top_z_m) const {
  // Surface stops at the observed top: a frontier voxel higher up would be sky seen past it.
  const double resolution_m = grid.resolution_m();
  const occupancy::FrontierRegion region{crop_radius_m_, std::max(spec_.crop_box().min_z_m(), kGroundBand_m),
                                         std::min(spec_.crop_box().max_z_m(), top_z_m + 2.0 * resolution_m)};
  std::vector<occupancy::FrontierVoxel> frontier;
  for (occupancy::FrontierVoxel& voxel : occupancy::FindSurfaceFrontier(grid, region)) {
    const auto it = frontier_views_.find(OccupancyKey(voxel.centre_m, resolution_m));
    if (it == frontier_views_.end() || it->second < spec_.coverage().max_views_per_voxel()) frontier.push_back(voxel);
  }
  return frontier;
}

void CoveragePlanner::StartCoverageTour(double now_s, const std::vector<CoverageView>& tour,
                                        const std::vector<int>& gains, const CoverageTourFlight& flight,
                                        std::span<const occupancy::FrontierVoxel> frontier, double resolution_m) {
  const double start_s = std::max(now_s, trajectory_.end_time_s());
  uavrecon::v1::NbvPlan plan;
  plan.set_round(++plan_round_);
  plan.set_map_points(static_cast<int64_t>(frontier.size()));
  tour_.clear();
  tour_frontier_.clear();
  for (size_t k = 0; k < tour.size(); ++k) {
    tour_.push_back({VoxelKey{}, start_s + flight.arrival_s[k]});  // the key is the density NBVs'
    std::vector<VoxelKey>& keys = tour_frontier_.emplace_back();
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const int index : tour[k].visible) {
      keys.push_back(OccupancyKey(frontier[index].centre_m, resolution_m));
      centroid += frontier[index].centre_m;
    }
    AddPlannedView(tour[k].view, centroid / std::max<size_t>(1, tour[k].visible.size()), gains[k], &plan);
  }
  for (const Trajectory::Path& path : flight.paths) trajectory_.Append(path, now_s);
  new_plan_ = std::move(plan);
  phase_ = uavrecon::v1::INSPECTION;
}

void CoveragePlanner::CompleteTour(double now_s) {
  // NBV+ (a) counts visits per voxel key; the thesis's method keeps the count unused. A tour
  // cut short by the time limit counts only the NBVs reached.
  // COVERAGE_NBV's stops look at frontier voxels, not at one density voxel: they count views
  // per frontier voxel instead (their TourStop key is unused).
  for (size_t k = 0; k < tour_.size(); ++k) {
    if (tour_[k].arrival_s > now_s) continue;
    if (!coverage()) {
      ++visits_[tour_[k].key];
      continue;
    }
    for (const VoxelKey& voxel : tour_frontier_[k]) ++frontier_views_[voxel];
  }
  tour_.clear();
  tour_frontier_.clear();
}

void CoveragePlanner::StopTourAtTimeLimit(double now_s) {
  // max_mission_time_s is a hard stop of the inspection: a tour still being flown is cut by a
  // smooth stop on the cylinder (then WAIT sees the limit and returns).
  if (tour_stopped_ || now_s - start_time_s_ < spec_.termination().max_mission_time_s() ||
      now_s >= trajectory_.end_time_s()) {
    return;
  }
  const geometry::PoseSetpoint now = trajectory_.At(now_s);
  if (std::abs(now.position_m.head<2>().norm() - radius_m_) > 1e-6) return;  // radial move
  trajectory_.ReplaceFrom(now_s, CylinderPath::StopFrom(radius_m_, now, limits_));
  tour_stopped_ = true;
}

void CoveragePlanner::StartReturn(double now_s, uavrecon::v1::TerminationReason reason) {
  termination_reason_ = reason;
  phase_ = uavrecon::v1::RETURN;
  // Thesis Algorithm 1, U_REST (takeoff_return.h).
  for (Trajectory::Path& path : ReturnPaths(trajectory_.EndSetpoint(), start_position_m_, start_yaw_rad_,
                                            spec_.initial_height_m(), radius_m_, limits_)) {
    trajectory_.Append(std::move(path), now_s);
  }
}

}  // namespace uavrecon::planner
