#include "sim/known_model/known_model_plan.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "absl/strings/str_cat.h"
#include "sim/geometry/angles.h"
#include "sim/planner/coverage_views.h"
#include "sim/planner/planner_spec.h"
#include "sim/planner/takeoff_return.h"

namespace uavrecon::known_model {
namespace {

// Samples this close below the top count as the top's rim (two occupancy voxels, as the
// observed top of COVERAGE_NBV is measured over voxel layers).
constexpr double kTopBand_m = 0.2;

struct ObjectTop {
  double z_m = 0.0;
  double rim_radius_m = 0.0;
};

ObjectTop TopOf(std::span<const Eigen::Vector3f> samples_m) {
  ObjectTop top;
  top.z_m = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3f& p : samples_m) top.z_m = std::max<double>(top.z_m, p.z());
  for (const Eigen::Vector3f& p : samples_m) {
    if (p.z() >= top.z_m - kTopBand_m) top.rim_radius_m = std::max<double>(top.rim_radius_m, p.head<2>().norm());
  }
  return top;
}

// Where the candidates go around an object of `footprint_radius_m` with `top`.
planner::CoverageCandidateOptions CandidatesAround(const uavrecon::v1::PlannerSpec& planner, double footprint_radius_m,
                                                   const ObjectTop& top) {
  const uavrecon::v1::CoverageSpec& coverage = planner.coverage();
  planner::CoverageCandidateOptions options;
  options.polar_radius_m = footprint_radius_m + coverage.standoff_m();
  options.bearing_step_rad = geometry::DegToRad(coverage.bearing_step_deg());
  options.min_z_m = planner.initial_height_m();
  options.max_z_m = std::max(std::min(top.z_m, planner.crop_box().max_z_m()) + std::max(planner.nbv_z_offset_m(), 0.0),
                             options.min_z_m);
  options.height_step_m = coverage.height_step_m();
  options.pitches_rad.clear();
  for (const double pitch_deg : coverage.pitches_deg()) options.pitches_rad.push_back(geometry::DegToRad(pitch_deg));
  const double ring_radius_m = top.rim_radius_m + coverage.ring_offset_m();
  if (coverage.views_from_above() && ring_radius_m < options.polar_radius_m) {
    options.ring_radius_m = ring_radius_m;
    options.ring_z_m = top.z_m + coverage.above_top_m();
    options.ring_pitch_rad = geometry::DegToRad(coverage.ring_pitch_deg());
  }
  return options;
}

// The end of the take-off (takeoff_return.h): on the polar cylinder at the start's bearing.
planner::CoverageView TakeOffEnd(const uavrecon::v1::PlannerSpec& planner, double polar_radius_m,
                                 const Eigen::Vector3d& start_position_m, double start_yaw_rad) {
  const double bearing = planner::BearingAbout(start_position_m, start_yaw_rad + std::numbers::pi);
  planner::CoverageView from;
  from.view.position_m = Eigen::Vector3d(polar_radius_m * std::cos(bearing), polar_radius_m * std::sin(bearing),
                                         std::max(start_position_m.z(), planner.initial_height_m()));
  from.view.yaw_rad = geometry::YawFacingAxis(from.view.position_m);
  from.view.pitch_rad = geometry::DegToRad(planner.helix_pitch_deg());
  return from;
}


// Every candidate of `placement`, each with the samples it sees (CoverageView.visible); fills
// `plan`'s candidates, samples, stride and coverable. Stops early (the rest unscored) once
// `cancelled` returns true.
std::vector<planner::CoverageView> SeenSamples(const uavrecon::v1::MissionSpec& spec, const world::Scene& scene,
                                               std::span<const Eigen::Vector3f> samples_m,
                                               std::span<const Eigen::Vector3f> normals,
                                               const planner::PlannerCamera& camera,
                                               const planner::CoverageCandidateOptions& placement,
                                               const std::function<bool()>& cancelled, KnownModelPlan* plan);

// The tour of `order` (candidate indices), each view with the samples it adds to those before it
// in flight order and their centroid.
void FillTour(std::span<const planner::CoverageView> candidates, std::span<const int> order,
              const planner::CoverageCandidateOptions& placement, int samples,
              std::span<const Eigen::Vector3f> samples_m, int stride, planner::KnownModelTour* tour);

}  // namespace

