#include "client/sweep_report.h"

#include <algorithm>
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/experiment_report.h"
#include "nlohmann/json.hpp"

namespace uavrecon::client {
namespace v1 = ::uavrecon::v1;
namespace {

struct Column {
  const char* header;
  const char* json_name;
  int decimals;
  double (*value)(const SweepRun&);
};

// Negative values are "not reached / not computed" (MeanStdOfNonNegative skips them).
const Column kColumns[] = {
    {"time [s]", "time_s", 0, [](const SweepRun& r) { return r.summary.sim_time_s(); }},
    {"points", "map_points", 0, [](const SweepRun& r) { return static_cast<double>(r.summary.map_points()); }},
    {"recall", "recall", 3, [](const SweepRun& r) { return r.summary.recall(); }},
    {"precision", "precision", 3, [](const SweepRun& r) { return r.summary.precision(); }},
    {"F", "f_score", 3, [](const SweepRun& r) { return r.summary.f_score(); }},
    // The dense model's (docs/dense.md); -1 for a run without one (dense off, or SLAM_LOST).
    {"dense recall", "dense_recall", 3,
     [](const SweepRun& r) { return r.summary.dense_keyframes() > 0 ? r.summary.dense_recall() : -1.0; }},
    {"dense precision", "dense_precision", 3,
     [](const SweepRun& r) { return r.summary.dense_keyframes() > 0 ? r.summary.dense_precision() : -1.0; }},
    {"95% recall at [s]", "time_to_recall_95_s", 0, [](const SweepRun& r) { return r.summary.time_to_recall_95_s(); }},
    {"ICP fitness", "icp_fitness", 3, [](const SweepRun& r) { return r.icp_fitness; }},
    {"ATE [m]", "ate_rmse_m", 3, [](const SweepRun& r) { return r.summary.ate_rmse_m(); }},
    {"NBVs", "nbv_count", 0, [](const SweepRun& r) { return static_cast<double>(r.summary.nbv_count()); }},
};

bool Ended(const SweepRun& run) {
  return run.state == v1::Mission::SUCCEEDED || run.state == v1::Mission::FAILED || run.state == v1::Mission::CANCELLED;
}

// Points in the order of their lowest sweep index, each with its ended runs.
std::vector<std::pair<std::string, std::vector<const SweepRun*>>> ByPoint(const std::vector<SweepRun>& runs) {
  std::vector<const SweepRun*> sorted;
  for (const SweepRun& run : runs) sorted.push_back(&run);
  std::stable_sort(sorted.begin(), sorted.end(), [](const SweepRun* a, const SweepRun* b) { return a->index < b->index; });
  std::vector<std::pair<std::string, std::vector<const SweepRun*>>> points;
  for (const SweepRun* run : sorted) {
    auto it = std::find_if(points.begin(), points.end(), [&](const auto& p) { return p.first == run->point; });
    if (it == points.end()) it = points.insert(points.end(), {run->point, {}});
    it->second.push_back(run);
  }
  return points;
}

// A column's values over the runs that ended (failed runs count: a sweep shows what failed).
std::vector<double> Values(const std::vector<const SweepRun*>& runs, const Column& column) {
  std::vector<double> values;
  for (const SweepRun* run : runs) {
    if (Ended(*run)) values.push_back(column.value(*run));
  }
  return values;
}

}  // namespace

std::string SweepTableMarkdown(const std::vector<SweepRun>& runs) {
  std::string table = "| point | ended/runs | succeeded |";
  std::string rule = "|---|---|---|";
  for (const Column& column : kColumns) {
    absl::StrAppend(&table, " ", column.header, " |");
    absl::StrAppend(&rule, "---|");
  }
  absl::StrAppend(&table, "\n", rule, "\n");
  for (const auto& [point, point_runs] : ByPoint(runs)) {
    int ended = 0, succeeded = 0;
    for (const SweepRun* run : point_runs) {
      ended += Ended(*run) ? 1 : 0;
      succeeded += run->state == v1::Mission::SUCCEEDED ? 1 : 0;
    }
    absl::StrAppendFormat(&table, "| %s | %d/%d | %d |", point, ended, point_runs.size(), succeeded);
    for (const Column& column : kColumns) {
      absl::StrAppend(&table, " ",
                      FormatMeanStd(MeanStdOfNonNegative(Values(point_runs, column)), column.decimals, ended), " |");
    }
    absl::StrAppend(&table, "\n");
  }
  return table;
}

std::string SweepRunsCsv(const std::vector<SweepRun>& runs) {
  std::string csv = "index,point,trial,state,termination";
  for (const Column& column : kColumns) absl::StrAppend(&csv, ",", column.json_name);
  absl::StrAppend(&csv, "\n");
  std::vector<const SweepRun*> sorted;
  for (const SweepRun& run : runs) sorted.push_back(&run);
  std::stable_sort(sorted.begin(), sorted.end(), [](const SweepRun* a, const SweepRun* b) { return a->index < b->index; });
  for (const SweepRun* run : sorted) {
    // Points may hold commas ("case-1,voxel_resolution_m=0.4"): quote them.
    absl::StrAppendFormat(&csv, "%d,\"%s\",%d,%s,%s", run->index, run->point, run->trial,
                          v1::Mission::State_Name(run->state), v1::TerminationReason_Name(run->summary.termination_reason()));
    for (const Column& column : kColumns) absl::StrAppendFormat(&csv, ",%.*f", column.decimals + 2, column.value(*run));
    absl::StrAppend(&csv, "\n");
  }
  return csv;
}

std::string SweepReportJson(const std::vector<SweepRun>& runs) {
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (const auto& [point, point_runs] : ByPoint(runs)) {
    nlohmann::ordered_json entry;
    entry["point"] = point;
    entry["runs"] = point_runs.size();
    int ended = 0, succeeded = 0;
    for (const SweepRun* run : point_runs) {
      ended += Ended(*run) ? 1 : 0;
      succeeded += run->state == v1::Mission::SUCCEEDED ? 1 : 0;
    }
    entry["ended"] = ended;
    entry["succeeded"] = succeeded;
    for (const Column& column : kColumns) {
      const MeanStd value = MeanStdOfNonNegative(Values(point_runs, column));
      entry[column.json_name] = {{"mean", value.mean}, {"std", value.std}, {"count", value.count}};
    }
    points.push_back(std::move(entry));
  }
  return nlohmann::ordered_json{{"points", points}}.dump(1) + "\n";
}

std::string SweepPlotSvg(const std::vector<SweepRun>& runs) {
  std::vector<ExperimentRun> lines;
  for (const auto& [point, point_runs] : ByPoint(runs)) {
    for (const SweepRun* run : point_runs) {
      ExperimentRun line;
      line.strategy = point;
      line.state = run->state;
      line.summary = run->summary;
      line.metrics = run->metrics;
      lines.push_back(std::move(line));
    }
  }
  return ExperimentPlotSvg(lines);
}

}  // namespace uavrecon::client
