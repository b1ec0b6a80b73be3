// The suite's short mission, run by the `uavrecon` CLI as if on CPUs with fewer vector
// extensions than this one, gives the same bytes of cloud.ply, both trajectories, metrics.csv
// and nbvs.csv (issue 16; docs/determinism.md). Each variant limits one library's choice the
// way that library's own switch does:
//   - Embree limited to SSE4.2 (4-wide kernels) and to AVX (8-wide, no AVX2/FMA), through
//     UAVRECON_EMBREE_MAX_ISA;
//   - OpenCV limited to its SSE2 baseline (OPENCV_CPU_DISABLE: no SSE4, AVX, AVX2, FMA3);
//   - glibc shown a CPU without AVX, AVX2 and FMA (GLIBC_TUNABLES hwcaps masks, which the CLI
//     keeps and adds its own to);
//   - all three at once, and our own run-time-chosen kernels kept on SSE4.1
//     (UAVRECON_KERNELS_MAX_ISA): what an x86-64-v2 machine offers.
// Each variant's summary.json must show that its limit took effect (ray kernels, OpenCV's
// dispatch line, glibc's active features, our kernels), so a variant cannot pass by changing
// nothing. A
// variant this CPU cannot differ in (it lacks the extension) is skipped, saying so.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// The short mission of tests/sim/mission/mission_runner_test.cc, on the cuboid: the cylinder
// and the dome are cast analytically (sim/camera/round_object.h), so only a shape that goes
// through Embree shows that Embree's kernels do not change the images.
constexpr char kShortMission[] = R"({
  "scene": {"object": {"shape": "CUBOID"}},
  "camera": {"width_px": 320, "height_px": 240},
  "planner": {"helix_height_m": 1.5, "initial_helix_rotations": 0.5,
              "termination": {"max_mission_time_s": 45}},
  "limits": {"max_sim_time_s": 60}
})";

constexpr const char* kResultFiles[] = {"cloud.ply", "trajectory_est.tum", "trajectory_true.tum",
                                        "metrics.csv", "nbvs.csv"};

// What OpenCV 4.6 can dispatch to above its SSE2 baseline (OPENCV_CPU_DISABLE's names).
constexpr char kOpenCvAboveBaseline[] = "SSE3,SSSE3,SSE4.1,POPCNT,SSE4.2,FP16,AVX,AVX2,FMA3";
constexpr char kEmbreeSse42[] = "UAVRECON_EMBREE_MAX_ISA=sse4.2";
constexpr char kGlibcV2[] = "GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX,-AVX2,-FMA,-AVX512F";

struct Variant {
  std::string name;
  std::vector<std::string> environment;  // NAME=VALUE added to the CLI's environment
};

const std::vector<Variant>& Variants() {
  static const auto* variants = new std::vector<Variant>{
      {"reference", {}},
      {"embree_sse42", {kEmbreeSse42}},
      {"embree_avx", {"UAVRECON_EMBREE_MAX_ISA=avx"}},
      {"opencv_sse2", {std::string("OPENCV_CPU_DISABLE=") + kOpenCvAboveBaseline}},
      {"glibc_v2", {kGlibcV2}},
      {"all_v2",
       {kEmbreeSse42, std::string("OPENCV_CPU_DISABLE=") + kOpenCvAboveBaseline, kGlibcV2,
        "UAVRECON_KERNELS_MAX_ISA=sse4.1"}},
  };
  return *variants;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Starts `uavrecon run` for `variant` writing to dir/name; returns its pid.
pid_t StartMission(const fs::path& dir, const Variant& variant) {
  const fs::path out = dir / variant.name;
  const std::string spec = (dir / "spec.json").string(), out_dir = out.string();
  const std::string log = (dir / (variant.name + ".log")).string();
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // As a user starts it: the CLI pins its libm itself (this test process already did its own).
  unsetenv("GLIBC_TUNABLES");
  for (const std::string& assignment : variant.environment) {
    const size_t equals = assignment.find('=');
    setenv(assignment.substr(0, equals).c_str(), assignment.substr(equals + 1).c_str(), 1);
  }
  if (std::freopen(log.c_str(), "w", stdout) == nullptr ||
      std::freopen(log.c_str(), "a", stderr) == nullptr)
    _exit(126);
  execl(UAVRECON_CLI_PATH, UAVRECON_CLI_PATH, "run", "--spec", spec.c_str(), "--out",
        out_dir.c_str(), "--threads", "1", static_cast<char*>(nullptr));
  _exit(127);
}

class CrossIsaMissionTest : public ::testing::Test {
 protected:
  // Every variant's mission, two at a time (one core each).
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::path(::testing::TempDir()) / "cross_isa");
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    std::ofstream(*dir_ / "spec.json") << kShortMission;
    exit_codes_ = new std::map<std::string, int>;
    const auto& variants = Variants();
    for (size_t i = 0; i < variants.size(); i += 2) {
      std::vector<std::pair<std::string, pid_t>> running;
      for (size_t j = i; j < std::min(i + 2, variants.size()); ++j) {
        running.push_back({variants[j].name, StartMission(*dir_, variants[j])});
      }
      for (const auto& [name, pid] : running) {
        int status = 0;
        waitpid(pid, &status, 0);
        (*exit_codes_)[name] = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
    }
  }
  static void TearDownTestSuite() {
    delete exit_codes_;
    delete dir_;
  }

  static nlohmann::json Numerics(const std::string& variant) {
    return nlohmann::json::parse(ReadFile(*dir_ / variant / "summary.json"))["numerics"];
  }
  // Checks that `variant` ran and wrote the reference's bytes.
  static void ExpectSameBytesAsReference(const std::string& variant) {
    ASSERT_EQ(exit_codes_->at(variant), 0) << ReadFile(*dir_ / (variant + ".log"));
    const nlohmann::json numerics = Numerics(variant);
    EXPECT_TRUE(numerics.value("portable", false)) << numerics.dump();
    EXPECT_EQ(numerics.value("mode", ""), "portable");
    EXPECT_EQ(numerics.value("libm", ""), "sse2");
    for (const char* file : kResultFiles) {
      const std::string reference = ReadFile(*dir_ / "reference" / file);
      ASSERT_FALSE(reference.empty()) << file;
      EXPECT_TRUE(ReadFile(*dir_ / variant / file) == reference)
          << variant << ": " << file << " differs";
    }
  }

  static fs::path* dir_;
  static std::map<std::string, int>* exit_codes_;
};
fs::path* CrossIsaMissionTest::dir_ = nullptr;
std::map<std::string, int>* CrossIsaMissionTest::exit_codes_ = nullptr;

