// The report of `uavrecon experiment thesis`: per-strategy mean ± std over seeds in the shape
// of the thesis's Tables 5.2, 5.4 and 5.10 (time, points, ICP fitness against the helix cloud)
// plus the ground-truth columns, and an SVG plot of map points and recall against sim time
// (as Figures 5.15 and 5.16).
#ifndef UAVRECON_CLIENT_EXPERIMENT_REPORT_H_
#define UAVRECON_CLIENT_EXPERIMENT_REPORT_H_

#include <string>
#include <vector>

#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::client {

// One mission of the experiment.
struct ExperimentRun {
  std::string strategy;  // row label, e.g. "helix (Table 5.1)"
  uint64_t seed = 0;
  uavrecon::v1::Mission::State state = uavrecon::v1::Mission::STATE_UNSPECIFIED;
  uavrecon::v1::MissionSummary summary;
  std::vector<uavrecon::v1::MetricsSample> metrics;
  double icp_fitness_vs_helix = -1;  // negative: not computed (the helix itself)
};

struct MeanStd {
  double mean = 0;
  double std = 0;  // sample standard deviation (n - 1); 0 for one value
  int count = 0;
};
// Over the values that are not negative (negative marks "never reached" / "not computed").
MeanStd MeanStdOfNonNegative(const std::vector<double>& values);

// "12.3 ± 0.4" with `decimals`; "-" when no value; a trailing "(k/n)" when only k of n runs
// had a value (e.g. reached 95% recall).
std::string FormatMeanStd(const MeanStd& value, int decimals, int runs);

// Sim time of the first metrics sample with at least `recall`; -1 when none has.
double TimeToRecall_s(const std::vector<uavrecon::v1::MetricsSample>& metrics, double recall);
// The same on the dense model's scores in `run.metrics`; negative without a dense model (off,
// or discarded after SLAM_LOST) or when never reached.
double TimeToDenseRecall_s(const ExperimentRun& run, double recall);

// The path length flown when the dense model first reached `recall` (issue 24); negative as
// TimeToDenseRecall_s is.
double PathToDenseRecall_m(const ExperimentRun& run, double recall);

// The Markdown table, one row per strategy in first-appearance order.
std::string ExperimentTableMarkdown(const std::vector<ExperimentRun>& runs);

// Issue 24: when `runs` hold the known-model baseline's (MissionSummary.planner_knew_object),
// one row per strategy (the baseline's own included, all 1) of its times to 90/95/99% dense
// recall, its paths to 95/99% and its whole path, each divided by the baseline's of the same seed: mean ± std over the
// seeds both flew, "(k/n)" when only k of them reached the level. Empty without a baseline run.
std::string KnownModelRatioMarkdown(const std::vector<ExperimentRun>& runs);

// An SVG of two panels (map points, recall) against sim time, one colour per strategy, one
// line per run.
std::string ExperimentPlotSvg(const std::vector<ExperimentRun>& runs);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_EXPERIMENT_REPORT_H_
