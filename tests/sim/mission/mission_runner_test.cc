// A short mission end to end: the initial helix plus one NBV round in under a minute of sim
// time, at 320x240 to keep the suite quick.
#include "sim/mission/mission_runner.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/io/PointCloudIO.h>
#include <open3d/io/TriangleMeshIO.h>
#include <pcl/PolygonMesh.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/eval/surface_metrics.h"
#include "sim/mission/cloud_evaluation.h"
#include "sim/mission/result_files.h"
#include "sim/spec/defaults.h"
#include "tests/sim/mission/expect_same_results.h"
#include "tests/sim/mission/short_mission.h"

namespace uavrecon::mission {
namespace {

namespace v1 = uavrecon::v1;
using ::testing::HasSubstr;

class RecordingObserver : public MissionObserver {
 public:
  void OnEvent(const v1::MissionEvent& event) override { events.push_back(event); }
  std::vector<v1::MissionEvent> events;
};

class CancellingObserver : public MissionObserver {
 public:
  explicit CancellingObserver(CancelToken* token) : token_(token) {}
  void OnEvent(const v1::MissionEvent& event) override {
    if (event.has_metrics() && event.sim_time_s() >= 3.0) token_->Cancel();
  }

 private:
  CancelToken* token_;
};

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

class MissionRunnerTest : public ::testing::Test {
 protected:
  // One mission shared by the checks on files, metrics and events (it takes a while).
  static void SetUpTestSuite() {
    observer_ = new RecordingObserver;
    auto result = RunMission(ShortMission(), {}, observer_, nullptr);
    ASSERT_TRUE(result.ok()) << result.status();
    result_ = new MissionResult(std::move(*result));
    dir_ = new std::filesystem::path(std::filesystem::path(::testing::TempDir()) / "short_mission");
    ASSERT_TRUE(WriteResultDirectory(*dir_, *result_).ok());
  }
  static void TearDownTestSuite() {
    delete observer_;
    delete result_;
    delete dir_;
  }
  static RecordingObserver* observer_;
  static MissionResult* result_;
  static std::filesystem::path* dir_;
};
RecordingObserver* MissionRunnerTest::observer_ = nullptr;
MissionResult* MissionRunnerTest::result_ = nullptr;
std::filesystem::path* MissionRunnerTest::dir_ = nullptr;

TEST_F(MissionRunnerTest, SucceedsWithinTheSimTimeWithAnNbvRound) {
  ASSERT_NE(result_, nullptr);
  EXPECT_EQ(result_->state, v1::Mission::SUCCEEDED) << result_->error;
  EXPECT_LE(result_->summary.sim_time_s(), 60.0 + 1e-9);
  EXPECT_GE(result_->nbv_plans.size(), 1u);
  EXPECT_GT(result_->summary.map_points(), 300);
}

// The dense model (spec.dense, on by default) beside the sparse map, from SLAM's poses.
TEST_F(MissionRunnerTest, DenseModelIsScoredBesideTheSparseMap) {
  ASSERT_NE(result_, nullptr);
  const v1::MissionSummary& s = result_->summary;
  EXPECT_GT(s.dense_keyframes(), 5);
  EXPECT_EQ(s.dense_points(), static_cast<int64_t>(result_->dense_cloud.points_m.size()));
  EXPECT_EQ(s.mesh_triangles(), static_cast<int64_t>(result_->dense_mesh.triangles.size()));
  EXPECT_GT(s.dense_points(), s.map_points());
  EXPECT_GT(s.dense_recall(), s.recall());
  EXPECT_GT(s.dense_precision(), 0.8);
  EXPECT_GT(s.stage_ms_per_frame().dense_ms(), 0.0);
}

// Issue 17: the dense model is scored into the metrics every dense.metrics_period_s of sim
// time (the first tick at or after each multiple); the samples in between carry those scores.
TEST_F(MissionRunnerTest, DenseModelIsScoredIntoTheMetricsEveryPeriod) {
  ASSERT_NE(result_, nullptr);
  const double period_s = ShortMission().dense().metrics_period_s();
  ASSERT_GT(period_s, 0.0);
  ASSERT_GT(result_->summary.sim_time_s(), period_s);
  std::map<int64_t, std::vector<const v1::MetricsSample*>> by_period;
  for (const auto& sample : result_->metrics) {
    by_period[static_cast<int64_t>(std::floor(sample.sim_time_s() / period_s + 1e-9))].push_back(&sample);
  }
  ASSERT_GE(by_period.size(), 2u);
  for (const auto& [period, samples] : by_period) {
    for (const v1::MetricsSample* s : samples) {
      EXPECT_EQ(s->dense_points(), samples.front()->dense_points()) << s->sim_time_s();
      EXPECT_EQ(s->dense_recall(), samples.front()->dense_recall()) << s->sim_time_s();
    }
    // The first sample (t = 1 s) already has the take-off's keyframes fused.
    EXPECT_GT(samples.front()->dense_points(), 0) << samples.front()->sim_time_s();
    EXPECT_GT(samples.front()->dense_recall(), samples.front()->recall()) << samples.front()->sim_time_s();
  }
  EXPECT_GT(by_period.rbegin()->second.front()->dense_points(), by_period.begin()->second.front()->dense_points());
  EXPECT_THAT(ReadFile(*dir_ / "metrics.csv"), HasSubstr(",dense_points,dense_recall,dense_precision,dense_f_score\n"));
}

// planner.map_source DENSE (issue 17): the same strategy plans on the dense model's points,
// refreshed every planner.dense_map_period_s, while the metrics still score the sparse map.
TEST(MissionMapSourceTest, DenseMapSourcePlansOnTheDenseModel) {
  v1::MissionSpec spec = ShortMission();
  spec.mutable_planner()->set_map_source(v1::DENSE);
  auto result = RunMission(spec, {}, nullptr, nullptr);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->state, v1::Mission::SUCCEEDED) << result->error;
  ASSERT_FALSE(result->nbv_plans.empty());
  // The first plan was made from a dense cloud (every point counts once): many times the
  // sparse map's points at the end of the mission.
  EXPECT_GT(result->nbv_plans.front().map_points(), 5 * result->summary.map_points());
  EXPECT_LT(result->metrics.back().map_points(), result->nbv_plans.front().map_points());  // sparse
  EXPECT_GT(result->summary.dense_recall(), result->summary.recall());
}

// Open3D and PCL (and so their users) read both files unchanged.
TEST_F(MissionRunnerTest, DenseFilesAreReadableByOpen3DAndPcl) {
  ASSERT_NE(result_, nullptr);
  open3d::geometry::PointCloud cloud;
  ASSERT_TRUE(open3d::io::ReadPointCloud((*dir_ / "dense_cloud.ply").string(), cloud));
  ASSERT_EQ(cloud.points_.size(), result_->dense_cloud.points_m.size());
  ASSERT_TRUE(cloud.HasNormals());
  ASSERT_FALSE(cloud.points_.empty());
  EXPECT_EQ(cloud.points_[0].cast<float>(), result_->dense_cloud.points_m[0]);
  open3d::geometry::TriangleMesh mesh;
  ASSERT_TRUE(open3d::io::ReadTriangleMesh((*dir_ / "mesh.ply").string(), mesh));
  EXPECT_EQ(mesh.vertices_.size(), result_->dense_mesh.vertices_m.size());
  ASSERT_EQ(mesh.triangles_.size(), result_->dense_mesh.triangles.size());
  EXPECT_EQ(mesh.triangles_.back(), result_->dense_mesh.triangles.back());
  pcl::PointCloud<pcl::PointNormal> pcl_cloud;
  ASSERT_EQ(pcl::io::loadPLYFile((*dir_ / "dense_cloud.ply").string(), pcl_cloud), 0);
  ASSERT_EQ(pcl_cloud.size(), result_->dense_cloud.points_m.size());
  EXPECT_EQ(pcl_cloud[0].getVector3fMap(), result_->dense_cloud.points_m[0]);
  EXPECT_EQ(pcl_cloud[0].getNormalVector3fMap(), result_->dense_cloud.normals[0]);
  pcl::PolygonMesh pcl_mesh;
  ASSERT_EQ(pcl::io::loadPLYFile((*dir_ / "mesh.ply").string(), pcl_mesh), 0);
  ASSERT_EQ(pcl_mesh.polygons.size(), result_->dense_mesh.triangles.size());
  const Eigen::Vector3i& last = result_->dense_mesh.triangles.back();
  EXPECT_EQ(pcl_mesh.polygons.back().vertices,
            (std::vector<pcl::index_t>{static_cast<pcl::index_t>(last.x()), static_cast<pcl::index_t>(last.y()),
                                       static_cast<pcl::index_t>(last.z())}));
}

TEST_F(MissionRunnerTest, FilesAreWrittenAndParseable) {
  ASSERT_NE(result_, nullptr);
  auto cloud = ReadPlyCloud(*dir_ / "cloud.ply");
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  ASSERT_EQ(cloud->size(), result_->cloud.size());
  for (size_t i = 0; i < cloud->size(); ++i) {
    EXPECT_EQ((*cloud)[i].position_m, result_->cloud[i].position_m);
    EXPECT_EQ((*cloud)[i].observations, result_->cloud[i].observations);
  }
  for (const char* name : {"trajectory_true.tum", "trajectory_est.tum"}) {
    std::istringstream lines(ReadFile(*dir_ / name));
    std::string line;
    int rows = 0;
    while (std::getline(lines, line)) {
      double values[8];
      std::istringstream fields(line);
      for (double& v : values) ASSERT_TRUE(fields >> v) << name << ": " << line;
      EXPECT_NEAR(values[4] * values[4] + values[5] * values[5] + values[6] * values[6] + values[7] * values[7], 1.0, 1e-6);
      ++rows;
    }
    EXPECT_GT(rows, 100) << name;
  }
  const std::string csv = ReadFile(*dir_ / "metrics.csv");
  EXPECT_EQ(csv.rfind("sim_time_s,map_points,recall", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(result_->metrics.size()) + 1);
  EXPECT_THAT(ReadFile(*dir_ / "summary.json"), HasSubstr("\"termination_reason\""));
}

TEST_F(MissionRunnerTest, MetricsAreMonotoneInTimeAndRecallRises) {
  ASSERT_NE(result_, nullptr);
  ASSERT_GT(result_->metrics.size(), 30u);
  for (size_t i = 1; i < result_->metrics.size(); ++i) {
    EXPECT_GT(result_->metrics[i].sim_time_s(), result_->metrics[i - 1].sim_time_s());
  }
  EXPECT_GT(result_->metrics.back().recall(), result_->metrics.front().recall() + 0.05);
}

TEST_F(MissionRunnerTest, EventsArriveInOrder) {
  ASSERT_NE(observer_, nullptr);
  const auto& events = observer_->events;
  ASSERT_GT(events.size(), 10u);
  EXPECT_TRUE(events.front().has_state_change());
  EXPECT_EQ(events.front().state_change().state(), v1::Mission::RUNNING);
  EXPECT_TRUE(events.back().has_completion());
  for (size_t i = 1; i < events.size(); ++i) {
    EXPECT_EQ(events[i].sequence(), events[i - 1].sequence() + 1);
    EXPECT_GE(events[i].sim_time_s(), events[i - 1].sim_time_s());
  }
  int plans = 0;
  for (const auto& e : events) plans += e.has_nbv_plan();
  EXPECT_EQ(plans, static_cast<int>(result_->nbv_plans.size()));
}

TEST_F(MissionRunnerTest, SameSpecGivesTheSameBytes) {
  ASSERT_NE(result_, nullptr);
  auto again = RunMission(ShortMission(), {}, nullptr, nullptr);
  ASSERT_TRUE(again.ok());
  ExpectSameResultFiles(*result_, *again);
}

TEST_F(MissionRunnerTest, CloudEvaluationRescoresTheFinalCloudAsTheSummary) {
  ASSERT_NE(result_, nullptr);
  const v1::MissionSpec spec = ShortMission();
  auto scene = world::Scene::Create(spec.scene(), spec.seed(), {});
  ASSERT_TRUE(scene.ok());
  const world::SurfaceSamples truth = MissionGroundTruth(spec, **scene);
  std::vector<Eigen::Vector3f> cropped;
  CropForEvaluation(result_->cloud, spec.planner(), &cropped);
  const eval::SurfaceScores scores =
      MissionSurfaceMetrics(spec, **scene, truth.points_m)->Evaluate(cropped);
  EXPECT_EQ(scores.recall, result_->summary.recall());
  EXPECT_EQ(scores.precision, result_->summary.precision());
  EXPECT_LT(cropped.size(), result_->cloud.size());  // the ground's points are cropped
}

TEST_F(MissionRunnerTest, TwoThreadsGiveTheSameBytesAsOne) {
  ASSERT_NE(result_, nullptr);
  RunOptions options;
  options.threads = 2;
  auto pipelined = RunMission(ShortMission(), options, nullptr, nullptr);
  ASSERT_TRUE(pipelined.ok()) << pipelined.status();
  // The dense model is fused beside the pipeline with two threads (dense_lane_), in order.
  ASSERT_GT(result_->summary.dense_keyframes(), 0);
  EXPECT_EQ(pipelined->summary.dense_keyframes(), result_->summary.dense_keyframes());
  ExpectSameResultFiles(*result_, *pipelined);
  EXPECT_EQ(pipelined->summary.sim_time_s(), result_->summary.sim_time_s());
  EXPECT_EQ(pipelined->summary.path_length_m(), result_->summary.path_length_m());
  EXPECT_EQ(pipelined->summary.energy_j(), result_->summary.energy_j());
  EXPECT_EQ(pipelined->summary.keyframes(), result_->summary.keyframes());
}

TEST(MissionRunnerStopTest, CancellationStopsWithinACameraPeriod) {
  CancelToken token;
  CancellingObserver observer(&token);
  auto result = RunMission(ShortMission(), {}, &observer, &token);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->state, v1::Mission::CANCELLED);
  EXPECT_EQ(result->summary.termination_reason(), v1::CANCELLED_BY_USER);
  // Cancelled at the 3 s metrics sample; stopped at the next camera frame (0.1 s).
  EXPECT_LE(result->summary.sim_time_s(), 3.0 + 0.1 + 1e-9);
  EXPECT_FALSE(result->cloud.empty());  // what was built is kept
}

// Issue 22: cancel took 40 s with a dense ground truth, which was sampled before the first
// camera frame looked at the token. Set-up now looks between its stages.
TEST(MissionRunnerStopTest, CancellationIsSeenDuringSetUp) {
  class RecordingObserver : public MissionObserver {
   public:
    void OnEvent(const v1::MissionEvent& event) override { events.push_back(event); }
    std::vector<v1::MissionEvent> events;
  };
  v1::MissionSpec dense = ShortMission();
  dense.mutable_eval()->set_ground_truth_density_per_m2(100000);  // 2e6 samples: seconds to sample
  CancelToken token;
  token.Cancel();
  RecordingObserver observer;
  auto result = RunMission(dense, {}, &observer, &token);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->state, v1::Mission::CANCELLED);
  EXPECT_EQ(result->summary.termination_reason(), v1::CANCELLED_BY_USER);
  EXPECT_THAT(result->error, ::testing::HasSubstr("cancelled during set-up"));
  EXPECT_TRUE(result->true_trajectory.empty());
  EXPECT_TRUE(observer.events.empty());  // it never started flying
}

