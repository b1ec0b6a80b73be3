#include "client/render_command.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "client/exit_codes.h"
#include "client/spec_loading.h"
#include "sim/camera/renderer.h"
#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"
#include "sim/world/scene.h"

namespace uavrecon::client {
namespace {

struct RenderArgs {
  std::string spec_path;
  std::string pose;
  std::string out_dir;
};

int Render(const RenderArgs& args) {
  std::vector<double> pose;
  for (absl::string_view part : absl::StrSplit(args.pose, ',')) {
    double value;
    if (!absl::SimpleAtod(part, &value) || !std::isfinite(value)) {
      std::cerr << "--pose must be x,y,z,yaw_deg,pitch_deg (numbers), got \"" << args.pose << "\"\n";
      return kExitBadInput;
    }
    pose.push_back(value);
  }
  if (pose.size() != 5) {
    std::cerr << "--pose must have 5 numbers x,y,z,yaw_deg,pitch_deg, got " << pose.size() << "\n";
    return kExitBadInput;
  }
  auto spec = LoadAndValidateSpec(args.spec_path);
  if (!spec.ok()) {
    std::cerr << spec.status().message() << "\n";
    return kExitBadInput;
  }
  auto scene = world::Scene::Create(spec->scene(), spec->seed(), SpecBaseDir(args.spec_path));
  if (!scene.ok()) {
    std::cerr << scene.status().message() << "\n";
    return kExitBadInput;
  }
  auto renderer = camera::StereoRenderer::Create(spec->camera(), scene->get(), spec->seed());
  if (!renderer.ok()) {
    std::cerr << renderer.status().message() << "\n";
    return kExitBadInput;
  }
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  T_world_body.translation() = Eigen::Vector3d(pose[0], pose[1], pose[2]);
  T_world_body.linear() =
      geometry::BodyRotationFromYawPitch(geometry::DegToRad(pose[3]), geometry::DegToRad(pose[4]));
  camera::StereoFrame frame;
  (*renderer)->RenderStereo(T_world_body, 0.0, 0, /*with_depth=*/true, &frame);

  std::error_code error;
  std::filesystem::create_directories(args.out_dir, error);
  if (error) {
    std::cerr << "cannot create --out " << args.out_dir << ": " << error.message() << "\n";
    return kExitBadInput;
  }
  cv::Mat depth_mm(frame.left_depth_m.size(), CV_16UC1);
  for (int y = 0; y < depth_mm.rows; ++y) {
    for (int x = 0; x < depth_mm.cols; ++x) {
      const float d = frame.left_depth_m.at<float>(y, x);
      depth_mm.at<uint16_t>(y, x) =
          std::isfinite(d) && d * 1000.0f < 65535.5f ? static_cast<uint16_t>(std::lround(d * 1000.0f)) : 0;
    }
  }
  const std::filesystem::path out(args.out_dir);
  const bool written = cv::imwrite((out / "left.png").string(), frame.left) &&
                       cv::imwrite((out / "right.png").string(), frame.right) &&
                       cv::imwrite((out / "depth.png").string(), depth_mm);
  if (!written) {
    std::cerr << "cannot write images into " << args.out_dir << "\n";
    return kExitBadInput;
  }
  std::cerr << "wrote left.png, right.png, depth.png into " << args.out_dir << "\n";
  return kExitOk;
}

}  // namespace

void AddRenderCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* render = app.add_subcommand("render", "Render the stereo camera's view from one vehicle pose");
  render->add_option("--spec", args->spec_path, "Mission spec JSON (- for stdin)")->required();
  render->add_option("--pose", args->pose, "Vehicle pose x,y,z,yaw_deg,pitch_deg")->required();
  render->add_option("--out", args->out_dir, "Output folder")->required();
  render->callback([exit_code, args] { *exit_code = Render(*args); });
}

}  // namespace uavrecon::client