SampleVisibilityOptions VisibilityOptionsOf(const uavrecon::v1::MissionSpec& spec) {
  SampleVisibilityOptions options;
  options.min_depth_m = spec.dense().min_depth_m();
  options.max_depth_m = spec.dense().max_depth_m();
  options.max_distance_m = spec.planner().coverage().max_view_distance_m();
  options.max_slant_along_rows_rad = geometry::DegToRad(spec.planner().coverage().max_incidence_deg());
  options.max_slant_across_rows_rad = geometry::DegToRad(spec.planner().known_model().max_slant_across_rows_deg());
  const double half_block_px = 0.5 * spec.dense().block_size_px();
  options.left_band_px = spec.dense().num_disparities() + half_block_px;
  options.border_px = half_block_px;
  return options;
}

namespace {

// Marks the samples `view` sees in `seen`; returns how many were not seen before.
int MarkSeen(const planner::CoverageView& view, std::vector<char>& seen) {
  int added = 0;
  for (const int item : view.visible) {
    added += seen[item] ? 0 : 1;
    seen[item] = 1;
  }
  return added;
}

}  // namespace

SetCover GreedySetCover(std::span<const planner::CoverageView> candidates, int samples, int target_items,
                        int min_gain, int max_picks, std::span<const int> already_picked) {
  SetCover cover;
  std::vector<char> seen(samples, 0);
  std::vector<char> picked(candidates.size(), 0);
  int covered = 0;
  for (const int c : already_picked) {
    picked[c] = 1;
    covered += MarkSeen(candidates[c], seen);
  }
  while (covered < target_items && static_cast<int>(cover.picked.size()) < max_picks) {
    int best = -1;
    int best_gain = 0;
    for (size_t i = 0; i < candidates.size(); ++i) {
      const std::vector<int>& visible = candidates[i].visible;
      if (picked[i] || static_cast<int>(visible.size()) <= best_gain) continue;  // cannot beat the best
      int gain = 0;
      for (const int item : visible) gain += seen[item] ? 0 : 1;
      if (gain > best_gain) {
        best = static_cast<int>(i);
        best_gain = gain;
      }
    }
    if (best < 0 || best_gain < min_gain) break;
    picked[best] = 1;
    covered += MarkSeen(candidates[best], seen);
    cover.picked.push_back(best);
    cover.new_gain.push_back(best_gain);
    cover.covered_after.push_back(covered);
  }
  return cover;
}

namespace {

// The shortest prefix of `picks` (candidate indices) whose views together see `share` of the
// samples (all of them when they never do), and whether it does.
struct Prefix {
  std::vector<int> picks;
  bool reaches_share = false;
};
Prefix PrefixReaching(std::span<const planner::CoverageView> candidates, std::span<const int> picks, int samples,
                      double share) {
  std::vector<char> seen(samples, 0);
  int covered = 0;
  Prefix prefix;
  for (const int c : picks) {
    if (covered >= share * samples) break;
    prefix.picks.push_back(c);
    covered += MarkSeen(candidates[c], seen);
  }
  prefix.reaches_share = covered >= share * samples;
  return prefix;
}

// `picks` (candidate indices) in a short open flight order from `from` (OrderCoverageViews).
std::vector<int> ShortTour(std::span<const planner::CoverageView> candidates, std::span<const int> picks,
                           const planner::CoverageView& from, const planner::CoverageSelectionOptions& legs) {
  std::vector<planner::CoverageView> views;
  for (const int c : picks) views.push_back(candidates[c]);
  std::vector<int> tour;
  for (const int k : planner::OrderCoverageViews(views, from, legs)) tour.push_back(picks[k]);
  return tour;
}

// The prefix of `picks` reaching `share`, as a first tour of `rule` in a short order.
FirstTour ShortFirstTour(FirstTour::Rule rule, std::span<const planner::CoverageView> candidates,
                         std::span<const int> picks, int samples, double share, const planner::CoverageView& from,
                         const planner::CoverageSelectionOptions& legs, bool* reaches_share) {
  const Prefix prefix = PrefixReaching(candidates, picks, samples, share);
  FirstTour tour;
  tour.rule = rule;
  tour.views = ShortTour(candidates, prefix.picks, from, legs);
  tour.time_s = planner::CoverageTourTime_s(candidates, tour.views, from, legs);
  *reaches_share = prefix.reaches_share;
  return tour;
}

}  // namespace

