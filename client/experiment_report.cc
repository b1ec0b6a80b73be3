#include "client/experiment_report.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace uavrecon::client {
namespace v1 = ::uavrecon::v1;
namespace {

std::vector<std::string> StrategiesInOrder(const std::vector<ExperimentRun>& runs) {
  std::vector<std::string> order;
  for (const ExperimentRun& run : runs) {
    if (std::find(order.begin(), order.end(), run.strategy) == order.end()) order.push_back(run.strategy);
  }
  return order;
}

// A dense score of `summary`, or -1 (not computed) when it has no dense model.
double DenseScore(const v1::MissionSummary& summary, double score) {
  return summary.dense_keyframes() > 0 ? score : -1;
}

}  // namespace

MeanStd MeanStdOfNonNegative(const std::vector<double>& values) {
  MeanStd out;
  double sum = 0;
  for (double v : values) {
    if (v < 0 || !std::isfinite(v)) continue;
    sum += v;
    ++out.count;
  }
  if (out.count == 0) return out;
  out.mean = sum / out.count;
  if (out.count > 1) {
    double squares = 0;
    for (double v : values) {
      if (v >= 0 && std::isfinite(v)) squares += (v - out.mean) * (v - out.mean);
    }
    out.std = std::sqrt(squares / (out.count - 1));
  }
  return out;
}

std::string FormatMeanStd(const MeanStd& value, int decimals, int runs) {
  if (value.count == 0) return "-";
  std::string text = absl::StrFormat("%.*f ± %.*f", decimals, value.mean, decimals, value.std);
  if (value.count < runs) absl::StrAppend(&text, absl::StrFormat(" (%d/%d)", value.count, runs));
  return text;
}

double TimeToRecall_s(const std::vector<v1::MetricsSample>& metrics, double recall) {
  for (const v1::MetricsSample& sample : metrics) {
    if (sample.recall() >= recall) return sample.sim_time_s();
  }
  return -1;
}

double TimeToDenseRecall_s(const ExperimentRun& run, double recall) {
  if (run.summary.dense_keyframes() <= 0) return -1;  // no dense model, or discarded (SLAM_LOST)
  for (const v1::MetricsSample& sample : run.metrics) {
    if (sample.dense_recall() >= recall) return sample.sim_time_s();
  }
  return -1;
}

double PathToDenseRecall_m(const ExperimentRun& run, double recall) {
  if (run.summary.dense_keyframes() <= 0) return -1;
  for (const v1::MetricsSample& sample : run.metrics) {
    if (sample.dense_recall() >= recall) return sample.path_length_m();
  }
  return -1;
}

namespace {

// A Markdown table's header and rule: `lead` (two cells), then each column's header.
template <typename Columns>
std::string TableHead(const char* lead, const Columns& columns) {
  std::string head = lead;
  std::string rule = "|---|---|";
  for (const auto& column : columns) {
    absl::StrAppend(&head, " ", column.header, " |");
    absl::StrAppend(&rule, "---|");
  }
  return absl::StrCat(head, "\n", rule, "\n");
}

}  // namespace

