// ORB extractor on a rendered view: feature budget, pyramid use, even spread, rotation
// behaviour of the orientation and descriptor, determinism.
#include "sim/slam/orb_extractor.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <thread>
#include <utility>

#include <opencv2/core.hpp>

#include "gtest/gtest.h"
#include "sim/spec/defaults.h"
#include "tests/sim/slam/sequence.h"

namespace uavrecon::slam {
namespace {

// Call as ASSERT_NO_FATAL_FAILURE(RenderLeft(&image)).
void RenderLeft(cv::Mat* image) {
  testing::Rig rig;
  ASSERT_NO_FATAL_FAILURE(testing::MakeRig(spec::DefaultMissionSpec(), &rig));
  const auto poses = testing::HelixBodyPoses({.frames = 1, .z_start_m = 1.5});
  camera::StereoFrame frame;
  rig.renderer->RenderStereo(poses[0], 0, 0, false, &frame);
  *image = frame.left.clone();
}

OrbExtractorOptions Defaults() { return OrbExtractorOptions{}; }

// The keypoints, descriptors, pyramid and ratios of `parts` are `whole`'s, bit for bit.
void ExpectTheSameFeatures(const OrbFeatures& whole, const OrbFeatures& parts);

TEST(OrbExtractorTest, KeepsTheBudgetOnEveryLevelAndIsDeterministic) {
  cv::Mat image;
  ASSERT_NO_FATAL_FAILURE(RenderLeft(&image));
  const OrbExtractor extractor(Defaults());
  const OrbFeatures a = extractor.Extract(image);
  const OrbFeatures b = extractor.Extract(image);
  EXPECT_GE(a.keypoints.size(), 900u);
  EXPECT_LE(a.keypoints.size(), 1000u);
  std::map<int, int> per_level;
  for (const auto& k : a.keypoints) ++per_level[k.octave];
  EXPECT_EQ(per_level.size(), 8u);
  EXPECT_GT(per_level[0], per_level[7]);
  ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
  for (size_t i = 0; i < a.keypoints.size(); ++i) {
    EXPECT_EQ(a.keypoints[i].pt, b.keypoints[i].pt);
    EXPECT_EQ(a.descriptors[i], b.descriptors[i]);
  }
}

// In parts, levels in reverse order and on two threads: the same keypoints, descriptors and
// pyramid as Extract, bit for bit (ImageWork shares an image's levels this way).
// With the pyramid built by StartExtraction and BuildPyramid, level 0 extracted on one thread
// while the other builds the pyramid (ImageWork does this): the same again.
TEST(OrbExtractorTest, ExtractionInPartsGivesExtractsBits) {
  cv::Mat image;
  ASSERT_NO_FATAL_FAILURE(RenderLeft(&image));
  const OrbExtractor extractor(Defaults());
  const OrbFeatures whole = extractor.Extract(image);
  for (const bool level_0_beside_the_pyramid : {false, true}) {
    SCOPED_TRACE(level_0_beside_the_pyramid);
    OrbExtraction extraction;
    if (level_0_beside_the_pyramid) {
      extraction = extractor.StartExtraction(image);
      std::thread level_0([&] { extractor.ExtractLevel(0, &extraction); });
      extractor.BuildPyramid(&extraction);
      level_0.join();
      for (int l = 1; l < 8; ++l) extractor.ExtractLevel(l, &extraction);
    } else {
      extraction = extractor.BeginExtraction(image);
      std::thread odd([&] {
        for (int l = 7; l >= 1; l -= 2) extractor.ExtractLevel(l, &extraction);
      });
      for (int l = 6; l >= 0; l -= 2) extractor.ExtractLevel(l, &extraction);
      odd.join();
    }
    ExpectTheSameFeatures(whole, extractor.FinishExtraction(std::move(extraction)));
  }
}

void ExpectTheSameFeatures(const OrbFeatures& whole, const OrbFeatures& parts) {
  ASSERT_EQ(parts.keypoints.size(), whole.keypoints.size());
  for (size_t i = 0; i < whole.keypoints.size(); ++i) {
    EXPECT_EQ(parts.keypoints[i].pt, whole.keypoints[i].pt) << i;
    EXPECT_EQ(parts.keypoints[i].octave, whole.keypoints[i].octave) << i;
    EXPECT_EQ(parts.keypoints[i].angle, whole.keypoints[i].angle) << i;
    EXPECT_EQ(parts.keypoints[i].response, whole.keypoints[i].response) << i;
    EXPECT_EQ(parts.descriptors[i], whole.descriptors[i]) << i;
  }
  ASSERT_EQ(parts.pyramid.size(), whole.pyramid.size());
  for (size_t l = 0; l < whole.pyramid.size(); ++l) {
    EXPECT_EQ(cv::norm(parts.pyramid[l], whole.pyramid[l], cv::NORM_INF), 0) << l;
  }
  EXPECT_EQ(parts.ratio_x, whole.ratio_x);
  EXPECT_EQ(parts.ratio_y, whole.ratio_y);
}

// Even spread: level-0 keypoints cover most textured 40x40 cells, and no cell holds more than
// a few percent of them.
TEST(OrbExtractorTest, SpreadsKeypointsOverTheTexturedImage) {
  cv::Mat image;
  ASSERT_NO_FATAL_FAILURE(RenderLeft(&image));
  const OrbFeatures f = OrbExtractor(Defaults()).Extract(image);
  const int cell = 40, cols = image.cols / cell, rows = image.rows / cell;
  std::vector<int> count(cols * rows, 0);
  int level0 = 0;
  for (const auto& k : f.keypoints) {
    if (k.octave != 0) continue;
    ++level0;
    ++count[std::min(rows - 1, static_cast<int>(k.pt.y) / cell) * cols +
            std::min(cols - 1, static_cast<int>(k.pt.x) / cell)];
  }
  // Textured cells: enough grey-level variation.
  int textured = 0, covered = 0, most = 0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      cv::Scalar mean, stddev;
      cv::meanStdDev(image(cv::Rect(c * cell, r * cell, cell, cell)), mean, stddev);
      if (stddev[0] < 8.0) continue;
      ++textured;
      covered += count[r * cols + c] > 0 ? 1 : 0;
      most = std::max(most, count[r * cols + c]);
    }
  }
  ASSERT_GT(textured, 40);
  EXPECT_GT(static_cast<double>(covered) / textured, 0.8);
  EXPECT_LT(static_cast<double>(most) / level0, 0.05);
}