FirstTour PlanFirstTour(std::span<const planner::CoverageView> candidates, std::span<const int> cover_picks,
                        int samples, double share, const planner::CoverageView& from,
                        const planner::CoverageSelectionOptions& gain_over_time) {
  // (a) The set cover's prefix: the fewest views. (b) Greedy new gain over (flight time + cost
  // offset) from the take-off, as COVERAGE_NBV picks (Bircher et al. 2016's ratio): more views,
  // nearer each other. Each in a short order.
  bool cover_reaches = false;
  bool rate_reaches = false;
  FirstTour cover = ShortFirstTour(FirstTour::kSetCover, candidates, cover_picks, samples, share, from,
                                   gain_over_time, &cover_reaches);
  FirstTour rate = ShortFirstTour(FirstTour::kGainOverTime, candidates,
                                  planner::SelectCoverageViews(candidates, samples, from, gain_over_time).order,
                                  samples, share, from, gain_over_time, &rate_reaches);
  if (rate_reaches && (!cover_reaches || rate.time_s < cover.time_s)) return rate;
  return cover;
}

absl::StatusOr<KnownModelPlan> PlanKnownModelCoverage(const uavrecon::v1::MissionSpec& spec, const world::Scene& scene,
                                                      std::span<const Eigen::Vector3f> samples_m,
                                                      std::span<const Eigen::Vector3f> normals,
                                                      const planner::PlannerCamera& camera,
                                                      const Eigen::Vector3d& start_position_m, double start_yaw_rad,
                                                      const std::function<bool()>& cancelled) {
  const uavrecon::v1::PlannerSpec& planner = spec.planner();
  if (planner.strategy() != uavrecon::v1::KNOWN_MODEL_COVERAGE) {
    return absl::InvalidArgumentError(absl::StrCat("the known-model plan is KNOWN_MODEL_COVERAGE's, got planner.strategy ",
                                                   uavrecon::v1::PlannerStrategy_Name(planner.strategy())));
  }
  if (samples_m.size() != normals.size()) {
    return absl::InvalidArgumentError(absl::StrCat("known-model plan: ", samples_m.size(), " samples but ",
                                                   normals.size(), " normals"));
  }
  if (samples_m.empty()) {
    return absl::InvalidArgumentError("known-model plan: no ground-truth sample lies inside planner.crop_box");
  }
  if (camera.model.width_px <= 0) return absl::InvalidArgumentError("known-model plan needs the camera model");
  const planner::CoverageCandidateOptions placement =
      CandidatesAround(planner, scene.object_footprint_radius_m(), TopOf(samples_m));
  KnownModelPlan plan;
  std::vector<planner::CoverageView> candidates =
      SeenSamples(spec, scene, samples_m, normals, camera, placement, cancelled, &plan);
  if (cancelled && cancelled()) return absl::CancelledError("the known-model plan was cancelled while ray casting");
  const uavrecon::v1::KnownModelSpec& known = planner.known_model();
  const int target = static_cast<int>(std::ceil(known.target_coverage() * plan.samples - 1e-9));
  const SetCover cover = GreedySetCover(candidates, plan.samples, target, known.min_gain_samples(), known.max_views());
  if (cover.picked.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "known-model plan: no candidate view sees planner.known_model.min_gain_samples (",
        known.min_gain_samples(), ") of the ", plan.samples, " ground-truth samples; check planner.coverage's geometry"));
  }
  for (size_t k = 0; k < cover.picked.size(); ++k) {
    const double share = static_cast<double>(cover.covered_after[k]) / plan.samples;
    const int views = static_cast<int>(k) + 1;
    if (plan.views_to_90 < 0 && share >= 0.90) plan.views_to_90 = views;
    if (plan.views_to_95 < 0 && share >= 0.95) plan.views_to_95 = views;
    if (plan.views_to_99 < 0 && share >= 0.99) plan.views_to_99 = views;
  }
  planner::CoverageSelectionOptions legs;
  legs.polar_radius_m = placement.polar_radius_m;
  legs.ring_radius_m = placement.ring_radius_m;
  legs.ring_z_m = placement.ring_z_m;
  legs.limits = planner::LimitsForRadius(planner, placement.polar_radius_m);
  legs.max_views = known.max_views();
  legs.min_gain_voxels = known.min_gain_samples();
  legs.cost_offset_s = planner.coverage().cost_offset_s();
  const planner::CoverageView from = TakeOffEnd(planner, placement.polar_radius_m, start_position_m, start_yaw_rad);
  // Two short tours: to first_tour_coverage, then the set cover of the rest from there.
  const FirstTour first = PlanFirstTour(candidates, cover.picked, plan.samples, known.first_tour_coverage(), from, legs);
  const SetCover rest = GreedySetCover(candidates, plan.samples, target, known.min_gain_samples(),
                                       known.max_views() - static_cast<int>(first.views.size()), first.views);
  std::vector<int> order = first.views;
  const planner::CoverageView& first_end = first.views.empty() ? from : candidates[first.views.back()];
  for (const int c : ShortTour(candidates, rest.picked, first_end, legs)) order.push_back(c);
  plan.first_tour_views = static_cast<int>(first.views.size());
  plan.first_tour_rule = first.rule;
  plan.first_tour_time_s = first.time_s;
  plan.estimated_tour_time_s = planner::CoverageTourTime_s(candidates, order, from, legs);
  FillTour(candidates, order, placement, plan.samples, samples_m, plan.sample_stride, &plan.tour);
  return plan;
}

