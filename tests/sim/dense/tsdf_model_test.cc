// The TSDF model fed with stereo depth of rendered views of the reference cylinder from their
// true poses, scored against the scene's ground truth like a mission's map.
#include "sim/dense/tsdf_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <open3d/utility/Parallel.h>

#include "gtest/gtest.h"
#include "sim/dense/stereo_depth.h"
#include "sim/eval/surface_metrics.h"
#include "sim/world/scene.h"
#include "tests/sim/dense/facing_views.h"

namespace uavrecon::dense {
namespace {

struct Views {
  geometry::StereoCameraModel camera;
  std::vector<cv::Mat> depth_m;
  std::vector<Eigen::Isometry3d> T_world_camera;
  std::unique_ptr<world::Scene> scene;
};

// Rings of views around the default scene's cylinder (radius 1 m, 4.5 m tall) 4 m from
// its axis at four heights facing it, and one ring 3 m from it 6 m up pitched 50 degrees down.
const Views& RingViews() {
  static const Views* views = [] {
    auto* v = new Views;
    testing::DefaultSceneCamera made = testing::MakeDefaultSceneCamera();
    v->camera = made.renderer->intrinsics();
    struct Ring { double radius_m, z_m, pitch_deg; int views; };
    int index = 0;
    for (const Ring ring : {Ring{4, 0.8, 0, 16}, Ring{4, 2.0, 0, 16}, Ring{4, 3.2, 0, 16},
                            Ring{4, 4.4, 0, 16}, Ring{3.0, 6.0, 50, 12}}) {
      for (int i = 0; i < ring.views; ++i) {
        const double angle = 2 * M_PI * i / ring.views;
        const Eigen::Vector3d p(ring.radius_m * std::cos(angle), ring.radius_m * std::sin(angle), ring.z_m);
        const testing::FacingView view =
            testing::RenderFacingAxis(*made.renderer, p, ring.pitch_deg * M_PI / 180, index++, false);
        v->depth_m.push_back(
            DepthFromStereo(view.frame.left, view.frame.right, v->camera, StereoDepthOptions{}).value());
        v->T_world_camera.push_back(view.T_world_camera);
      }
    }
    v->scene = std::move(made.scene);  // after the renderer that uses it is gone
    return v;
  }();
  return *views;
}

std::unique_ptr<TsdfModel> FuseAll(const Views& views) {
  auto model = TsdfModel::Create(TsdfOptions{}, views.camera).value();
  for (size_t i = 0; i < views.depth_m.size(); ++i) {
    EXPECT_TRUE(model->Integrate(views.depth_m[i], views.T_world_camera[i]).ok());
  }
  return model;
}

// Recall@0.10 m and precision@0.05 m as a mission scores them, over the object only.
eval::SurfaceScores Score(const Views& views, const std::vector<Eigen::Vector3f>& points) {
  const world::Scene* scene = views.scene.get();
  std::vector<Eigen::Vector3f> object;
  for (const auto& p : points) {
    if (std::hypot(p.x(), p.y()) < 3.0 && p.z() > 0.05) object.push_back(p);
  }
  eval::SurfaceMetrics metrics(scene->SampleSurface(400, 7).points_m,
                               [scene](const Eigen::Vector3d& p) { return scene->DistanceToSurface_m(p); },
                               0.10, 0.05);
  return metrics.Evaluate(object);
}

TEST(TsdfModelTest, FusedStereoDepthCoversTheCylinderWithTrueNeighbours) {
  const Views& views = RingViews();
  const auto start = std::chrono::steady_clock::now();
  const auto model = FuseAll(views);
  const double integrate_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      views.depth_m.size();
  const DenseCloud cloud = model->ExtractCloud();
  const eval::SurfaceScores scores = Score(views, cloud.points_m);
  printf("%zu views (%.1f ms each): %zu points, recall@0.10 %.4f, precision@0.05 %.4f\n",
         views.depth_m.size(), integrate_ms, cloud.points_m.size(), scores.recall, scores.precision);
  EXPECT_GE(scores.recall, 0.97);
  EXPECT_GE(scores.precision, 0.90);
  ASSERT_EQ(cloud.normals.size(), cloud.points_m.size());
}

TEST(TsdfModelTest, MeshLiesOnTheSurfaceWithOutwardNormals) {
  const Views& views = RingViews();
  const auto model = FuseAll(views);
  const DenseMesh mesh = model->ExtractMesh();
  ASSERT_GT(mesh.triangles.size(), 10000u);
  ASSERT_EQ(mesh.normals.size(), mesh.vertices_m.size());
  std::vector<double> distances;
  int wall = 0, outward = 0, wall_triangles = 0, outward_winding = 0;
  for (const auto& v : mesh.vertices_m) distances.push_back(views.scene->DistanceToSurface_m(v.cast<double>()));
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  for (size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    const Eigen::Vector3f& v = mesh.vertices_m[i];
    if (std::hypot(v.x(), v.y()) < 0.8 || v.z() < 0.3 || v.z() > 4.2) continue;  // wall only
    ++wall;
    if (mesh.normals[i].dot(Eigen::Vector3f(v.x(), v.y(), 0).normalized()) > 0.5) ++outward;
  }
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f a = mesh.vertices_m[t[0]], b = mesh.vertices_m[t[1]], c = mesh.vertices_m[t[2]];
    const Eigen::Vector3f centre = (a + b + c) / 3;
    if (std::hypot(centre.x(), centre.y()) < 0.8 || centre.z() < 0.3 || centre.z() > 4.2) continue;
    ++wall_triangles;
    if ((b - a).cross(c - a).dot(Eigen::Vector3f(centre.x(), centre.y(), 0)) > 0) ++outward_winding;
  }
  printf("mesh: %zu vertices, %zu triangles, median distance %.4f m, wall normals outward %d/%d, "
         "counter-clockwise from outside %d/%d\n", mesh.vertices_m.size(), mesh.triangles.size(),
         distances[distances.size() / 2], outward, wall, outward_winding, wall_triangles);
  EXPECT_LT(distances[distances.size() / 2], 0.01);
  EXPECT_GT(outward, 0.95 * wall);
  EXPECT_GT(outward_winding, 0.95 * wall_triangles);
}

// Issue 17's reference test: the renderer's true depth fused at the true poses reproduces the
// analytic cylinder (radius 1 m) within a voxel (2 cm) at every wall vertex of the mesh.
TEST(TsdfModelTest, TrueDepthAtTruePosesReproducesTheCylinderWithinAVoxel) {
  testing::DefaultSceneCamera made = testing::MakeDefaultSceneCamera();
  const TsdfOptions options;
  auto model = TsdfModel::Create(options, made.renderer->intrinsics()).value();
  int index = 0;
  for (const double z_m : {1.0, 2.2, 3.4}) {
    for (int i = 0; i < 12; ++i) {
      const double angle = 2 * M_PI * i / 12;
      testing::FacingView view = testing::RenderFacingAxis(
          *made.renderer, Eigen::Vector3d(4 * std::cos(angle), 4 * std::sin(angle), z_m), 0.0, index++, true);
      cv::Mat depth_m = view.frame.left_depth_m.clone();
      // The object and the ground near it only (sky and far ground carry no depth to fuse).
      depth_m.setTo(0.0f, ~(depth_m < 4.4f));
      ASSERT_TRUE(model->Integrate(depth_m, view.T_world_camera).ok());
    }
  }
  const DenseMesh mesh = model->ExtractMesh();
  std::vector<double> radial_error_m;
  for (const auto& v : mesh.vertices_m) {
    const double r = std::hypot(v.x(), v.y());
    if (r < 2.0 && v.z() > 0.3 && v.z() < 4.2) radial_error_m.push_back(std::abs(r - 1.0));
  }
  ASSERT_GT(radial_error_m.size(), 10000u);
  std::sort(radial_error_m.begin(), radial_error_m.end());
  const double median_m = radial_error_m[radial_error_m.size() / 2];
  printf("true depth: %zu wall vertices, radial error median %.4f m, max %.4f m\n", radial_error_m.size(),
         median_m, radial_error_m.back());
  EXPECT_LT(median_m, options.voxel_size_m / 4);
  EXPECT_LT(radial_error_m.back(), options.voxel_size_m);
}

TEST(TsdfModelTest, SameDepthAndPosesGiveTheSameCloudBitForBit) {
  const Views& views = RingViews();
  auto a = TsdfModel::Create(TsdfOptions{}, views.camera).value();
  auto b = TsdfModel::Create(TsdfOptions{}, views.camera).value();
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(a->Integrate(views.depth_m[i], views.T_world_camera[i]).ok());
    ASSERT_TRUE(b->Integrate(views.depth_m[i], views.T_world_camera[i]).ok());
  }
  const DenseCloud ca = a->ExtractCloud(), cb = b->ExtractCloud();
  ASSERT_EQ(ca.points_m.size(), cb.points_m.size());
  ASSERT_GT(ca.points_m.size(), 1000u);
  for (size_t i = 0; i < ca.points_m.size(); ++i) ASSERT_EQ(ca.points_m[i], cb.points_m[i]) << i;
}

