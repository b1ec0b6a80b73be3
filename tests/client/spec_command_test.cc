// The `uavrecon spec` commands as a user runs them: the real binary, real pipes, exit codes.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"

namespace {

using ::testing::HasSubstr;

struct Result {
  int exit_code = -1;
  std::string out;
};

// Runs `command` in a shell; captures stdout (stderr is redirected by the command if needed).
Result RunShell(const std::string& command) {
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

const std::string kCli = UAVRECON_CLI_PATH;

TEST(SpecCommandTest, DefaultPipedIntoValidateExitsZero) {
  const Result result = RunShell(kCli + " spec default | " + kCli + " spec validate -");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_THAT(result.out, HasSubstr("\"voxel_resolution_m\": 0.4"));
  EXPECT_THAT(result.out, HasSubstr("\"strategy\": \"DENSITY_NBV\""));
}

TEST(SpecCommandTest, FiveMistakesGiveFiveNamedErrorsAndExitTwo) {
  const std::string path = ::testing::TempDir() + "/five_mistakes.json";
  std::ofstream(path) << R"({"camera": {"width_px": 0, "frame_rate_hz": 7},
    "planner": {"voxel_resolution_m": -0.4, "nop_threshold": 0},
    "vehicle": {"mass_kg": -2}})";
  const Result result = RunShell(kCli + " spec validate " + path + " 2>&1 >/dev/null");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.out, HasSubstr("vehicle.mass_kg must be in (0, 1000], got -2"));
  EXPECT_THAT(result.out, HasSubstr("camera.width_px must be in [16, 4096], got 0"));
  EXPECT_THAT(result.out, HasSubstr("camera.frame_rate_hz must divide"));
  EXPECT_THAT(result.out, HasSubstr("planner.voxel_resolution_m must be in (0, 50], got -0.4"));
  EXPECT_THAT(result.out, HasSubstr("planner.nop_threshold must be in [1, 1000000], got 0"));
  EXPECT_THAT(result.out, HasSubstr("5 problems in " + path));
}

// Issue 18: a valid spec for an object the defaults were not made for gets advice naming the
// field, and still exits 0.
TEST(SpecCommandTest, ATallObjectIsValidWithAWarningNamingTheHelixHeight) {
  const std::string path = ::testing::TempDir() + "/tall.json";
  std::ofstream(path) << R"({"scene": {"object": {"cylinder": {"height_m": 7}}}})";
  const Result result = RunShell(kCli + " spec validate " + path + " 2>&1 >/dev/null");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_THAT(result.out, HasSubstr("warning: planner.helix_height_m: the object's top (7.00 m)"));
  EXPECT_THAT(result.out, HasSubstr("raise planner.helix_height_m to at least 5.63 m"));
}

// Issue 18: `mesh revolve` writes an OBJ without UVs that a spec can name, and the advice
// measures it (its 3.4 m top is within what the first flight sees: no warning).
TEST(MeshCommandTest, RevolvedObjectIsAValidMeshObject) {
  const std::string dir = ::testing::TempDir();
  Result result = RunShell(kCli + " mesh revolve --out " + dir + "/vase.obj 2>&1");
  ASSERT_EQ(result.exit_code, 0) << result.out;
  EXPECT_THAT(result.out, HasSubstr("triangles"));
  std::ofstream(dir + "/vase.json")
      << R"({"scene": {"object": {"shape": "MESH", "mesh": {"path": "vase.obj", "scale": 1, "rest_on_ground": true}}}})";
  result = RunShell(kCli + " spec validate " + dir + "/vase.json 2>&1 >/dev/null");
  EXPECT_EQ(result.exit_code, 0) << result.out;
  EXPECT_THAT(result.out, ::testing::Not(HasSubstr("warning")));
  result = RunShell(kCli + " mesh revolve --out " + dir + "/bad.obj --profile \"1,0 1,-1\" 2>&1");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.out, HasSubstr("profile point 1: heights must increase"));
}

TEST(SpecCommandTest, MalformedJsonExitsTwoWithTheReason) {
  const Result result = RunShell("printf '{\"seed\": ' | " + kCli + " spec validate - 2>&1");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.out, HasSubstr("<stdin>: spec is not valid JSON at byte"));
}

TEST(SpecCommandTest, MissingFileExitsTwo) {
  const Result result = RunShell(kCli + " spec validate /nonexistent/spec.json 2>&1");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.out, HasSubstr("cannot open spec file /nonexistent/spec.json"));
}

TEST(SpecCommandTest, UnknownSubcommandExitsTwo) {
  EXPECT_EQ(RunShell(kCli + " spec frobnicate 2>/dev/null").exit_code, 2);
}

TEST(RenderCommandTest, WritesLeftRightAndDepthImages) {
  const std::string out = ::testing::TempDir() + "/render_out";
  const Result result =
      RunShell("echo '{}' | " + kCli + " render --spec - --pose 4,0,2,180,0 --out " + out + " 2>&1");
  ASSERT_EQ(result.exit_code, 0) << result.out;
  for (const char* name : {"/left.png", "/right.png", "/depth.png"}) {
    std::ifstream file(out + name, std::ios::binary);
    std::string magic(8, '\0');
    file.read(magic.data(), 8);
    EXPECT_EQ(magic, "\x89PNG\r\n\x1a\n") << name;
  }
}

TEST(RenderCommandTest, BadPoseExitsTwo) {
  const Result result = RunShell("echo '{}' | " + kCli + " render --spec - --pose 4,0 --out /tmp/x 2>&1");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.out, HasSubstr("--pose must have 5 numbers"));
}

