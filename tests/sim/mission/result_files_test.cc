#include "sim/mission/result_files.h"

#include <filesystem>
#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace uavrecon::mission {
namespace {

using ::testing::HasSubstr;

std::filesystem::path Temp(const std::string& name) { return std::filesystem::path(::testing::TempDir()) / name; }

TEST(ResultFilesTest, PlyRoundTripsBinary) {
  std::vector<CloudPoint> cloud = {{{1.5f, -2.25f, 3.0f}, 4}, {{0.0f, 1e-7f, -0.0f}, 0}};
  ASSERT_TRUE(WriteFileAtomically(Temp("c.ply"), PlyBytes(cloud)).ok());
  auto read = ReadPlyCloud(Temp("c.ply"));
  ASSERT_TRUE(read.ok()) << read.status();
  ASSERT_EQ(read->size(), 2u);
  EXPECT_EQ((*read)[0].position_m, cloud[0].position_m);
  EXPECT_EQ((*read)[0].observations, 4);
  EXPECT_FALSE(std::filesystem::exists(Temp("c.ply.tmp")));
}

TEST(ResultFilesTest, AsciiPlyWithExtraPropertiesReads) {
  std::ofstream(Temp("a.ply")) << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                  "property float z\nproperty uchar red\nend_header\n1 2 3 255\n4 5 6 0\n";
  auto read = ReadPlyCloud(Temp("a.ply"));
  ASSERT_TRUE(read.ok()) << read.status();
  ASSERT_EQ(read->size(), 2u);
  EXPECT_EQ((*read)[1].position_m, Eigen::Vector3f(4, 5, 6));
}

TEST(ResultFilesTest, BrokenPlyFilesAreClearErrors) {
  EXPECT_EQ(ReadPlyCloud(Temp("missing.ply")).status().code(), absl::StatusCode::kNotFound);
  std::ofstream(Temp("t.ply"), std::ios::binary) << "ply\nformat binary_little_endian 1.0\nelement vertex 10\n"
                                                    "property float x\nproperty float y\nproperty float z\nend_header\n1234";
  auto truncated = ReadPlyCloud(Temp("t.ply"));
  EXPECT_EQ(truncated.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(truncated.status().message()), HasSubstr("truncated"));
  std::ofstream(Temp("n.ply")) << "hello\n";
  EXPECT_THAT(std::string(ReadPlyCloud(Temp("n.ply")).status().message()), HasSubstr("not a PLY file"));
  std::ofstream(Temp("h.ply")) << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n";
  EXPECT_THAT(std::string(ReadPlyCloud(Temp("h.ply")).status().message()), HasSubstr("end_header"));
}

TEST(ResultFilesTest, TumRowsHaveEightColumns) {
  TimedPose pose;
  pose.timestamp_s = 1.5;
  pose.T_world_camera.translation() = Eigen::Vector3d(1, 2, 3);
  const std::string tum = TumBytes(std::vector<TimedPose>{pose});
  EXPECT_EQ(tum, "1.500000 1 2 3 0 0 0 1\n");
}

}  // namespace
}  // namespace uavrecon::mission