// ExtractPoints is Open3D's extraction without the normals: the same points, bit for bit and
// in order, after few views (a ragged surface, many volume-unit borders) and after all.
TEST(TsdfModelTest, ExtractPointsGivesTheCloudsPointsBitForBit) {
  const Views& views = RingViews();
  auto model = TsdfModel::Create(TsdfOptions{}, views.camera).value();
  EXPECT_TRUE(model->ExtractPoints().empty());
  for (size_t i = 0; i < views.depth_m.size(); ++i) {
    ASSERT_TRUE(model->Integrate(views.depth_m[i], views.T_world_camera[i]).ok());
    if (i != 2 && i + 1 != views.depth_m.size()) continue;
    const DenseCloud cloud = model->ExtractCloud();
    const std::vector<Eigen::Vector3f> points = model->ExtractPoints();
    ASSERT_GT(points.size(), 1000u) << "after view " << i;
    ASSERT_EQ(points.size(), cloud.points_m.size()) << "after view " << i;
    for (size_t k = 0; k < points.size(); ++k) ASSERT_EQ(points[k], cloud.points_m[k]) << "after view " << i << ", point " << k;
  }
}

// TakeSurface (the voxels moved into Open3D's form once) gives ExtractCloud's and
// ExtractMesh's values, bit for bit, and nothing before the first fusion; then leaves an empty
// model that fuses as a new one does.
TEST(TsdfModelTest, TakeSurfaceGivesTheCloudAndTheMeshBitForBit) {
  const Views& views = RingViews();
  auto model = TsdfModel::Create(TsdfOptions{}, views.camera).value();
  const DenseSurface empty = model->TakeSurface();
  EXPECT_TRUE(empty.cloud.points_m.empty() && empty.mesh.triangles.empty());
  for (int i = 0; i < 6; ++i) ASSERT_TRUE(model->Integrate(views.depth_m[i], views.T_world_camera[i]).ok());
  const DenseCloud cloud = model->ExtractCloud();
  const DenseMesh mesh = model->ExtractMesh();
  ASSERT_GT(cloud.points_m.size(), 1000u);
  ASSERT_GT(mesh.triangles.size(), 1000u);
  const DenseSurface taken = model->TakeSurface();
  EXPECT_EQ(taken.cloud.points_m, cloud.points_m);
  EXPECT_EQ(taken.cloud.normals, cloud.normals);
  EXPECT_EQ(taken.mesh.vertices_m, mesh.vertices_m);
  EXPECT_EQ(taken.mesh.normals, mesh.normals);
  EXPECT_EQ(taken.mesh.triangles, mesh.triangles);
  EXPECT_EQ(model->integrated_frames(), 0);
  EXPECT_TRUE(model->ExtractPoints().empty());
  auto fresh = TsdfModel::Create(TsdfOptions{}, views.camera).value();
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(model->Integrate(views.depth_m[i], views.T_world_camera[i]).ok());
    ASSERT_TRUE(fresh->Integrate(views.depth_m[i], views.T_world_camera[i]).ok());
  }
  EXPECT_EQ(model->ExtractPoints(), fresh->ExtractPoints());
}

