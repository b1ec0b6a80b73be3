// The mission's dense mapper: keyframe pairs in, the fusion region, and re-fusion from moved
// poses, on rendered views of the reference scene.
#include "sim/dense/dense_mapper.h"

#include <cmath>
#include <memory>
#include <vector>

#include "gtest/gtest.h"
#include "sim/spec/defaults.h"
#include "tests/sim/dense/facing_views.h"

namespace uavrecon::dense {
namespace {

struct Keyframes {
  geometry::StereoCameraModel camera;
  std::vector<camera::StereoFrame> frames;
  std::vector<Eigen::Isometry3d> T_world_camera;
};

// Eight views 4 m from the cylinder's axis at 2 m height, 45 degrees apart, facing it.
const Keyframes& Ring() {
  static const Keyframes* ring = [] {
    auto* k = new Keyframes;
    const testing::DefaultSceneCamera made = testing::MakeDefaultSceneCamera();
    k->camera = made.renderer->intrinsics();
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d p(4 * std::cos(i * M_PI / 4), 4 * std::sin(i * M_PI / 4), 2.0);
      testing::FacingView view = testing::RenderFacingAxis(*made.renderer, p, 0.0, i, false);
      k->frames.push_back(std::move(view.frame));
      k->T_world_camera.push_back(view.T_world_camera);
    }
    return k;
  }();
  return *ring;
}

std::unique_ptr<DenseMapper> Fused(const uavrecon::v1::DenseSpec& spec, const FusionRegion& region) {
  const Keyframes& ring = Ring();
  auto mapper = DenseMapper::Create(spec, ring.camera, region).value();
  for (size_t i = 0; i < ring.frames.size(); ++i) {
    EXPECT_TRUE(mapper->AddKeyFrame(0.1 * i, ring.frames[i].left, ring.frames[i].right, ring.T_world_camera[i]).ok());
  }
  return mapper;
}

TEST(DenseMapperTest, OnlyTheFusionRegionIsModelled) {
  FusionRegion region;
  region.radius_m = 3.5;
  region.min_z_m = 0.05;
  region.max_z_m = 20;
  const DenseCloud all = Fused(spec::DefaultMissionSpec().dense(), FusionRegion{})->ExtractCloud();
  const DenseCloud inside = Fused(spec::DefaultMissionSpec().dense(), region)->ExtractCloud();
  int ground = 0;
  for (const auto& p : all.points_m) ground += p.z() < 0.03 ? 1 : 0;
  EXPECT_GT(ground, 1000);  // the gravel between the views and the object
  for (const auto& p : inside.points_m) {
    // Within a voxel or two of the region: the surface of a voxel block at its edge.
    EXPECT_LT(std::hypot(p.x(), p.y()), region.radius_m + 0.1);
    EXPECT_GT(p.z(), region.min_z_m - 0.1);
  }
  EXPECT_LT(inside.points_m.size(), all.points_m.size());
}

double MeanHeight_m(const DenseCloud& cloud) {
  double sum = 0;
  for (const auto& p : cloud.points_m) sum += p.z();
  return cloud.points_m.empty() ? 0.0 : sum / cloud.points_m.size();
}

TEST(DenseMapperTest, RefusionUsesTheFinalPosesOnlyWhenAskedTo) {
  uavrecon::v1::DenseSpec spec = spec::DefaultMissionSpec().dense();
  const Keyframes& ring = Ring();
  const auto raised = [&ring](double t_s) -> std::optional<Eigen::Isometry3d> {
    Eigen::Isometry3d T = ring.T_world_camera[static_cast<int>(std::lround(t_s / 0.1))];
    T.translation().z() += 0.1;
    return T;
  };
  const DenseCloud before = Fused(spec, FusionRegion{})->ExtractCloud();
  auto off = Fused(spec, FusionRegion{});
  off->Refuse(raised);  // refuse_at_end is off by default: nothing happens
  EXPECT_EQ(off->ExtractCloud().points_m, before.points_m);

  spec.set_refuse_at_end(true);
  auto on = Fused(spec, FusionRegion{});
  on->Refuse(raised);  // every keyframe 10 cm higher: the whole model rises with them
  EXPECT_NEAR(MeanHeight_m(on->ExtractCloud()) - MeanHeight_m(before), 0.1, 0.005);
  on->Refuse([](double) { return std::nullopt; });  // all culled: each keeps its last pose
  EXPECT_NEAR(MeanHeight_m(on->ExtractCloud()) - MeanHeight_m(before), 0.1, 0.005);
  EXPECT_EQ(on->keyframes(), 8);
}

TEST(DenseMapperTest, RefusesPairsThatAreNotTheCamerasImages) {
  const Keyframes& ring = Ring();
  auto mapper = DenseMapper::Create(spec::DefaultMissionSpec().dense(), ring.camera).value();
  const cv::Mat small(10, 10, CV_8UC1, cv::Scalar(0));
  EXPECT_FALSE(mapper->AddKeyFrame(0, small, small, ring.T_world_camera[0]).ok());
  EXPECT_EQ(mapper->keyframes(), 0);
  uavrecon::v1::DenseSpec bad = spec::DefaultMissionSpec().dense();
  bad.set_block_size_px(4);
  EXPECT_FALSE(DenseMapper::Create(bad, ring.camera).ok());
}

// The mission makes a keyframe's depth ahead of its pose while SLAM maps: StereoDepth then
// AddKeyFrameDepth must build the model AddKeyFrame builds, point for point.
TEST(DenseMapperTest, DepthMadeAheadGivesTheSameModel) {
  const Keyframes& ring = Ring();
  const auto spec = spec::DefaultMissionSpec().dense();
  const std::unique_ptr<DenseMapper> whole = Fused(spec, FusionRegion{});
  auto ahead = DenseMapper::Create(spec, ring.camera).value();
  for (size_t i = 0; i < ring.frames.size(); ++i) {
    absl::StatusOr<cv::Mat> depth = ahead->StereoDepth(ring.frames[i].left, ring.frames[i].right);
    ASSERT_TRUE(depth.ok());
    cv::Mat whole_depth;
    ASSERT_TRUE(ahead->AddKeyFrameDepth(0.1 * i, *std::move(depth), ring.T_world_camera[i], &whole_depth).ok());
    EXPECT_FALSE(whole_depth.empty());
  }
  EXPECT_EQ(ahead->keyframes(), whole->keyframes());
  const std::vector<Eigen::Vector3f> expected = whole->ExtractPoints(), got = ahead->ExtractPoints();
  ASSERT_EQ(got.size(), expected.size());
  ASSERT_GT(got.size(), 1000u);
  for (size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], expected[i]) << i;
  EXPECT_FALSE(ahead->AddKeyFrameDepth(0, cv::Mat(10, 10, CV_32FC1, cv::Scalar(1)), ring.T_world_camera[0]).ok());
}

// A keyframe whose depth all lands outside the region (here a region far from the object)
// is not fused or counted: an empty depth map is never integrated.
TEST(DenseMapperTest, APairWithNoDepthInTheRegionIsSkipped) {
  const Keyframes& ring = Ring();
  FusionRegion elsewhere;
  elsewhere.min_z_m = 50;
  elsewhere.max_z_m = 60;
  auto mapper = DenseMapper::Create(spec::DefaultMissionSpec().dense(), ring.camera, elsewhere).value();
  ASSERT_TRUE(mapper->AddKeyFrame(0, ring.frames[0].left, ring.frames[0].right, ring.T_world_camera[0]).ok());
  EXPECT_EQ(mapper->keyframes(), 0);
  EXPECT_TRUE(mapper->ExtractCloud().points_m.empty());
}

}  // namespace
}  // namespace uavrecon::dense