namespace {

std::vector<planner::CoverageView> SeenSamples(const uavrecon::v1::MissionSpec& spec, const world::Scene& scene,
                                               std::span<const Eigen::Vector3f> samples_m,
                                               std::span<const Eigen::Vector3f> normals,
                                               const planner::PlannerCamera& camera,
                                               const planner::CoverageCandidateOptions& placement,
                                               const std::function<bool()>& cancelled, KnownModelPlan* plan) {
  std::vector<planner::CoverageView> candidates = planner::CandidateViewPoses(placement);
  plan->candidates = static_cast<int>(candidates.size());
  plan->sample_stride = std::max(1, static_cast<int>(std::ceil(static_cast<double>(candidates.size()) *
                                                              samples_m.size() / kMaxVisibilityTests)));
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> point_normals;
  for (size_t i = 0; i < samples_m.size(); i += plan->sample_stride) {
    points.push_back(samples_m[i]);
    point_normals.push_back(normals[i]);
  }
  plan->samples = static_cast<int>(points.size());
  const SampleVisibilityOptions visibility = VisibilityOptionsOf(spec);
  std::vector<char> coverable(points.size(), 0);
  for (planner::CoverageView& candidate : candidates) {
    if (cancelled && cancelled()) break;  // the caller returns CANCELLED
    candidate.visible = VisibleSamples(scene, points, point_normals, camera.model,
                                       planner::CameraPoseOfView(candidate.view, camera), visibility);
    for (const int i : candidate.visible) coverable[i] = 1;
  }
  plan->coverable = static_cast<int>(std::count(coverable.begin(), coverable.end(), 1));
  return candidates;
}

void FillTour(std::span<const planner::CoverageView> candidates, std::span<const int> order,
              const planner::CoverageCandidateOptions& placement, int samples,
              std::span<const Eigen::Vector3f> samples_m, int stride, planner::KnownModelTour* tour) {
  tour->polar_radius_m = placement.polar_radius_m;
  tour->ring_radius_m = placement.ring_radius_m;
  tour->ring_z_m = placement.ring_z_m;
  std::vector<char> seen(samples, 0);
  int covered = 0;
  for (const int c : order) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int added = 0;
    for (const int i : candidates[c].visible) {
      if (seen[i]) continue;
      seen[i] = 1;
      sum += samples_m[static_cast<size_t>(i) * stride].cast<double>();
      ++added;
    }
    covered += added;
    tour->views.push_back(candidates[c]);
    tour->views.back().visible.clear();  // the flight needs only the pose; the samples stay here
    tour->new_samples.push_back(added);
    tour->new_sample_centroids_m.push_back(sum / std::max(added, 1));
  }
  tour->planned_coverage = static_cast<double>(covered) / samples;
}

}  // namespace

}  // namespace uavrecon::known_model