// Rotating the image by 90 degrees turns every keypoint's orientation by 90 degrees and keeps
// its descriptor nearly unchanged (steered BRIEF).
TEST(OrbExtractorTest, OrientationAndDescriptorFollowImageRotation) {
  cv::Mat image;
  ASSERT_NO_FATAL_FAILURE(RenderLeft(&image));
  cv::Mat rotated;
  cv::rotate(image, rotated, cv::ROTATE_90_CLOCKWISE);
  const OrbExtractor extractor(Defaults());
  const OrbFeatures a = extractor.Extract(image);
  const OrbFeatures b = extractor.Extract(rotated);
  std::vector<double> angle_errors;
  std::vector<int> distances;
  for (size_t i = 0; i < a.keypoints.size(); ++i) {
    if (a.keypoints[i].octave != 0) continue;
    // (x, y) -> (rows - 1 - y, x)
    const cv::Point2f expected(image.rows - 1 - a.keypoints[i].pt.y, a.keypoints[i].pt.x);
    for (size_t j = 0; j < b.keypoints.size(); ++j) {
      if (b.keypoints[j].octave != 0) continue;
      const cv::Point2f d = b.keypoints[j].pt - expected;
      if (d.x * d.x + d.y * d.y > 0.01) continue;
      double e = std::fmod(b.keypoints[j].angle - a.keypoints[i].angle - 90.0 + 720.0, 360.0);
      if (e > 180) e = 360 - e;
      angle_errors.push_back(e);
      distances.push_back(HammingDistance(a.descriptors[i], b.descriptors[j]));
    }
  }
  ASSERT_GT(angle_errors.size(), 50u);
  std::sort(angle_errors.begin(), angle_errors.end());
  std::sort(distances.begin(), distances.end());
  EXPECT_LT(angle_errors[angle_errors.size() / 2], 1.0);
  EXPECT_LT(distances[distances.size() / 2], 20);
}

}  // namespace
}  // namespace uavrecon::slam
