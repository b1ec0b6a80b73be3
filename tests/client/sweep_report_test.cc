// The sweep report's arithmetic and layout from hand-made runs.
#include "client/sweep_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "nlohmann/json.hpp"

namespace uavrecon::client {
namespace {
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

SweepRun MakeRun(int index, const std::string& point, int trial, v1::Mission::State state, double time_s, int points,
                 double icp) {
  SweepRun run;
  run.index = index;
  run.point = point;
  run.trial = trial;
  run.state = state;
  run.summary.set_sim_time_s(time_s);
  run.summary.set_map_points(points);
  run.summary.set_recall(0.9);
  run.summary.set_time_to_recall_95_s(-1);
  run.icp_fitness = icp;
  return run;
}

TEST(SweepReportTest, MeanAndStdPerPointInIndexOrder) {
  const std::vector<SweepRun> runs = {
      MakeRun(3, "b", 1, v1::Mission::SUCCEEDED, 300, 1000, -1),
      MakeRun(0, "a", 0, v1::Mission::SUCCEEDED, 100, 2000, 0.9),
      MakeRun(2, "a", 1, v1::Mission::FAILED, 200, 4000, -1),
      MakeRun(1, "b", 0, v1::Mission::SUCCEEDED, 500, 3000, -1),
      MakeRun(4, "a", 2, v1::Mission::RUNNING, 10, 10, -1),
  };
  // One run of "a" has a dense model; the others have none (dense off), so they are left out.
  std::vector<SweepRun> with_dense = runs;
  with_dense[1].summary.set_dense_keyframes(40);
  with_dense[1].summary.set_dense_recall(0.99);
  const nlohmann::json dense_report = nlohmann::json::parse(SweepReportJson(with_dense));
  EXPECT_EQ(dense_report["points"][0]["dense_recall"]["count"], 1);
  EXPECT_DOUBLE_EQ(dense_report["points"][0]["dense_recall"]["mean"].get<double>(), 0.99);
  EXPECT_EQ(dense_report["points"][1]["dense_recall"]["count"], 0);
  const nlohmann::json report = nlohmann::json::parse(SweepReportJson(runs));
  ASSERT_EQ(report["points"].size(), 2u);
  const nlohmann::json& a = report["points"][0];
  EXPECT_EQ(a["point"], "a");
  EXPECT_EQ(a["runs"], 3);
  EXPECT_EQ(a["ended"], 2);  // the running one is not counted
  EXPECT_EQ(a["succeeded"], 1);
  EXPECT_DOUBLE_EQ(a["time_s"]["mean"].get<double>(), 150);
  EXPECT_NEAR(a["time_s"]["std"].get<double>(), 70.7107, 1e-3);  // sample std of 100, 200
  EXPECT_EQ(a["icp_fitness"]["count"], 1);
  EXPECT_EQ(a["time_to_recall_95_s"]["count"], 0);  // never reached
  const nlohmann::json& b = report["points"][1];
  EXPECT_DOUBLE_EQ(b["map_points"]["mean"].get<double>(), 2000);

  const std::string table = SweepTableMarkdown(runs);
  EXPECT_THAT(table, HasSubstr("| a | 2/3 | 1 | 150 ± 71 |"));
  EXPECT_LT(table.find("| a |"), table.find("| b |"));
  const std::string csv = SweepRunsCsv(runs);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "index,point,trial,state,termination,time_s,map_points,recall,precision,f_score,dense_recall,dense_precision,"
            "time_to_recall_95_s,"
            "icp_fitness,ate_rmse_m,nbv_count");
  EXPECT_LT(csv.find("\n0,\"a\""), csv.find("\n1,\"b\""));
  EXPECT_THAT(SweepPlotSvg(runs), HasSubstr("<svg"));
}

}  // namespace
}  // namespace uavrecon::client
