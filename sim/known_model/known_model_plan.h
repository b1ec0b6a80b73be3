// KNOWN_MODEL_COVERAGE's plan (issue 24, docs/planner.md "Known-model baseline"): the views a
// planner that is given the true mesh would fly, planned before take-off. The one place a
// planner sees ground truth; the mission labels its results (MissionSummary.planner_knew_object).
//
//  1. Candidates as COVERAGE_NBV places them (coverage_views.h, CandidateViewPoses), around the
//     true object: the polar cylinder at the object's footprint radius plus coverage.standoff_m
//     (every bearing_step_deg, every height_step_m from initial_height_m to the top plus
//     nbv_z_offset_m, each of coverage.pitches_deg), and the ring above_top_m above the top,
//     ring_offset_m outside the top's rim, pitched ring_pitch_deg down.
//  2. Each candidate sees the ground-truth samples sample_visibility.h allows.
//  3. Greedy set cover (Chvatal 1979: the view adding the most unseen samples; within a factor
//     H(n) of the fewest views), until known_model.target_coverage of the samples is seen, no
//     view adds min_gain_samples, or max_views are picked.
//  4. Two short open tours, each in nearest-neighbour-then-2-opt order on the flight-time
//     estimate (OrderCoverageViews): first, views that reach known_model.first_tour_coverage
//     from the end of the take-off (the cover's prefix, or views picked by gain over flight
//     time, whichever is estimated shorter: PlanFirstTour); then the set cover of the rest up
//     to target_coverage, from where the first ended.
#ifndef UAVRECON_SIM_KNOWN_MODEL_KNOWN_MODEL_PLAN_H_
#define UAVRECON_SIM_KNOWN_MODEL_KNOWN_MODEL_PLAN_H_

#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "sim/known_model/sample_visibility.h"
#include "sim/planner/known_model_planner.h"
#include "sim/planner/planner.h"
#include "sim/world/scene.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::known_model {

// The most (candidate, sample) pairs one plan tests; beyond it every k-th sample is used, so no
// spec can stall a worker (the reference cylinder tests 738 x 12,500 = 9.2e6).
inline constexpr double kMaxVisibilityTests = 5e7;

// The first of the baseline's two tours: views (candidate indices, flight order) that see
// `share` of the samples, flown from `from`.
struct FirstTour {
  enum Rule { kSetCover, kGainOverTime };
  Rule rule = kSetCover;
  std::vector<int> views;
  double time_s = 0.0;  // its flight-time estimate (CoverageTourTime_s)
};

struct KnownModelPlan {
  planner::KnownModelTour tour;  // what KnownModelPlanner flies
  int samples = 0;               // ground-truth samples the cover is of (after any stride)
  int sample_stride = 1;         // every sample_stride-th of those given
  int candidates = 0;
  int coverable = 0;             // samples some candidate sees
  // Views of the greedy cover (in picking order) needed to see 90/95/99% of the samples; -1
  // when the picked views never reach that share.
  int views_to_90 = -1;
  int views_to_95 = -1;
  int views_to_99 = -1;
  int first_tour_views = 0;            // views of the first tour (to first_tour_coverage)
  FirstTour::Rule first_tour_rule = FirstTour::kSetCover;
  double first_tour_time_s = 0.0;      // its flight-time estimate
  double estimated_tour_time_s = 0.0;  // the sum of the flight-time estimates of the tour
};

// Plans the baseline's tour for `spec` around `scene`'s object. `samples_m` and `normals` are
// the ground-truth samples the mission is scored on, inside the evaluation crop box; the
// start pose is the vehicle's. INVALID_ARGUMENT when the strategy is not KNOWN_MODEL_COVERAGE,
// there are no samples, or no candidate sees min_gain_samples (naming the cause). `cancelled`,
// when given, is polled before each candidate's ray casting (the costly part, seconds near
// kMaxVisibilityTests): once it returns true the plan stops with CANCELLED.
absl::StatusOr<KnownModelPlan> PlanKnownModelCoverage(const uavrecon::v1::MissionSpec& spec, const world::Scene& scene,
                                                      std::span<const Eigen::Vector3f> samples_m,
                                                      std::span<const Eigen::Vector3f> normals,
                                                      const planner::PlannerCamera& camera,
                                                      const Eigen::Vector3d& start_position_m, double start_yaw_rad,
                                                      const std::function<bool()>& cancelled = nullptr);

// The visibility rules of `spec` (dense depth range and StereoBM's bands, coverage's distance
// and incidence).
SampleVisibilityOptions VisibilityOptionsOf(const uavrecon::v1::MissionSpec& spec);

struct SetCover {
  std::vector<int> picked;         // candidate indices, in picking order
  std::vector<int> new_gain;       // samples each added
  std::vector<int> covered_after;  // samples seen after each pick (counting already_picked's)
};

// Greedy set cover of `samples` items by `candidates` (each's `visible`: the items it sees,
// indices below `samples`): after the candidates `already_picked` (not picked again, their
// items seen), repeatedly the candidate adding the most unseen items (ties to the lower index)
// until `target_items` are seen, no candidate adds min_gain, or max_picks more are picked.
SetCover GreedySetCover(std::span<const planner::CoverageView> candidates, int samples, int target_items,
                        int min_gain, int max_picks, std::span<const int> already_picked = {});

// Of two ways to reach `share`, the one with the shorter estimated flight (ties to the first):
// (a) the prefix of the set cover `cover_picks` that reaches it; (b) the prefix of greedy new
// gain over (flight time + cost_offset_s) from `from` (SelectCoverageViews with `legs`' limits,
// max_views, min_gain_voxels and cost_offset_s) that reaches it. Each in a short order
// (OrderCoverageViews). `candidates`' `visible` hold the sample indices each sees.
FirstTour PlanFirstTour(std::span<const planner::CoverageView> candidates, std::span<const int> cover_picks,
                        int samples, double share, const planner::CoverageView& from,
                        const planner::CoverageSelectionOptions& legs);

}  // namespace uavrecon::known_model

#endif  // UAVRECON_SIM_KNOWN_MODEL_KNOWN_MODEL_PLAN_H_
