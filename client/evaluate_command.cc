#include "client/evaluate_command.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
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
namespace v1 = uavrecon::v1;

struct EvaluateArgs {
  std::string dir;
  std::string base_dir;  // empty: DIR
  int bands = 9;
  bool json = false;
};

// One model's scores: the map points of `cloud` inside the crop box against the ground truth.
struct ModelScores {
  size_t points = 0;
  size_t points_in_crop = 0;
  eval::SurfaceScores scores;
  std::vector<eval::RegionRecall> regions;
};

absl::StatusOr<ModelScores> ScoreModel(const fs::path& ply, const v1::MissionSpec& spec,
                                       const world::SurfaceSamples& truth, const eval::SurfaceMetrics& metrics,
                                       int bands) {
  auto cloud = mission::ReadPlyCloud(ply);
  if (!cloud.ok()) return cloud.status();
  ModelScores model;
  model.points = cloud->size();
  std::vector<Eigen::Vector3f> cropped;
  mission::CropForEvaluation(*cloud, spec.planner(), &cropped);
  model.points_in_crop = cropped.size();
  model.scores = metrics.Evaluate(cropped);
  auto regions = eval::RecallByRegion(cropped, truth.points_m, truth.normals, spec.eval().recall_threshold_m(), bands);
  if (!regions.ok()) return regions.status();
  model.regions = std::move(*regions);
  return model;
}

nlohmann::ordered_json ModelJson(const ModelScores& model, double summary_recall) {
  nlohmann::ordered_json out;
  out["points_in_crop"] = model.points_in_crop;
  out["recall"] = model.scores.recall;
  out["precision"] = model.scores.precision;
  out["f_score"] = model.scores.f_score;
  if (summary_recall >= 0) out["summary_recall"] = summary_recall;
  out["regions"] = nlohmann::ordered_json::array();
  for (const eval::RegionRecall& r : model.regions) {
    out["regions"].push_back({{"region", r.region}, {"samples", r.samples}, {"share", r.share}, {"recall", r.recall}});
  }
  return out;
}

void PrintModelLine(const std::string& name, const ModelScores& model, const v1::MissionSpec& spec,
                    double summary_recall) {
  std::cout << absl::StrFormat("%s: %zu of %zu points in the crop box; recall@%.2f m %.4f, precision@%.2f m %.4f, F %.4f",
                               name, model.points_in_crop, model.points, spec.eval().recall_threshold_m(),
                               model.scores.recall, spec.eval().precision_threshold_m(), model.scores.precision,
                               model.scores.f_score);
  if (summary_recall >= 0) std::cout << absl::StrFormat(" (summary.json: recall %.4f)", summary_recall);
  std::cout << "\n";
}

// The region table, one recall column per model (the dense one when there is one).
void PrintRegions(const ModelScores& sparse, const ModelScores* dense) {
  std::cout << absl::StrFormat("%-28s %8s %7s %8s %12s", "region", "samples", "share", "recall", "recall lost");
  if (dense != nullptr) std::cout << absl::StrFormat(" %13s %12s", "dense recall", "recall lost");
  std::cout << "\n";
  for (size_t i = 0; i < sparse.regions.size(); ++i) {
    const eval::RegionRecall& r = sparse.regions[i];
    // What the region's holes cost the overall recall: share x (1 - recall).
    std::cout << absl::StrFormat("%-28s %8d %6.1f%% %7.1f%% %11.1f%%", r.region, r.samples, 100 * r.share,
                                 100 * r.recall, 100 * r.share * (1 - r.recall));
    if (dense != nullptr) {
      const eval::RegionRecall& d = dense->regions[i];
      std::cout << absl::StrFormat(" %12.1f%% %11.1f%%", 100 * d.recall, 100 * d.share * (1 - d.recall));
    }
    std::cout << "\n";
  }
}

int Evaluate(const EvaluateArgs& args) {
  const fs::path dir(args.dir);
  // A copied spec names its files relative to where it was first run: --base-dir says where.
  auto spec = LoadAndValidateSpec((dir / "spec.json").string(), fs::path(args.base_dir));
  if (!spec.ok()) {
    std::cerr << spec.status().message() << "\n";
    return kExitBadInput;
  }
  auto scene = world::Scene::Create(spec->scene(), spec->seed(), args.base_dir.empty() ? dir : fs::path(args.base_dir));
  if (!scene.ok()) {
    std::cerr << scene.status().message() << "\n";
    return kExitBadInput;
  }
  const world::SurfaceSamples truth = mission::MissionGroundTruth(*spec, **scene);
  const auto metrics = mission::MissionSurfaceMetrics(*spec, **scene, truth.points_m);
  auto sparse = ScoreModel(dir / "cloud.ply", *spec, truth, *metrics, args.bands);
  if (!sparse.ok()) {
    std::cerr << sparse.status().message() << "\n";
    return kExitBadInput;
  }
  // The dense model is scored when the folder has one (spec.dense on and a keyframe fused).
  std::optional<ModelScores> dense;
  if (fs::exists(dir / "dense_cloud.ply")) {
    auto scored = ScoreModel(dir / "dense_cloud.ply", *spec, truth, *metrics, args.bands);
    if (!scored.ok()) {
      std::cerr << scored.status().message() << "\n";
      return kExitBadInput;
    }
    dense = std::move(*scored);
  }
  double summary_recall = -1, summary_dense_recall = -1;
  if (fs::exists(dir / "summary.json")) {
    auto summary = mission::ReadSummaryJson(dir / "summary.json");
    if (!summary.ok()) {
      std::cerr << summary.status().message() << "\n";
      return kExitBadInput;
    }
    summary_recall = summary->recall();
    if (summary->dense_keyframes() > 0) summary_dense_recall = summary->dense_recall();
  }

  if (args.json) {
    // The sparse map's figures at the top level (as before the dense model), the dense ones
    // under "dense".
    nlohmann::ordered_json out = ModelJson(*sparse, summary_recall);
    if (dense.has_value()) out["dense"] = ModelJson(*dense, summary_dense_recall);
    std::cout << out.dump(1) << "\n";
    return kExitOk;
  }
  PrintModelLine(args.dir + ", sparse map", *sparse, *spec, summary_recall);
  if (dense.has_value()) PrintModelLine(args.dir + ", dense model", *dense, *spec, summary_dense_recall);
  PrintRegions(*sparse, dense.has_value() ? &*dense : nullptr);
  return kExitOk;
}

}  // namespace

void AddEvaluateCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* evaluate = app.add_subcommand(
      "evaluate", "Score a result folder's sparse map and dense model against its spec's ground truth, with recall per region of the surface");
  evaluate->add_option("dir", args->dir, "Result folder (spec.json, cloud.ply, and dense_cloud.ply when the mission made one)")->required();
  evaluate->add_option("--bands", args->bands, "Height bands of the sides")->check(CLI::Range(1, 100))->capture_default_str();
  evaluate->add_option("--base-dir", args->base_dir, "Folder the spec's relative files resolve against (default: DIR)");
  evaluate->add_flag("--json", args->json, "Print the figures as JSON");
  evaluate->callback([args, exit_code] { *exit_code = Evaluate(*args); });
}

}  // namespace uavrecon::client
