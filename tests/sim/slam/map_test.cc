#include "sim/slam/map.h"

#include <stdexcept>
#include <utility>

#include <gtest/gtest.h>

#include "sim/slam/types.h"

namespace uavrecon::slam {
namespace {

// A keyframe at the origin with `n` keypoints on level 0 and distinct descriptors.
Frame FrameWithKeypoints(int n) {
  Frame frame;
  for (int i = 0; i < n; ++i) {
    frame.keypoints.emplace_back(10.0f * i, 20.0f, 31.0f, 0.0f, 0.0f, 0);
    frame.descriptors.push_back(Descriptor{static_cast<uint64_t>(i), 0, 0, 0});
  }
  frame.u_right.assign(n, -1);
  frame.depth_m.assign(n, -1);
  frame.map_point_ids.assign(n, -1);
  return frame;
}

TEST(MapTest, FindPointAndFindKeyFrameFollowAddsAndErasures) {
  const PyramidScales scales = MakePyramidScales(8, 1.2);
  Map map;
  EXPECT_EQ(map.FindPoint(0), nullptr);
  EXPECT_EQ(map.FindPoint(-1), nullptr);
  EXPECT_EQ(map.FindKeyFrame(0), nullptr);
  const int64_t kf0 = map.AddKeyFrame(FrameWithKeypoints(3)).id;
  const int64_t kf1 = map.AddKeyFrame(FrameWithKeypoints(3)).id;
  EXPECT_EQ(map.FindKeyFrame(kf1), &map.keyframes().at(kf1));
  EXPECT_EQ(&map.KeyFrameAt(kf0), &map.keyframes().at(kf0));
  for (int i = 0; i < 3; ++i) {
    const int64_t id = map.AddMapPoint(Eigen::Vector3d(i, 0, 2), kf0, i, scales).id;
    map.AddObservation(id, kf1, i);
  }
  for (int64_t id = 0; id < 3; ++id) EXPECT_EQ(map.FindPoint(id), &map.points().at(id)) << id;
  EXPECT_EQ(map.FindPoint(3), nullptr);  // never made

  map.EraseMapPoint(1);
  EXPECT_EQ(map.FindPoint(1), nullptr);
  EXPECT_EQ(map.FindPoint(2), &map.points().at(2));
  // Erasing a keyframe leaves its points with one observation, so they go too.
  map.EraseKeyFrame(kf1);
  EXPECT_EQ(map.FindKeyFrame(kf1), nullptr);
  EXPECT_THROW(map.KeyFrameAt(kf1), std::out_of_range);
  EXPECT_THROW(map.KeyFrameAt(-3), std::out_of_range);
  EXPECT_EQ(map.FindPoint(0), nullptr);
  EXPECT_EQ(map.FindPoint(2), nullptr);
  EXPECT_TRUE(map.points().empty());
  EXPECT_EQ(map.FindKeyFrame(kf0), &map.keyframes().at(kf0));
}

TEST(MapTest, TheIndexesSurviveAMove) {
  const PyramidScales scales = MakePyramidScales(8, 1.2);
  Map map;
  const int64_t kf = map.AddKeyFrame(FrameWithKeypoints(2)).id;
  const int64_t point = map.AddMapPoint(Eigen::Vector3d(0, 0, 3), kf, 1, scales).id;
  Map moved(std::move(map));
  EXPECT_EQ(moved.FindPoint(point), &moved.points().at(point));
  EXPECT_EQ(moved.FindKeyFrame(kf), &moved.keyframes().at(kf));
  Map assigned;
  assigned = std::move(moved);
  EXPECT_EQ(assigned.FindPoint(point), &assigned.points().at(point));
  EXPECT_EQ(assigned.FindKeyFrame(kf), &assigned.keyframes().at(kf));
}

}  // namespace
}  // namespace uavrecon::slam