std::string ExperimentTableMarkdown(const std::vector<ExperimentRun>& runs) {
  struct Column {
    const char* header;
    int decimals;
    double (*value)(const ExperimentRun&);
  };
  static const Column kColumns[] = {
      {"time [s]", 0, [](const ExperimentRun& r) { return r.summary.sim_time_s(); }},
      {"points", 0, [](const ExperimentRun& r) { return static_cast<double>(r.summary.map_points()); }},
      {"ICP fitness vs helix", 3, [](const ExperimentRun& r) { return r.icp_fitness_vs_helix; }},
      {"recall@τ", 3, [](const ExperimentRun& r) { return r.summary.recall(); }},
      {"precision@τ", 3, [](const ExperimentRun& r) { return r.summary.precision(); }},
      {"F", 3, [](const ExperimentRun& r) { return r.summary.f_score(); }},
      // The dense model's scores (negative, so left out, for a run without one: dense off or
      // discarded after SLAM_LOST).
      {"dense recall@τ", 3, [](const ExperimentRun& r) { return DenseScore(r.summary, r.summary.dense_recall()); }},
      {"dense precision@τ", 3, [](const ExperimentRun& r) { return DenseScore(r.summary, r.summary.dense_precision()); }},
      // A level every strategy reaches in our simulator (none reaches 95%, docs/experiments.md),
      // so "sooner to the same recall" can be compared at all.
      {"time to 85% recall [s]", 0, [](const ExperimentRun& r) { return TimeToRecall_s(r.metrics, 0.85); }},
      {"time to 90% recall [s]", 0, [](const ExperimentRun& r) { return r.summary.time_to_recall_90_s(); }},
      {"time to 95% recall [s]", 0, [](const ExperimentRun& r) { return r.summary.time_to_recall_95_s(); }},
      // Issue 19: the same on the dense model (to within dense.metrics_period_s).
      {"time to 90% dense recall [s]", 0, [](const ExperimentRun& r) { return TimeToDenseRecall_s(r, 0.90); }},
      {"time to 95% dense recall [s]", 0, [](const ExperimentRun& r) { return TimeToDenseRecall_s(r, 0.95); }},
      {"time to 99% dense recall [s]", 0, [](const ExperimentRun& r) { return TimeToDenseRecall_s(r, 0.99); }},
      // Issue 24: the path flown by then.
      {"path to 95% dense recall [m]", 0, [](const ExperimentRun& r) { return PathToDenseRecall_m(r, 0.95); }},
      {"path to 99% dense recall [m]", 0, [](const ExperimentRun& r) { return PathToDenseRecall_m(r, 0.99); }},
      {"path [m]", 0, [](const ExperimentRun& r) { return r.summary.path_length_m(); }},
      {"ATE [cm]", 1, [](const ExperimentRun& r) { return 100 * r.summary.ate_rmse_m(); }},
      {"NBVs", 0, [](const ExperimentRun& r) { return static_cast<double>(r.summary.nbv_count()); }},
  };
  std::string table = TableHead("| strategy | runs |", kColumns);
  for (const std::string& strategy : StrategiesInOrder(runs)) {
    std::vector<const ExperimentRun*> rows;
    int succeeded = 0;
    for (const ExperimentRun& run : runs) {
      if (run.strategy != strategy) continue;
      rows.push_back(&run);
      succeeded += run.state == v1::Mission::SUCCEEDED ? 1 : 0;
    }
    const int n = static_cast<int>(rows.size());
    absl::StrAppend(&table, "| ", strategy, " | ", n, succeeded < n ? absl::StrCat(" (", n - succeeded, " failed)") : "", " |");
    for (const Column& column : kColumns) {
      std::vector<double> values;
      for (const ExperimentRun* run : rows) values.push_back(column.value(*run));
      absl::StrAppend(&table, " ", FormatMeanStd(MeanStdOfNonNegative(values), column.decimals, n), " |");
    }
    absl::StrAppend(&table, "\n");
  }
  return table;
}

std::string KnownModelRatioMarkdown(const std::vector<ExperimentRun>& runs) {
  std::map<uint64_t, const ExperimentRun*> baseline;  // by seed
  for (const ExperimentRun& run : runs) {
    if (run.summary.planner_knew_object() && run.state == v1::Mission::SUCCEEDED) baseline.emplace(run.seed, &run);
  }
  if (baseline.empty()) return "";
  struct Column {
    const char* header;
    double (*value)(const ExperimentRun&);
  };
  static const Column kColumns[] = {
      {"time to 90% dense recall", [](const ExperimentRun& r) { return TimeToDenseRecall_s(r, 0.90); }},
      {"time to 95% dense recall", [](const ExperimentRun& r) { return TimeToDenseRecall_s(r, 0.95); }},
      {"time to 99% dense recall", [](const ExperimentRun& r) { return TimeToDenseRecall_s(r, 0.99); }},
      {"path to 95% dense recall", [](const ExperimentRun& r) { return PathToDenseRecall_m(r, 0.95); }},
      {"path to 99% dense recall", [](const ExperimentRun& r) { return PathToDenseRecall_m(r, 0.99); }},
      {"path", [](const ExperimentRun& r) { return r.summary.path_length_m(); }},
  };
  std::string table = TableHead("| strategy, as a multiple of the known-model baseline (same seed) | seeds |", kColumns);
  for (const std::string& strategy : StrategiesInOrder(runs)) {
    std::vector<std::vector<double>> ratios(std::size(kColumns));
    int seeds = 0;
    for (const ExperimentRun& run : runs) {
      const auto known = baseline.find(run.seed);
      if (run.strategy != strategy || known == baseline.end() || run.state != v1::Mission::SUCCEEDED) continue;
      ++seeds;
      for (size_t c = 0; c < std::size(kColumns); ++c) {
        const double value = kColumns[c].value(run);
        const double reference = kColumns[c].value(*known->second);
        // A level the run never reached is left out (and counted in "k/n").
        ratios[c].push_back(value >= 0 && reference > 0 ? value / reference : -1.0);
      }
    }
    if (seeds == 0) continue;
    absl::StrAppend(&table, "| ", strategy, " | ", seeds, " |");
    for (const std::vector<double>& column : ratios) {
      absl::StrAppend(&table, " ", FormatMeanStd(MeanStdOfNonNegative(column), 2, seeds), " |");
    }
    absl::StrAppend(&table, "\n");
  }
  return table;
}