TEST_F(CrossIsaMissionTest, ReferenceRunsPortably) {
  ASSERT_EQ(exit_codes_->at("reference"), 0) << ReadFile(*dir_ / "reference.log");
  const nlohmann::json numerics = Numerics("reference");
  std::printf("reference numerics: %s\n", numerics.dump().c_str());
  EXPECT_TRUE(numerics.value("portable", false));
  EXPECT_EQ(numerics.value("libm", ""), "sse2");
}

TEST_F(CrossIsaMissionTest, EmbreeLimitedToSse42GivesTheSameBytes) {
  if (Numerics("reference").value("ray_kernels", "") == "sse")
    GTEST_SKIP() << "Embree already runs SSE here";
  EXPECT_EQ(Numerics("embree_sse42").value("ray_kernels", ""), "sse");
  ExpectSameBytesAsReference("embree_sse42");
}

TEST_F(CrossIsaMissionTest, EmbreeLimitedToAvxGivesTheSameBytes) {
  if (Numerics("reference").value("ray_kernels", "") == "sse")
    GTEST_SKIP() << "this CPU has no AVX";
  ExpectSameBytesAsReference("embree_avx");
}

TEST_F(CrossIsaMissionTest, OpenCvLimitedToItsBaselineGivesTheSameBytes) {
  const std::string reference = Numerics("reference").value("opencv_dispatch", "");
  if (reference.find("AVX2?") != std::string::npos || reference.find("AVX2") == std::string::npos) {
    GTEST_SKIP() << "OpenCV cannot use AVX2 here: " << reference;
  }
  EXPECT_THAT(Numerics("opencv_sse2").value("opencv_dispatch", ""), HasSubstr("AVX2?"));
  ExpectSameBytesAsReference("opencv_sse2");
}

TEST_F(CrossIsaMissionTest, GlibcShownACpuWithoutAvxGivesTheSameBytes) {
  if (Numerics("reference").value("cpu_features", "").find("avx") == std::string::npos) {
    GTEST_SKIP() << "this CPU has no AVX";
  }
  EXPECT_THAT(Numerics("glibc_v2").value("cpu_features", ""), Not(HasSubstr("avx")));
  ExpectSameBytesAsReference("glibc_v2");
}

TEST_F(CrossIsaMissionTest, AnX8664V2MachineGivesTheSameBytes) {
  if (Numerics("reference").value("cpu_features", "").find("avx") == std::string::npos) {
    GTEST_SKIP() << "this CPU is an x86-64-v2 machine already";
  }
  const nlohmann::json numerics = Numerics("all_v2");
  EXPECT_EQ(numerics.value("ray_kernels", ""), "sse");
  EXPECT_EQ(numerics.value("kernels", ""), "sse4.1");
  EXPECT_THAT(numerics.value("cpu_features", ""), Not(HasSubstr("avx")));
  ExpectSameBytesAsReference("all_v2");
}

}  // namespace