TEST(ExportCommandTest, WritesAnEurocSequenceOfTheFramesFlown) {
  const std::string out = ::testing::TempDir() + "/euroc_out";
  const Result result = RunShell("echo '{\"camera\": {\"width_px\": 160, \"height_px\": 120}}' | " + kCli +
                                 " export-sequence --spec - --planner helix --max-sim-time 1 --out " + out + " 2>&1");
  ASSERT_EQ(result.exit_code, 0) << result.out;
  EXPECT_THAT(result.out, HasSubstr("wrote 11 stereo frames"));
  auto lines = [](const std::string& path) {
    std::ifstream f(path);
    std::string line;
    int n = 0;
    while (std::getline(f, line)) ++n;
    return n;
  };
  EXPECT_EQ(lines(out + "/mav0/cam0/data.csv"), 12);  // header + 11 frames at 0.0 .. 1.0 s
  EXPECT_EQ(lines(out + "/mav0/cam1/data.csv"), 12);
  EXPECT_EQ(lines(out + "/mav0/state_groundtruth_estimate0/data.csv"), 12);
  std::ifstream png(out + "/mav0/cam1/data/1000000000.png", std::ios::binary);
  EXPECT_TRUE(png.good());
  std::ifstream yaml(out + "/mav0/cam0/sensor.yaml");
  std::string text((std::istreambuf_iterator<char>(yaml)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("resolution: [160, 120]"));
  EXPECT_THAT(text, HasSubstr("camera_model: pinhole"));
}

// Issue 20: `run --json` prints the summary with where the wall time went, per camera frame.
TEST(RunCommandTest, JsonSummaryCarriesMillisecondsPerFrameOfEachStage) {
  const std::string out = ::testing::TempDir() + "/run_json_out";
  const Result result = RunShell("echo '{\"camera\": {\"width_px\": 160, \"height_px\": 120}, "
                                 "\"limits\": {\"max_sim_time_s\": 2}}' | " +
                                 kCli + " run --spec - --planner helix --threads 1 --json --out " + out +
                                 " 2>/dev/null");
  ASSERT_EQ(result.exit_code, 0) << result.out;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  ASSERT_TRUE(summary.contains("stage_ms_per_frame")) << result.out;
  const nlohmann::json& ms = summary["stage_ms_per_frame"];
  EXPECT_EQ(ms.value("camera_frames", ""), "21");  // 0.0 .. 2.0 s at 10 Hz; int64 is a string
  double stages = 0;
  for (const char* stage : {"render_ms", "orb_ms", "tracking_ms", "physics_ms"}) {
    EXPECT_GT(ms.value(stage, 0.0), 0.0) << stage;
  }
  for (const char* stage : {"render_ms", "orb_ms", "stereo_ms", "tracking_ms", "local_mapping_ms", "planner_ms",
                            "eval_ms", "physics_ms"}) {
    stages += ms.value(stage, 0.0);
  }
  // One thread: the stages are parts of the loop.
  EXPECT_LE(stages, ms.value("total_ms", 0.0));
  EXPECT_LE(ms.value("bundle_adjustment_ms", 0.0), ms.value("local_mapping_ms", 0.0));
  std::ifstream file(out + "/summary.json");
  const nlohmann::json written = nlohmann::json::parse(file);
  EXPECT_EQ(written["stage_ms_per_frame"].value("camera_frames", ""), "21");
}

// Issue 19: `--planner coverage` selects COVERAGE_NBV; an unknown name lists the choices.
TEST(RunCommandTest, PlannerCoverageIsAStrategyAndUnknownNamesListTheChoices) {
  const std::string out = ::testing::TempDir() + "/run_coverage_out";
  const Result ran = RunShell("echo '{\"camera\": {\"width_px\": 160, \"height_px\": 120}, "
                              "\"limits\": {\"max_sim_time_s\": 2}}' | " +
                              kCli + " run --spec - --planner coverage --threads 1 --json --out " + out + " 2>/dev/null");
  ASSERT_EQ(ran.exit_code, 0) << ran.out;
  std::ifstream file(out + "/spec.json");
  const nlohmann::json spec = nlohmann::json::parse(file);
  EXPECT_EQ(spec["planner"].value("strategy", ""), "COVERAGE_NBV");
  const Result bad = RunShell(kCli + " spec default | " + kCli + " run --spec - --planner frontier --out " + out +
                              " 2>&1 >/dev/null");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.out, HasSubstr("--planner must be helix, double-helix, nbv, nbv-plus, coverage, known-model or external, got \"frontier\""));
}

// Issue 24: `--planner known-model` flies the baseline that is given the true mesh, and its
// summary says so.
TEST(RunCommandTest, PlannerKnownModelIsLabelledInTheSummary) {
  const std::string out = ::testing::TempDir() + "/run_known_model_out";
  const Result ran = RunShell("echo '{\"camera\": {\"width_px\": 160, \"height_px\": 120}, "
                              "\"limits\": {\"max_sim_time_s\": 2}}' | " +
                              kCli + " run --spec - --planner known-model --threads 1 --json --out " + out + " 2>/dev/null");
  ASSERT_EQ(ran.exit_code, 0) << ran.out;
  std::ifstream spec_file(out + "/spec.json");
  EXPECT_EQ(nlohmann::json::parse(spec_file)["planner"].value("strategy", ""), "KNOWN_MODEL_COVERAGE");
  std::ifstream summary_file(out + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  EXPECT_TRUE(summary.value("planner_knew_object", false));
  EXPECT_GE(summary.value("planned_coverage", 0.0), 0.9);
}

}  // namespace
