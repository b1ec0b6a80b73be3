// KeepInsideRegion against its definition, region.Contains(T_world_camera * p_camera) with
// Eigen's product, pixel by pixel: on random images (no depth, negative and NaN depths, points
// on both sides of every bound), and with each bound set exactly at a pixel's computed world
// point and one step beyond it, where one rounding of difference would flip the answer. The
// widths leave pixels for both the two-at-a-time loop and the tail.
#include "sim/dense/fusion_region.h"

#include <cmath>
#include <limits>
#include <cstring>
#include <random>
#include <utility>

#include "gtest/gtest.h"

namespace uavrecon::dense {
namespace {

geometry::StereoCameraModel Camera(int width, int height) {
  geometry::StereoCameraModel camera;
  camera.width_px = width;
  camera.height_px = height;
  camera.fx_px = camera.fy_px = 0.8 * width;
  camera.cx_px = 0.5 * width - 0.3;
  camera.cy_px = 0.5 * height + 0.2;
  camera.baseline_m = 0.1;
  return camera;
}

Eigen::Isometry3d RandomPose(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(u(*rng), u(*rng), u(*rng), u(*rng)).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(3 * u(*rng), 3 * u(*rng), 1.5 + u(*rng));
  return T;
}

Eigen::Vector3d WorldPoint(const geometry::StereoCameraModel& camera, const Eigen::Isometry3d& T, int x, int y,
                           double z) {
  const Eigen::Vector3d p_camera((x - camera.cx_px) / camera.fx_px * z, (y - camera.cy_px) / camera.fy_px * z, z);
  return T * p_camera;
}

cv::Mat PlainCrop(const FusionRegion& region, const geometry::StereoCameraModel& camera, const Eigen::Isometry3d& T,
                  cv::Mat depth) {
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      float& z = depth.at<float>(y, x);
      if (z <= 0) continue;
      if (!region.Contains(WorldPoint(camera, T, x, y, z))) z = 0;
    }
  }
  return depth;
}

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

TEST(FusionRegionTest, RandomImagesGiveThePlainLoopsBytes) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> depth(0.1f, 12.0f);
  const FusionRegion region{2.5, 0.2, 3.0};
  for (int width : {1, 2, 7, 40}) {
    const geometry::StereoCameraModel camera = Camera(width, 13);
    for (int trial = 0; trial < 50; ++trial) {
      cv::Mat image(13, width, CV_32FC1);
      for (int y = 0; y < image.rows; ++y) {
        for (int x = 0; x < width; ++x) {
          const uint32_t kind = rng() % 10;
          image.at<float>(y, x) = kind == 0   ? 0.0f
                                  : kind == 1 ? -1.5f
                                  : kind == 2 ? std::numeric_limits<float>::quiet_NaN()
                                              : depth(rng);
        }
      }
      const Eigen::Isometry3d T = RandomPose(&rng);
      cv::Mat cropped = image.clone();
      KeepInsideRegion(region, camera, T, &cropped);
      const cv::Mat expected = PlainCrop(region, camera, T, image.clone());
      ASSERT_TRUE(SameBytes(cropped, expected)) << "width " << width << " trial " << trial;
    }
  }
}

TEST(FusionRegionTest, BoundsAtAPixelsOwnWorldPointDecideAsEigenDoes) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> depth(0.3f, 9.0f);
  const geometry::StereoCameraModel camera = Camera(9, 4);
  const double inf = std::numeric_limits<double>::infinity();
  int kept = 0, dropped = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Eigen::Isometry3d T = RandomPose(&rng);
    const int x = static_cast<int>(rng() % 9), y = static_cast<int>(rng() % 4);
    const float z = depth(rng);
    const Eigen::Vector3d w = WorldPoint(camera, T, x, y, z);
    const double r = w.head<2>().norm();
    // {region, whether it contains w}: each bound exactly at w (strict: outside) or one
    // representable step past it (inside).
    const std::pair<FusionRegion, bool> cases[] = {
        {{r, -inf, inf}, false},          {{std::nextafter(r, inf), -inf, inf}, true},
        {{inf, w.z(), inf}, false},       {{inf, std::nextafter(w.z(), -inf), inf}, true},
        {{inf, -inf, w.z()}, false},      {{inf, -inf, std::nextafter(w.z(), inf)}, true}};
    for (const auto& [region, contains] : cases) {
      ASSERT_EQ(region.Contains(w), contains);
      cv::Mat image(4, 9, CV_32FC1, cv::Scalar(0));
      image.at<float>(y, x) = z;
      KeepInsideRegion(region, camera, T, &image);
      ASSERT_EQ(image.at<float>(y, x), contains ? z : 0.0f) << "trial " << trial << " pixel " << x << "," << y;
      ++(contains ? kept : dropped);
    }
  }
  EXPECT_EQ(kept, 9000);
  EXPECT_EQ(dropped, 9000);
}

}  // namespace
}  // namespace uavrecon::dense
