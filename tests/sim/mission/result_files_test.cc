#include "sim/mission/result_files.h"
#include "sim/mission/result_folder.h"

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

namespace uavrecon::mission {
namespace {
namespace v1 = ::uavrecon::v1;

TEST(ResultFilesTest, MetricsCsvParsesBackTheColumnsReportsUse) {
  std::vector<v1::MetricsSample> samples(3);
  for (int i = 0; i < 3; ++i) {
    samples[i].set_sim_time_s(i + 1.0);
    samples[i].set_map_points(100 * (i + 1));
    samples[i].set_recall(0.25 * i);
    samples[i].set_precision(0.5);
    samples[i].set_dense_points(1000 * i);
    samples[i].set_dense_recall(0.3 * i);
    samples[i].set_dense_precision(0.9);
    samples[i].set_path_length_m(2.5 * i);
  }
  const std::vector<v1::MetricsSample> parsed = ParseMetricsCsv(MetricsCsvBytes(samples) + "garbage,row\n");
  ASSERT_EQ(parsed.size(), 3u);
  EXPECT_DOUBLE_EQ(parsed[2].sim_time_s(), 3.0);
  EXPECT_EQ(parsed[2].map_points(), 300);
  EXPECT_NEAR(parsed[2].recall(), 0.5, 1e-6);
  EXPECT_NEAR(parsed[1].precision(), 0.5, 1e-6);
  // The dense columns, found by name (issue 19's times to a dense recall are read from them).
  EXPECT_EQ(parsed[2].dense_points(), 2000);
  EXPECT_NEAR(parsed[2].dense_recall(), 0.6, 1e-6);
  EXPECT_NEAR(parsed[1].dense_precision(), 0.9, 1e-6);
  EXPECT_NEAR(parsed[2].path_length_m(), 5.0, 1e-6);  // issue 24's path to a dense recall
  // A file from before the dense model has no such columns: they read as 0.
  const std::vector<v1::MetricsSample> old = ParseMetricsCsv("sim_time_s,map_points,recall,precision\n1,10,0.5,0.9\n");
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(old[0].dense_recall(), 0.0);
  EXPECT_TRUE(ParseMetricsCsv("").empty());
}

TEST(ResultFolderTest, ReadsWhatWriteResultDirectoryWroteWithLabels) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "result_folder_test";
  std::filesystem::remove_all(dir);
  MissionResult result;  // an empty mission with a dense model writes all eight files
  result.cloud = {{Eigen::Vector3f(1, 2, 3), 4}};
  result.summary.set_dense_keyframes(1);
  ASSERT_TRUE(WriteResultDirectory(dir, result).ok());
  ASSERT_TRUE(WriteFileAtomically(dir / "labels.json", LabelsJsonBytes({{"sweep", "s"}, {"trial", "0"}})).ok());
  absl::StatusOr<ResultFolder> folder = ReadResultFolder(dir);
  ASSERT_TRUE(folder.ok()) << folder.status();
  EXPECT_EQ(folder->files.size(), ResultFileKinds().size());
  EXPECT_FALSE(folder->spec.has_value());
  EXPECT_EQ(folder->labels.at("sweep"), "s");
  EXPECT_EQ(folder->files.front().first, v1::CLOUD_PLY);
  EXPECT_EQ(folder->files.front().second, PlyBytes(result.cloud));

  std::filesystem::remove(dir / "summary.json");
  const absl::Status missing = ReadResultFolder(dir).status();
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.message(), HasSubstr("summary.json"));
  EXPECT_EQ(ReadResultFolder(dir / "absent").status().code(), absl::StatusCode::kNotFound);
}

TEST(ResultFilesTest, DenseFilesComeOnlyWithADenseModelAndBeforeTheSummary) {
  MissionResult result;
  auto files = ResultFilesOf(result);
  ASSERT_TRUE(files.ok());
  ASSERT_EQ(files->size(), 6u);
  for (const auto& f : *files) EXPECT_NE(f.kind, v1::DENSE_CLOUD_PLY);

  result.summary.set_dense_keyframes(3);
  result.dense_cloud.points_m = {Eigen::Vector3f(1, 2, 3)};
  result.dense_cloud.normals = {Eigen::Vector3f(0, 0, 1)};
  result.dense_mesh.vertices_m = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)};
  result.dense_mesh.normals.assign(3, Eigen::Vector3f(0, 0, 1));
  result.dense_mesh.triangles = {Eigen::Vector3i(0, 1, 2)};
  files = ResultFilesOf(result);
  ASSERT_TRUE(files.ok());
  ASSERT_EQ(files->size(), 8u);
  EXPECT_EQ((*files)[5].kind, v1::DENSE_CLOUD_PLY);
  EXPECT_EQ((*files)[6].kind, v1::MESH_PLY);
  EXPECT_EQ(files->back().kind, v1::SUMMARY_JSON);
  // Headers as PLY readers expect them, and the payload sizes they announce.
  const std::string& cloud = (*files)[5].bytes;
  EXPECT_THAT(cloud, HasSubstr("element vertex 1\nproperty float x"));
  EXPECT_EQ(cloud.size() - (cloud.find("end_header\n") + 11), 24u);
  const std::string& mesh = (*files)[6].bytes;
  EXPECT_THAT(mesh, HasSubstr("element face 1\nproperty list uchar int vertex_indices\nend_header\n"));
  EXPECT_EQ(mesh.size() - (mesh.find("end_header\n") + 11), 3 * 24u + 13u);
}

}  // namespace
}  // namespace uavrecon::mission