std::string ExperimentPlotSvg(const std::vector<ExperimentRun>& runs) {
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  constexpr size_t kColourCount = std::size(kColours);
  constexpr size_t kLegendPerRow = 3;
  constexpr double kWidth = 900, kPanelHeight = 300, kLeft = 70, kRight = 20, kTop = 30, kGap = 60;
  double max_t = 1, max_points = 1;
  for (const ExperimentRun& run : runs) {
    for (const v1::MetricsSample& m : run.metrics) {
      max_t = std::max(max_t, m.sim_time_s());
      max_points = std::max(max_points, static_cast<double>(m.map_points()));
    }
  }
  const double plot_width = kWidth - kLeft - kRight;
  const std::vector<std::string> strategies = StrategiesInOrder(runs);
  const size_t legend_rows = std::max<size_t>(1, (strategies.size() + kLegendPerRow - 1) / kLegendPerRow);
  const double legend_top = kTop + 2 * kPanelHeight + kGap + 40;
  const double height = legend_top + 18 * static_cast<double>(legend_rows) + 10;
  std::string svg = absl::StrFormat(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\" "
      "font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
      kWidth, height);
  struct Panel {
    const char* title;
    double max_value;
    double (*value)(const v1::MetricsSample&);
  };
  const Panel panels[] = {
      {"map points", max_points, [](const v1::MetricsSample& m) { return static_cast<double>(m.map_points()); }},
      {"recall@τ", 1.0, [](const v1::MetricsSample& m) { return m.recall(); }},
  };
  for (int p = 0; p < 2; ++p) {
    const double top = kTop + p * (kPanelHeight + kGap);
    const Panel& panel = panels[p];
    absl::StrAppendFormat(&svg, "<text x=\"%.0f\" y=\"%.0f\" font-weight=\"bold\">%s against sim time</text>\n", kLeft,
                          top - 10, panel.title);
    absl::StrAppendFormat(&svg,
                          "<rect x=\"%.0f\" y=\"%.0f\" width=\"%.0f\" height=\"%.0f\" fill=\"none\" stroke=\"#888\"/>\n",
                          kLeft, top, plot_width, kPanelHeight);
    for (int tick = 0; tick <= 4; ++tick) {
      const double y = top + kPanelHeight * (1 - tick / 4.0);
      absl::StrAppendFormat(&svg, "<text x=\"%.0f\" y=\"%.0f\" text-anchor=\"end\">%s</text>\n", kLeft - 5, y + 4,
                            p == 0 ? absl::StrFormat("%.0f", panel.max_value * tick / 4)
                                   : absl::StrFormat("%.2f", panel.max_value * tick / 4));
      const double x = kLeft + plot_width * tick / 4.0;
      absl::StrAppendFormat(&svg, "<text x=\"%.0f\" y=\"%.0f\" text-anchor=\"middle\">%.0f s</text>\n", x,
                            top + kPanelHeight + 15, max_t * tick / 4);
    }
    for (const ExperimentRun& run : runs) {
      const size_t colour = static_cast<size_t>(
          std::find(strategies.begin(), strategies.end(), run.strategy) - strategies.begin()) % kColourCount;
      std::string points;
      for (const v1::MetricsSample& m : run.metrics) {
        absl::StrAppendFormat(&points, "%.1f,%.1f ", kLeft + plot_width * m.sim_time_s() / max_t,
                              top + kPanelHeight * (1 - panel.value(m) / panel.max_value));
      }
      absl::StrAppendFormat(&svg, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"1.2\" points=\"%s\"/>\n",
                            kColours[colour], points);
    }
  }
  for (size_t i = 0; i < strategies.size(); ++i) {
    const double x = kLeft + 10 + 280 * static_cast<double>(i % kLegendPerRow);
    const double y = legend_top + 18 * static_cast<double>(i / kLegendPerRow);
    absl::StrAppendFormat(&svg, "<rect x=\"%.0f\" y=\"%.0f\" width=\"14\" height=\"4\" fill=\"%s\"/>", x, y - 6,
                          kColours[i % kColourCount]);
    absl::StrAppendFormat(&svg, "<text x=\"%.0f\" y=\"%.0f\">%s</text>\n", x + 20, y, strategies[i]);
  }
  absl::StrAppend(&svg, "</svg>\n");
  return svg;
}

}  // namespace uavrecon::client
