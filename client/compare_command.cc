#include "client/compare_command.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/exit_codes.h"
#include "client/remote_connection.h"
#include "sim/eval/icp_fitness.h"
#include "sim/mission/result_files.h"
#include "sim/spec/json.h"

namespace uavrecon::client {
namespace {

namespace v1 = uavrecon::v1;

struct CompareArgs {
  std::string a, b;
  double max_correspondence_m = 0;  // 0: 0.10 m locally, the reference's eval setting remotely
  bool json = false;
  RemoteOptions remote;
};

// What flew a mission, as the viewer says it: the strategy, the external planner's name, the
// known-model baseline's label.
std::string StrategyLabel(v1::PlannerStrategy strategy, const v1::MissionSummary& summary) {
  if (strategy == v1::PLANNER_STRATEGY_UNSPECIFIED) return "?";
  if (strategy == v1::EXTERNAL && !summary.external_planner_name().empty()) {
    return absl::StrCat("EXTERNAL: ", summary.external_planner_name());
  }
  if (summary.planner_knew_object()) return "KNOWN_MODEL (knew it)";
  return v1::PlannerStrategy_Name(strategy);
}

// The strategy of a result folder's spec.json; unspecified when it has none.
v1::PlannerStrategy FolderStrategy(const std::filesystem::path& folder) {
  absl::StatusOr<v1::MissionSpec> spec = spec::LoadMissionSpecFile((folder / "spec.json").string());
  return spec.ok() ? spec->planner().strategy() : v1::PLANNER_STRATEGY_UNSPECIFIED;
}

// Both summaries side by side, then the ICP figures of A against B.
void PrintComparison(const v1::MissionSummary& a, const v1::MissionSummary& b, v1::PlannerStrategy strategy_a,
                     v1::PlannerStrategy strategy_b, double max_correspondence_m, double fitness, bool converged,
                     double mean_squared_distance_m2) {
  auto row = [](const char* name, const std::string& x, const std::string& y) {
    std::cout << absl::StrFormat("%-24s %30s %30s\n", name, x, y);
  };
  auto num = [](double v, const char* format) { return absl::StrFormat(format, v); };
  row("", "A", "B (reference)");
  row("strategy", StrategyLabel(strategy_a, a), StrategyLabel(strategy_b, b));
  row("ended", v1::TerminationReason_Name(a.termination_reason()), v1::TerminationReason_Name(b.termination_reason()));
  row("sim time [s]", num(a.sim_time_s(), "%.1f"), num(b.sim_time_s(), "%.1f"));
  row("map points", num(a.map_points(), "%.0f"), num(b.map_points(), "%.0f"));
  row("recall@tau", num(a.recall(), "%.4f"), num(b.recall(), "%.4f"));
  row("precision@tau", num(a.precision(), "%.4f"), num(b.precision(), "%.4f"));
  row("F-score", num(a.f_score(), "%.4f"), num(b.f_score(), "%.4f"));
  if (a.dense_keyframes() > 0 || b.dense_keyframes() > 0) {
    row("dense recall@tau", num(a.dense_recall(), "%.4f"), num(b.dense_recall(), "%.4f"));
    row("dense precision@tau", num(a.dense_precision(), "%.4f"), num(b.dense_precision(), "%.4f"));
  }
  row("time to 95% recall [s]", num(a.time_to_recall_95_s(), "%.1f"), num(b.time_to_recall_95_s(), "%.1f"));
  row("ATE RMSE [m]", num(a.ate_rmse_m(), "%.4f"), num(b.ate_rmse_m(), "%.4f"));
  row("path length [m]", num(a.path_length_m(), "%.1f"), num(b.path_length_m(), "%.1f"));
  row("NBVs", num(a.nbv_count(), "%.0f"), num(b.nbv_count(), "%.0f"));
  row("real-time factor", num(a.real_time_factor(), "%.2f"), num(b.real_time_factor(), "%.2f"));
  std::cout << absl::StrFormat(
      "ICP fitness of A against B (thesis 2.4, d_max %.2f m): %.4f%s; PCL mean squared distance %.6f m^2\n",
      max_correspondence_m, fitness, converged ? "" : " (ICP did not converge)", mean_squared_distance_m2);
}

int CompareLocal(const CompareArgs& args) {
  auto summary_a = mission::ReadSummaryJson(std::filesystem::path(args.a) / "summary.json");
  auto summary_b = mission::ReadSummaryJson(std::filesystem::path(args.b) / "summary.json");
  auto cloud_a = mission::ReadPlyCloud(std::filesystem::path(args.a) / "cloud.ply");
  auto cloud_b = mission::ReadPlyCloud(std::filesystem::path(args.b) / "cloud.ply");
  for (const absl::Status& s : {summary_a.status(), summary_b.status(), cloud_a.status(), cloud_b.status()}) {
    if (!s.ok()) {
      std::cerr << s.message() << "\n";
      return kExitBadInput;
    }
  }
  std::vector<Eigen::Vector3f> points_a, points_b;
  for (const auto& p : *cloud_a) points_a.push_back(p.position_m);
  for (const auto& p : *cloud_b) points_b.push_back(p.position_m);
  auto icp = eval::CompareClouds(points_a, points_b, args.max_correspondence_m);
  if (!icp.ok()) {
    std::cerr << icp.status().message() << "\n";
    return kExitBadInput;
  }
  if (args.json) {
    std::cout << absl::StrFormat("{\"icp_fitness\": %.6f, \"pcl_mean_squared_distance_m2\": %.8f, \"converged\": %s}\n",
                                 icp->fitness, icp->pcl_mean_squared_distance_m2, icp->converged ? "true" : "false");
    return kExitOk;
  }
  PrintComparison(*summary_a, *summary_b, FolderStrategy(args.a), FolderStrategy(args.b), args.max_correspondence_m,
                  icp->fitness, icp->converged, icp->pcl_mean_squared_distance_m2);
  return kExitOk;
}

// Two stored missions on the server: summaries from GetMission, ICP from CompareMissions.
int CompareRemote(const CompareArgs& args) {
  auto stub = Connect(args.remote);
  v1::Mission missions[2];
  const std::string names[2] = {MissionName(args.a), MissionName(args.b)};
  for (int i = 0; i < 2; ++i) {
    v1::GetMissionRequest request;
    request.set_name(names[i]);
    const grpc::Status status = stub->GetMission(UnaryContext(args.remote).get(), request, &missions[i]);
    if (!status.ok()) return ReportRpcError(args.remote, "compare", status);
  }
  v1::CompareMissionsRequest request;
  request.set_name(names[0]);
  request.set_reference_name(names[1]);
  request.set_max_correspondence_m(args.max_correspondence_m);
  v1::CompareMissionsResponse response;
  const grpc::Status status = stub->CompareMissions(UnaryContext(args.remote).get(), request, &response);
  if (!status.ok()) return ReportRpcError(args.remote, "compare", status);
  if (args.json || args.remote.json) {
    std::cout << absl::StrFormat("{\"icp_fitness\": %.6f, \"pcl_mean_squared_distance_m2\": %.8f, \"converged\": %s}\n",
                                 response.icp_fitness(), response.pcl_mean_squared_distance_m2(),
                                 response.converged() ? "true" : "false");
    return kExitOk;
  }
  const double d_max = args.max_correspondence_m > 0 ? args.max_correspondence_m
                                                     : missions[1].spec().eval().icp_max_correspondence_m();
  PrintComparison(missions[0].summary(), missions[1].summary(), missions[0].spec().planner().strategy(),
                  missions[1].spec().planner().strategy(), d_max, response.icp_fitness(), response.converged(),
                  response.pcl_mean_squared_distance_m2());
  return kExitOk;
}

// Result folders when both arguments are folders; otherwise mission ids on the server.
int Compare(CompareArgs args) {
  const bool local = std::filesystem::is_directory(args.a) && std::filesystem::is_directory(args.b);
  if (local) {
    if (args.max_correspondence_m <= 0) args.max_correspondence_m = 0.10;
    return CompareLocal(args);
  }
  return CompareRemote(args);
}

}  // namespace

void AddCompareCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* compare = app.add_subcommand(
      "compare",
      "Compare two missions: summaries and ICP fitness of A against B. A and B are result folders of `uavrecon run` "
      "(both folders: computed here) or ids of stored missions (computed on the server)");
  compare->add_option("a", args->a, "Result folder or mission id A (aligned)")->required();
  compare->add_option("b", args->b, "Result folder or mission id B (reference)")->required();
  compare->add_option("--max-correspondence-m", args->max_correspondence_m,
                      "ICP fitness distance d_max (default: 0.10 m for folders, the reference's eval setting for missions)");
  compare->add_option("--server", args->remote.server,
                      "Server for mission ids (default: $UAVRECON_SERVER, else 127.0.0.1:50051)");
  compare->add_flag("--json", args->json, "Print the ICP figures as JSON");
  compare->callback([exit_code, args] { *exit_code = Compare(*args); });
}

}  // namespace uavrecon::client
