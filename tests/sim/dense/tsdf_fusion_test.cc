// FuseDepth against Open3D's own ScalableTSDFVolume::Integrate: after the same stereo depth
// maps from the same poses, our blocks (and the Open3D volume made from them) hold the same
// units in the same map order, and every voxel's tsdf and weight are the same bits, for each
// of our kernels. Views from near and far,
// from above and with the camera rolled, so voxels fall on every side of the truncation band,
// outside the image and behind the camera.
#include "sim/dense/tsdf_fusion.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <open3d/geometry/Image.h>
#include <open3d/geometry/RGBDImage.h>
#include <open3d/pipelines/integration/UniformTSDFVolume.h>

#include "base/cpu_features.h"
#include "gtest/gtest.h"
#include "sim/dense/stereo_depth.h"
#include "tests/sim/dense/facing_views.h"

namespace uavrecon::dense::internal {
namespace {

using open3d::pipelines::integration::ScalableTSDFVolume;
using open3d::pipelines::integration::TSDFVolumeColorType;

struct DepthView {
  open3d::geometry::Image depth_m;
  Eigen::Matrix4d extrinsic;  // world -> camera
};

std::vector<DepthView> Views(open3d::camera::PinholeCameraIntrinsic* intrinsic) {
  testing::DefaultSceneCamera made = testing::MakeDefaultSceneCamera();
  const geometry::StereoCameraModel camera = made.renderer->intrinsics();
  *intrinsic = open3d::camera::PinholeCameraIntrinsic(camera.width_px, camera.height_px, camera.fx_px, camera.fy_px,
                                                      camera.cx_px, camera.cy_px);
  struct Place { double radius_m, angle_rad, z_m, pitch_deg; };
  std::vector<DepthView> views;
  int index = 0;
  for (const Place place : {Place{4, 0.0, 1.5, 0}, Place{2.2, 0.7, 2.0, 10}, Place{4, 2.0, 3.0, -15},
                            Place{3, 3.5, 6.0, 50}, Place{6, 5.0, 0.8, 0}}) {
    const Eigen::Vector3d p(place.radius_m * std::cos(place.angle_rad), place.radius_m * std::sin(place.angle_rad),
                            place.z_m);
    const testing::FacingView view =
        testing::RenderFacingAxis(*made.renderer, p, place.pitch_deg * M_PI / 180, index++, false);
    const cv::Mat depth = DepthFromStereo(view.frame.left, view.frame.right, camera, StereoDepthOptions{}).value();
    DepthView out;
    out.depth_m.Prepare(depth.cols, depth.rows, 1, 4);
    for (int y = 0; y < depth.rows; ++y) {
      std::memcpy(out.depth_m.PointerAt<float>(0, y), depth.ptr<float>(y), sizeof(float) * depth.cols);
    }
    out.extrinsic = view.T_world_camera.inverse().matrix();
    views.push_back(std::move(out));
  }
  return views;
}

// "" when `blocks` iterate over `expected`'s units in its order (the order ExtractPoints walks).
std::string OrderDifference(const ScalableTSDFVolume& expected, const TsdfBlocks& blocks) {
  if (expected.volume_units_.size() != blocks.blocks().size()) return "block count differs";
  auto b = blocks.blocks().begin();
  int64_t unit = 0;
  for (auto e = expected.volume_units_.begin(); e != expected.volume_units_.end(); ++e, ++b, ++unit) {
    if (e->first != b->first || b->second.index != b->first) return "block " + std::to_string(unit) + " is another";
  }
  return "";
}

// "" when both volumes hold the same units in the same order with the same voxel bits.
std::string Difference(const ScalableTSDFVolume& expected, const ScalableTSDFVolume& actual) {
  if (expected.volume_units_.size() != actual.volume_units_.size()) {
    return "unit count " + std::to_string(expected.volume_units_.size()) + " vs " +
           std::to_string(actual.volume_units_.size());
  }
  auto a = actual.volume_units_.begin();
  int64_t unit = 0;
  for (auto e = expected.volume_units_.begin(); e != expected.volume_units_.end(); ++e, ++a, ++unit) {
    if (e->first != a->first) return "unit " + std::to_string(unit) + " is another block";
    const auto& ev = e->second.volume_->voxels_;
    const auto& av = a->second.volume_->voxels_;
    for (size_t i = 0; i < ev.size(); ++i) {
      if (std::memcmp(&ev[i].tsdf_, &av[i].tsdf_, sizeof(float)) != 0 ||
          std::memcmp(&ev[i].weight_, &av[i].weight_, sizeof(float)) != 0) {
        return "unit " + std::to_string(unit) + " voxel " + std::to_string(i) + ": tsdf " +
               std::to_string(ev[i].tsdf_) + " / " + std::to_string(av[i].tsdf_) + ", weight " +
               std::to_string(ev[i].weight_) + " / " + std::to_string(av[i].weight_);
      }
    }
  }
  return "";
}

TEST(TsdfFusionTest, EveryKernelGivesOpenThreeDsVoxelsAndUnitOrder) {
  open3d::camera::PinholeCameraIntrinsic intrinsic;
  const std::vector<DepthView> views = Views(&intrinsic);
  const auto distance_per_depth = open3d::geometry::Image::CreateDepthToCameraDistanceMultiplierFloatImage(intrinsic);
  std::vector<FusionKernel> kernels = {FusionKernel::kScalar};
  if (base::CpuHasAvx2()) kernels.push_back(FusionKernel::kAvx2);
  // TsdfModel's voxel size and truncation (TsdfOptions).
  ScalableTSDFVolume expected(0.02, 0.08, TSDFVolumeColorType::NoColor);
  std::vector<std::unique_ptr<TsdfBlocks>> ours;
  for (size_t k = 0; k < kernels.size(); ++k) ours.push_back(std::make_unique<TsdfBlocks>(0.02, 0.08));
  for (size_t i = 0; i < views.size(); ++i) {
    open3d::geometry::RGBDImage image;
    image.depth_ = views[i].depth_m;
    expected.Integrate(image, intrinsic, views[i].extrinsic);
    for (size_t k = 0; k < kernels.size(); ++k) {
      FuseDepth(views[i].depth_m, intrinsic, views[i].extrinsic, *distance_per_depth, kernels[k], ours[k].get());
      ASSERT_EQ(Difference(expected, *ours[k]->ToOpen3d()), "")
          << "kernel " << static_cast<int>(kernels[k]) << " after view " << i;
      ASSERT_EQ(OrderDifference(expected, *ours[k]), "") << "kernel " << static_cast<int>(kernels[k]) << " after view " << i;
    }
  }
  // Something was fused: many units, and voxels both in front of the surface and behind it.
  EXPECT_GT(expected.volume_units_.size(), 100u);
  int64_t in_front = 0, behind = 0;
  for (const auto& unit : expected.volume_units_) {
    for (const auto& voxel : unit.second.volume_->voxels_) {
      in_front += voxel.weight_ > 0 && voxel.tsdf_ > 0.5f;
      behind += voxel.weight_ > 0 && voxel.tsdf_ < -0.5f;
    }
  }
  EXPECT_GT(in_front, 1000);
  EXPECT_GT(behind, 1000);
}

}  // namespace
}  // namespace uavrecon::dense::internal
