#include "client/export_command.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/exit_codes.h"
#include "client/spec_loading.h"
#include "sim/camera/stereo_camera.h"
#include "sim/mission/mission_runner.h"

namespace uavrecon::client {
namespace {

namespace fs = std::filesystem;
namespace v1 = uavrecon::v1;

struct ExportArgs {
  std::string spec_path;
  std::string out_dir;
  std::string planner;
  double max_sim_time_s = -1;
};

std::string MatrixRowMajor(const Eigen::Matrix4d& m) {
  std::string out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) absl::StrAppendFormat(&out, "%s%.9g", r + c == 0 ? "" : ", ", m(r, c));
  return out;
}

// EuRoC's camera sensor.yaml: body-to-sensor transform, rate, resolution, pinhole intrinsics.
std::string SensorYaml(const char* comment, const Eigen::Isometry3d& T_body_sensor, double rate_hz,
                       const geometry::StereoCameraModel& k) {
  return absl::StrFormat(
      "%%YAML:1.0\n# uavrecon simulated stereo camera, %s\nsensor_type: camera\ncomment: %s\n"
      "T_BS:\n  cols: 4\n  rows: 4\n  data: [%s]\nrate_hz: %g\nresolution: [%d, %d]\n"
      "camera_model: pinhole\nintrinsics: [%.9g, %.9g, %.9g, %.9g]\n"
      "distortion_model: radial-tangential\ndistortion_coefficients: [0.0, 0.0, 0.0, 0.0]\n",
      comment, comment, MatrixRowMajor(T_body_sensor.matrix()), rate_hz, k.width_px, k.height_px, k.fx_px, k.fy_px,
      k.cx_px, k.cy_px);
}

int Export(const ExportArgs& args) {
  auto spec = LoadSpecWithOverrides(args.spec_path,
                                    {.planner = args.planner, .max_sim_time_s = args.max_sim_time_s});
  if (!spec.ok()) {
    std::cerr << spec.status().message() << "\n";
    return kExitBadInput;
  }

  const fs::path mav0 = fs::path(args.out_dir) / "mav0";
  std::error_code error;
  for (const char* dir : {"cam0/data", "cam1/data", "state_groundtruth_estimate0"}) {
    fs::create_directories(mav0 / dir, error);
    if (error) {
      std::cerr << "cannot create " << (mav0 / dir).string() << ": " << error.message() << "\n";
      return kExitBadInput;
    }
  }
  const geometry::StereoCameraModel k = camera::IntrinsicsFromSpec(spec->camera());
  const Eigen::Isometry3d T_body_left = camera::CameraMountFromSpec(spec->camera());
  Eigen::Isometry3d T_left_right = Eigen::Isometry3d::Identity();
  T_left_right.translation().x() = k.baseline_m;
  std::ofstream(mav0 / "cam0/sensor.yaml")
      << SensorYaml("left camera (reference)", T_body_left, spec->camera().frame_rate_hz(), k);
  std::ofstream(mav0 / "cam1/sensor.yaml")
      << SensorYaml("right camera, baseline along the left camera's x", T_body_left * T_left_right,
                    spec->camera().frame_rate_hz(), k);
  std::ofstream left_csv(mav0 / "cam0/data.csv"), right_csv(mav0 / "cam1/data.csv");
  std::ofstream truth_csv(mav0 / "state_groundtruth_estimate0/data.csv");
  left_csv << "#timestamp [ns],filename\n";
  right_csv << "#timestamp [ns],filename\n";
  truth_csv << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
               "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
               "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
               "b_a_RS_S_z [m s^-2]\n";
  bool write_failed = false;
  int64_t frames = 0;
  mission::RunOptions options;
  options.base_dir = SpecBaseDir(args.spec_path);
  options.frame_sink = [&](const camera::StereoFrame& frame, const vehicle::VehicleState& state,
                           const Eigen::Isometry3d&) {
    const long long t_ns = std::llround(frame.timestamp_s * 1e9);
    const std::string name = absl::StrCat(t_ns, ".png");
    write_failed |= !cv::imwrite((mav0 / "cam0/data" / name).string(), frame.left);
    write_failed |= !cv::imwrite((mav0 / "cam1/data" / name).string(), frame.right);
    left_csv << t_ns << "," << name << "\n";
    right_csv << t_ns << "," << name << "\n";
    const Eigen::Quaterniond& q = state.orientation;
    truth_csv << absl::StrFormat("%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,0,0,0,0,0,0\n", t_ns,
                                 state.position_m.x(), state.position_m.y(), state.position_m.z(), q.w(), q.x(), q.y(),
                                 q.z(), state.velocity_m_s.x(), state.velocity_m_s.y(), state.velocity_m_s.z());
    ++frames;
  };
  auto result = mission::RunMission(*spec, options, nullptr, nullptr);
  if (!result.ok()) {
    std::cerr << result.status().message() << "\n";
    return kExitBadInput;
  }
  if (write_failed || !left_csv || !right_csv || !truth_csv) {
    std::cerr << "cannot write the sequence into " << args.out_dir << "\n";
    return kExitBadInput;
  }
  std::cerr << absl::StrFormat("wrote %d stereo frames (%.1f s) in EuRoC layout into %s\n", frames,
                               result->summary.sim_time_s(), mav0.string());
  return result->state == v1::Mission::SUCCEEDED ? kExitOk : kExitMissionFailed;
}

}  // namespace

void AddExportCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* command = app.add_subcommand(
      "export-sequence", "Fly a spec and write its stereo frames, calibration and true trajectory (EuRoC layout)");
  command->add_option("--spec", args->spec_path, "Mission spec JSON (- for stdin)")->required();
  command->add_option("--out", args->out_dir, "Output folder (mav0/ is created in it)")->required();
  command->add_option("--planner", args->planner, "Override the strategy: helix, double-helix, nbv, nbv-plus, coverage, known-model (the baseline given the true mesh)");
  command->add_option("--max-sim-time", args->max_sim_time_s, "Stop after this many sim seconds");
  command->callback([exit_code, args] { *exit_code = Export(*args); });
}

}  // namespace uavrecon::client