// Open3D sizes its OpenMP loops by EstimateMaxThreads(): after a fusion it must say one
// thread on the fusing thread, so a mission keeps to its core.
TEST(TsdfModelTest, OpenThreeDLoopsRunOnTheCallingThreadOnly) {
  const Views& views = RingViews();
  auto model = TsdfModel::Create(TsdfOptions{}, views.camera).value();
  ASSERT_TRUE(model->Integrate(views.depth_m[0], views.T_world_camera[0]).ok());
  EXPECT_EQ(open3d::utility::EstimateMaxThreads(), 1);
}

TEST(TsdfModelTest, RejectsBadOptionsDepthAndPosesNamingTheField) {
  const Views& views = RingViews();
  TsdfOptions options;
  options.truncation_m = options.voxel_size_m;
  auto bad = TsdfModel::Create(options, views.camera);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("truncation_m"), std::string::npos);
  options = TsdfOptions{};
  options.voxel_size_m = 0;
  EXPECT_NE(ValidateTsdfOptions(options).message().find("voxel_size_m = 0"), std::string::npos);

  auto model = TsdfModel::Create(TsdfOptions{}, views.camera).value();
  EXPECT_TRUE(model->ExtractCloud().points_m.empty());
  EXPECT_TRUE(model->ExtractMesh().triangles.empty());
  const cv::Mat wrong_type(views.camera.height_px, views.camera.width_px, CV_8UC1, cv::Scalar(1));
  EXPECT_FALSE(model->Integrate(wrong_type, views.T_world_camera[0]).ok());
  const cv::Mat wrong_size(10, 10, CV_32FC1, cv::Scalar(1.0f));
  const absl::Status status = model->Integrate(wrong_size, views.T_world_camera[0]);
  EXPECT_NE(status.message().find("10x10"), std::string::npos);
  Eigen::Isometry3d nan_pose = views.T_world_camera[0];
  nan_pose.translation().x() = std::nan("");
  EXPECT_FALSE(model->Integrate(views.depth_m[0], nan_pose).ok());
  // Corrupted depth (one NaN, one negative value) and an empty map are refused, not fused.
  cv::Mat corrupted = views.depth_m[0].clone();
  corrupted.at<float>(7, 9) = std::nanf("");
  const absl::Status nan_depth = model->Integrate(corrupted, views.T_world_camera[0]);
  EXPECT_NE(nan_depth.message().find("corrupted depth map: pixel (9, 7)"), std::string::npos) << nan_depth;
  corrupted = views.depth_m[0].clone();
  corrupted.at<float>(0, 0) = -1.0f;
  EXPECT_FALSE(model->Integrate(corrupted, views.T_world_camera[0]).ok());
  const cv::Mat empty(views.camera.height_px, views.camera.width_px, CV_32FC1, cv::Scalar(0.0f));
  const absl::Status no_depth = model->Integrate(empty, views.T_world_camera[0]);
  EXPECT_NE(no_depth.message().find("empty depth map"), std::string::npos) << no_depth;
  EXPECT_EQ(model->integrated_frames(), 0);
  EXPECT_TRUE(model->ExtractCloud().points_m.empty());
  ASSERT_TRUE(model->Integrate(views.depth_m[0], views.T_world_camera[0]).ok());
  EXPECT_EQ(model->integrated_frames(), 1);
}

}  // namespace
}  // namespace uavrecon::dense
