#include "client/experiment_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace uavrecon::client {
namespace {
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

ExperimentRun MakeRun(const std::string& strategy, double time_s, int64_t points, double recall_95_s) {
  ExperimentRun run;
  run.strategy = strategy;
  run.state = v1::Mission::SUCCEEDED;
  run.summary.set_sim_time_s(time_s);
  run.summary.set_map_points(points);
  run.summary.set_time_to_recall_95_s(recall_95_s);
  for (int t = 1; t <= 3; ++t) {
    v1::MetricsSample sample;
    sample.set_sim_time_s(t);
    sample.set_map_points(points * t / 3);
    sample.set_recall(0.3 * t);
    run.metrics.push_back(sample);
  }
  return run;
}

TEST(ExperimentReportTest, MeanAndSampleStdSkipNegatives) {
  const MeanStd value = MeanStdOfNonNegative({2, 4, -1, 6});
  EXPECT_EQ(value.count, 3);
  EXPECT_DOUBLE_EQ(value.mean, 4);
  EXPECT_DOUBLE_EQ(value.std, 2);
  EXPECT_EQ(FormatMeanStd(value, 1, 4), "4.0 ± 2.0 (3/4)");
  EXPECT_EQ(FormatMeanStd(MeanStdOfNonNegative({-1}), 1, 1), "-");
  EXPECT_EQ(MeanStdOfNonNegative({5}).std, 0);
}

TEST(ExperimentReportTest, TableHasOneRowPerStrategyInOrder) {
  std::vector<ExperimentRun> runs = {MakeRun("helix", 300, 1000, -1), MakeRun("nbv", 200, 1200, 150),
                                     MakeRun("helix", 310, 1100, -1), MakeRun("nbv", 220, 1300, -1)};
  runs[3].state = v1::Mission::FAILED;
  const std::string table = ExperimentTableMarkdown(runs);
  EXPECT_THAT(table, HasSubstr("| helix | 2 | 305 ± 7 | 1050 ± 71 | - |"));
  EXPECT_THAT(table, HasSubstr("| nbv | 2 (1 failed) | 210 ± 14 |"));
  EXPECT_THAT(table, HasSubstr("150 ± 0 (1/2)"));
  EXPECT_LT(table.find("| helix"), table.find("| nbv"));
  EXPECT_THAT(table, HasSubstr("| time to 85% recall [s] |"));
}

TEST(ExperimentReportTest, DenseColumnsAverageOnlyTheRunsWithADenseModel) {
  std::vector<ExperimentRun> runs = {MakeRun("helix", 300, 1000, -1), MakeRun("helix", 310, 1100, -1)};
  runs[0].summary.set_dense_keyframes(500);
  runs[0].summary.set_dense_recall(0.998);
  runs[0].summary.set_dense_precision(0.991);
  const std::string table = ExperimentTableMarkdown(runs);
  EXPECT_THAT(table, HasSubstr("| dense recall@τ | dense precision@τ |"));
  // The run without one (dense off, or discarded after SLAM_LOST) is not averaged as 0.
  EXPECT_THAT(table, HasSubstr("| 0.998 ± 0.000 (1/2) | 0.991 ± 0.000 (1/2) |"));
}

TEST(ExperimentReportTest, TimeToRecallIsTheFirstSampleAtTheLevel) {
  const ExperimentRun run = MakeRun("helix", 3, 100, -1);  // recall 0.3, 0.6, 0.9 at 1, 2, 3 s
  EXPECT_EQ(TimeToRecall_s(run.metrics, 0.6), 2);
  EXPECT_EQ(TimeToRecall_s(run.metrics, 0.85), 3);
  EXPECT_EQ(TimeToRecall_s(run.metrics, 0.95), -1);
  EXPECT_EQ(TimeToRecall_s({}, 0.1), -1);
}

TEST(ExperimentReportTest, TimeToDenseRecallReadsTheDenseScoresOfRunsWithADenseModel) {
  ExperimentRun run = MakeRun("coverage", 3, 100, -1);
  for (int i = 0; i < 3; ++i) run.metrics[i].set_dense_recall(0.5 + 0.24 * i);  // 0.50, 0.74, 0.98
  EXPECT_EQ(TimeToDenseRecall_s(run, 0.90), -1);  // no dense model in the summary
  run.summary.set_dense_keyframes(40);
  EXPECT_EQ(TimeToDenseRecall_s(run, 0.70), 2);
  EXPECT_EQ(TimeToDenseRecall_s(run, 0.95), 3);
  EXPECT_EQ(TimeToDenseRecall_s(run, 0.99), -1);
  EXPECT_THAT(ExperimentTableMarkdown({run}), HasSubstr("| time to 90% dense recall [s] | time to 95% dense recall [s] |"));
}

TEST(ExperimentReportTest, PlotHasTwoPanelsWithALinePerRun) {
  const std::string svg = ExperimentPlotSvg({MakeRun("helix", 3, 100, -1), MakeRun("nbv", 3, 200, -1)});
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_THAT(svg, HasSubstr("map points against sim time"));
  EXPECT_THAT(svg, HasSubstr("recall@τ against sim time"));
  size_t lines = 0;
  for (size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++lines;
  EXPECT_EQ(lines, 4u);  // 2 runs x 2 panels
}

// Issue 24: each strategy's times and path divided by the known-model baseline's of the same seed.
TEST(ExperimentReportTest, RatiosToTheKnownModelBaselineArePerSeed) {
  auto dense_run = [](const std::string& strategy, uint64_t seed, std::vector<double> dense_recall, double path_m) {
    ExperimentRun run = MakeRun(strategy, 3, 100, -1);
    run.seed = seed;
    run.summary.set_dense_keyframes(40);
    run.summary.set_path_length_m(path_m);
    for (int i = 0; i < 3; ++i) {
      run.metrics[i].set_dense_recall(dense_recall[i]);
      run.metrics[i].set_path_length_m(path_m * (i + 1) / 3.0);
    }
    return run;
  };
  EXPECT_EQ(KnownModelRatioMarkdown({dense_run("coverage", 1, {0.5, 0.96, 1.0}, 80)}), "");  // no baseline
  ExperimentRun known1 = dense_run("known", 1, {0.96, 0.99, 1.0}, 40);  // 95% at 1 s, 99% at 2 s
  ExperimentRun known2 = dense_run("known", 2, {0.5, 0.96, 0.99}, 50);  // 95% at 2 s, 99% at 3 s
  known1.summary.set_planner_knew_object(true);
  known2.summary.set_planner_knew_object(true);
  const std::string table = KnownModelRatioMarkdown({
      known1, known2,
      dense_run("coverage", 1, {0.5, 0.96, 1.0}, 80),   // 95% at 2 s: 2x; 99% at 3 s: 1.5x; path 2x
      dense_run("coverage", 2, {0.5, 0.5, 0.96}, 100),  // 95% at 3 s: 1.5x; never 99%; path 2x
  });
  EXPECT_THAT(table, HasSubstr("| known | 2 | 1.00 ± 0.00 | 1.00 ± 0.00 | 1.00 ± 0.00 | 1.00 ± 0.00 | 1.00 ± 0.00 | 1.00 ± 0.00 |"));
  // Times 2x and 1.5x at 95%, 1.5x and never at 99%; paths to 95% (80 x 2/3) / (40 x 1/3) = 4 and
  // (100 x 3/3) / (50 x 2/3) = 3, to 99% (80 x 3/3) / (40 x 2/3) = 3 and never; whole paths 2x.
  EXPECT_THAT(table, HasSubstr("| coverage | 2 | 1.75 ± 0.35 | 1.75 ± 0.35 | 1.50 ± 0.00 (1/2) | 3.50 ± 0.71 | 3.00 ± 0.00 (1/2) | 2.00 ± 0.00 |"));
}

}  // namespace
}  // namespace uavrecon::client