TEST(MissionRunnerStopTest, WindIntoTheObjectEndsInACollision) {
  v1::MissionSpec spec = ShortMission();
  // A weak vehicle with a large drag area in a 25 m/s wind blowing towards the object.
  spec.mutable_vehicle()->set_max_rotor_thrust_n(4.8);
  spec.mutable_vehicle()->set_linear_drag_n_s_m(2.0);
  spec.mutable_vehicle()->mutable_wind()->mutable_constant_velocity_m_s()->set_x(-25.0);
  auto result = RunMission(spec, {}, nullptr, nullptr);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->state, v1::Mission::FAILED);
  EXPECT_EQ(result->summary.termination_reason(), v1::COLLISION);
  ASSERT_EQ(result->summary.collisions_size(), 1);
  const auto& c = result->summary.collisions(0);
  // The contact is on the cylinder's wall facing the wind.
  EXPECT_NEAR(std::hypot(c.contact_point_m().x(), c.contact_point_m().y()), 1.0, 0.02);
  EXPECT_GT(c.contact_point_m().x(), 0.5);
  EXPECT_THAT(result->error, HasSubstr("collision with the object"));
}

// The pipeline (threads = 2) ends the way the single thread does on each kind of stop.
TEST(MissionRunnerPipelineTest, CancellationCollisionAndSlamLostEndAsWithOneThread) {
  RunOptions two;
  two.threads = 2;
  {
    CancelToken token;
    CancellingObserver observer(&token);
    auto result = RunMission(ShortMission(), two, &observer, &token);
    ASSERT_TRUE(result.ok());
    EXPECT_EQ(result->state, v1::Mission::CANCELLED);
    EXPECT_LE(result->summary.sim_time_s(), 3.0 + 0.1 + 1e-9);
    EXPECT_FALSE(result->cloud.empty());
  }
  {
    v1::MissionSpec spec = ShortMission();
    spec.mutable_vehicle()->set_max_rotor_thrust_n(4.8);
    spec.mutable_vehicle()->set_linear_drag_n_s_m(2.0);
    spec.mutable_vehicle()->mutable_wind()->mutable_constant_velocity_m_s()->set_x(-25.0);
    auto one = RunMission(spec, {}, nullptr, nullptr);
    auto pipelined = RunMission(spec, two, nullptr, nullptr);
    ASSERT_TRUE(one.ok() && pipelined.ok());
    EXPECT_EQ(pipelined->summary.termination_reason(), v1::COLLISION);
    EXPECT_EQ(pipelined->summary.sim_time_s(), one->summary.sim_time_s());
    EXPECT_EQ(pipelined->error, one->error);
    EXPECT_EQ(PlyBytes(pipelined->cloud), PlyBytes(one->cloud));
  }
  {
    // Glass with nothing else in view: SLAM loses track within seconds.
    v1::MissionSpec spec = ShortMission();
    spec.mutable_scene()->mutable_texture()->set_kind(v1::GLASS);
    spec.mutable_scene()->mutable_ground()->set_enabled(false);
    auto one = RunMission(spec, {}, nullptr, nullptr);
    auto pipelined = RunMission(spec, two, nullptr, nullptr);
    ASSERT_TRUE(one.ok() && pipelined.ok());
    ASSERT_EQ(one->summary.termination_reason(), v1::SLAM_LOST);
    EXPECT_EQ(pipelined->summary.termination_reason(), v1::SLAM_LOST);
    // The same frame fails and is acted on at the same point (the next frame, in both modes):
    // the flight too is the same.
    EXPECT_EQ(pipelined->summary.sim_time_s(), one->summary.sim_time_s());
    EXPECT_EQ(pipelined->error, one->error);
    EXPECT_EQ(TumBytes(pipelined->estimated_trajectory), TumBytes(one->estimated_trajectory));
    EXPECT_EQ(TumBytes(pipelined->true_trajectory), TumBytes(one->true_trajectory));
    EXPECT_EQ(pipelined->summary.path_length_m(), one->summary.path_length_m());
    EXPECT_EQ(pipelined->summary.energy_j(), one->summary.energy_j());
  }
}

TEST(MissionRunnerPipelineTest, ThreadCountOtherThanOneOrTwoIsRefused) {
  RunOptions options;
  options.threads = 3;
  auto result = RunMission(ShortMission(), options, nullptr, nullptr);
  EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(result.status().message()), HasSubstr("threads must be 1 or 2, got 3"));
}

TEST(MissionRunnerStopTest, InvalidSpecIsRefusedBeforeFlying) {
  v1::MissionSpec spec = ShortMission();
  spec.mutable_planner()->set_voxel_resolution_m(-1);
  auto result = RunMission(spec, {}, nullptr, nullptr);
  EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(result.status().message()), HasSubstr("planner.voxel_resolution_m"));
}

}  // namespace
}  // namespace uavrecon::mission
