// The report of a sweep (`uavrecon sweep report`): per point, mean ± std over its trials of the
// time, map points, recall, precision, F-score, time to 95% recall, ICP fitness against the
// sweep's icp_reference point (same trial) and ATE; a CSV with one row per mission; the points
// and recall plot of experiment_report.h with one colour per point. Pure functions of the runs,
// so a sweep run through a server and the same sweep run on Slurm and imported report the same.
#ifndef UAVRECON_CLIENT_SWEEP_REPORT_H_
#define UAVRECON_CLIENT_SWEEP_REPORT_H_

#include <string>
#include <vector>

#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::client {

struct SweepRun {
  int index = 0;  // the sweep index (label sweep_index)
  std::string point;
  int trial = 0;
  uavrecon::v1::Mission::State state = uavrecon::v1::Mission::STATE_UNSPECIFIED;
  uavrecon::v1::MissionSummary summary;
  std::vector<uavrecon::v1::MetricsSample> metrics;  // for the plot; may be empty
  double icp_fitness = -1;                            // negative: not computed
};

// One row per point in sweep-index order: "| point | ended/runs | time [s] | points | ...".
std::string SweepTableMarkdown(const std::vector<SweepRun>& runs);

// One row per mission, in index order.
std::string SweepRunsCsv(const std::vector<SweepRun>& runs);

// The per-point figures as JSON: {"points": [{"point": ..., "runs": n, "succeeded": k,
// "time_s": {"mean", "std", "count"}, ...}]}. Only figures that depend on the missions'
// results, not on where or when they ran (no wall times, ids or timestamps).
std::string SweepReportJson(const std::vector<SweepRun>& runs);

std::string SweepPlotSvg(const std::vector<SweepRun>& runs);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_SWEEP_REPORT_H_
