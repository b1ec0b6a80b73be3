#include "client/evaluate_command.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/str_format.h"
#include "client/exit_codes.h"
#include "client/spec_loading.h"
#include "nlohmann/json.hpp"
#include "sim/eval/region_recall.h"
#include "sim/eval/surface_metrics.h"
#include "sim/mission/cloud_evaluation.h"
#include "sim/mission/result_files.h"
#include "sim/world/scene.h"

namespace uavrecon::client {
namespace {

namespace fs = std::filesystem;

struct EvaluateArgs {
  std::string dir;
  std::string base_dir;  // empty: DIR
  int bands = 9;
  bool json = false;
};

int Evaluate(const EvaluateArgs& args) {
  const fs::path dir(args.dir);
  auto spec = LoadAndValidateSpec((dir / "spec.json").string());
  if (!spec.ok()) {
    std::cerr << spec.status().message() << "\n";
    return kExitBadInput;
  }
  auto cloud = mission::ReadPlyCloud(dir / "cloud.ply");
  if (!cloud.ok()) {
    std::cerr << cloud.status().message() << "\n";
    return kExitBadInput;
  }
  auto scene = world::Scene::Create(spec->scene(), spec->seed(), args.base_dir.empty() ? dir : fs::path(args.base_dir));
  if (!scene.ok()) {
    std::cerr << scene.status().message() << "\n";
    return kExitBadInput;
  }
  const world::SurfaceSamples truth = mission::MissionGroundTruth(*spec, **scene);
  std::vector<Eigen::Vector3f> cropped;
  mission::CropForEvaluation(*cloud, spec->planner(), &cropped);
  const auto metrics = mission::MissionSurfaceMetrics(*spec, **scene, truth.points_m);
  const eval::SurfaceScores scores = metrics->Evaluate(cropped);
  auto regions = eval::RecallByRegion(cropped, truth.points_m, truth.normals, spec->eval().recall_threshold_m(), args.bands);
  if (!regions.ok()) {
    std::cerr << regions.status().message() << "\n";
    return kExitBadInput;
  }
  double summary_recall = -1;
  if (fs::exists(dir / "summary.json")) {
    auto summary = mission::ReadSummaryJson(dir / "summary.json");
    if (!summary.ok()) {
      std::cerr << summary.status().message() << "\n";
      return kExitBadInput;
    }
    summary_recall = summary->recall();
  }

  if (args.json) {
    nlohmann::ordered_json out;
    out["points_in_crop"] = cropped.size();
    out["recall"] = scores.recall;
    out["precision"] = scores.precision;
    out["f_score"] = scores.f_score;
    if (summary_recall >= 0) out["summary_recall"] = summary_recall;
    out["regions"] = nlohmann::ordered_json::array();
    for (const eval::RegionRecall& r : *regions) {
      out["regions"].push_back({{"region", r.region}, {"samples", r.samples}, {"share", r.share}, {"recall", r.recall}});
    }
    std::cout << out.dump(1) << "\n";
    return kExitOk;
  }
  std::cout << absl::StrFormat("%s: %zu of %zu map points in the crop box; recall@%.2f m %.4f, precision@%.2f m %.4f, F %.4f\n",
                               args.dir, cropped.size(), cloud->size(), spec->eval().recall_threshold_m(), scores.recall,
                               spec->eval().precision_threshold_m(), scores.precision, scores.f_score);
  if (summary_recall >= 0) std::cout << absl::StrFormat("summary.json recall: %.4f\n", summary_recall);
  std::cout << absl::StrFormat("%-28s %8s %7s %8s %12s\n", "region", "samples", "share", "recall", "recall lost");
  for (const eval::RegionRecall& r : *regions) {
    // What the region's holes cost the overall recall: share x (1 - recall).
    std::cout << absl::StrFormat("%-28s %8d %6.1f%% %7.1f%% %11.1f%%\n", r.region, r.samples, 100 * r.share,
                                 100 * r.recall, 100 * r.share * (1 - r.recall));
  }
  return kExitOk;
}

}  // namespace

void AddEvaluateCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* evaluate = app.add_subcommand(
      "evaluate", "Score a result folder against its spec's ground truth, with recall per region of the surface");
  evaluate->add_option("dir", args->dir, "Result folder (cloud.ply, spec.json)")->required();
  evaluate->add_option("--bands", args->bands, "Height bands of the sides")->check(CLI::Range(1, 100))->capture_default_str();
  evaluate->add_option("--base-dir", args->base_dir, "Folder the spec's relative files resolve against (default: DIR)");
  evaluate->add_flag("--json", args->json, "Print the figures as JSON");
  evaluate->callback([args, exit_code] { *exit_code = Evaluate(*args); });
}

}  // namespace uavrecon::client
