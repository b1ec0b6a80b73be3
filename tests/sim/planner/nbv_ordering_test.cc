#include "sim/planner/nbv_ordering.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "sim/geometry/angles.h"

namespace uavrecon::planner {
namespace {

using geometry::DegToRad;

struct DirectionCase {
  double start_deg;
  double dest_deg;
  TurnDirection expected;
  double turn_deg;
};

// Thesis Algorithm 4 for every ordered pair of quadrants (bearings 45, 135, -135, -45 deg, plus
// near-axis bearings), including the wrap at +-180 deg.
TEST(ShorterTurnDirectionTest, TakesTheShorterWayForAllQuadrantPairs) {
  const std::vector<DirectionCase> cases = {
      {45, 135, TurnDirection::kCounterClockwise, 90},     // Q1 -> Q2
      {45, -135, TurnDirection::kClockwise, -180 + 1e-9},  // opposite: see below
      {45, -45, TurnDirection::kClockwise, -90},           // Q1 -> Q4
      {135, 45, TurnDirection::kClockwise, -90},           // Q2 -> Q1
      {135, -135, TurnDirection::kCounterClockwise, 90},   // Q2 -> Q3 across 180
      {135, -45, TurnDirection::kCounterClockwise, 180},   // opposite
      {-135, 135, TurnDirection::kClockwise, -90},         // Q3 -> Q2 across 180
      {-135, -45, TurnDirection::kCounterClockwise, 90},   // Q3 -> Q4
      {-135, 45, TurnDirection::kCounterClockwise, 180},   // opposite
      {-45, 45, TurnDirection::kCounterClockwise, 90},     // Q4 -> Q1 across 0
      {-45, -135, TurnDirection::kClockwise, -90},         // Q4 -> Q3
      {170, -170, TurnDirection::kCounterClockwise, 20},   // the wrap at +-180
      {-170, 170, TurnDirection::kClockwise, -20},
      {10, -10, TurnDirection::kClockwise, -20},
      {-10, 10, TurnDirection::kCounterClockwise, 20},
      {30, 30 + 360, TurnDirection::kNone, 0},
      {100, 80, TurnDirection::kClockwise, -20},
      {-80, -100, TurnDirection::kClockwise, -20},
  };
  for (const DirectionCase& c : cases) {
    if (std::abs(std::abs(c.dest_deg - c.start_deg) - 180) < 1e-6) {
      // Exactly opposite: both ways are equal; we turn counter-clockwise, a half turn.
      EXPECT_EQ(ShorterTurnDirection(DegToRad(c.start_deg), DegToRad(c.dest_deg)),
                TurnDirection::kCounterClockwise);
      EXPECT_NEAR(std::abs(ShorterTurn_rad(DegToRad(c.start_deg), DegToRad(c.dest_deg))),
                  std::numbers::pi, 1e-9);
      continue;
    }
    EXPECT_EQ(ShorterTurnDirection(DegToRad(c.start_deg), DegToRad(c.dest_deg)), c.expected)
        << c.start_deg << " -> " << c.dest_deg;
    EXPECT_NEAR(ShorterTurn_rad(DegToRad(c.start_deg), DegToRad(c.dest_deg)), DegToRad(c.turn_deg),
                1e-9)
        << c.start_deg << " -> " << c.dest_deg;
  }
}

TEST(ShorterTurnDirectionTest, NeverTurnsMoreThanHalfARound) {
  for (int a = -360; a <= 360; a += 15) {
    for (int b = -360; b <= 360; b += 15) {
      const double turn = ShorterTurn_rad(DegToRad(a), DegToRad(b));
      ASSERT_LE(std::abs(turn), std::numbers::pi + 1e-12);
      ASSERT_NEAR(geometry::WrapToPi(DegToRad(a) + turn - DegToRad(b)), 0.0, 1e-9);
    }
  }
}

TEST(CylinderDistanceTest, UsesTheShorterArcAndHeight) {
  EXPECT_NEAR(CylinderDistance_m({DegToRad(170), 0}, {DegToRad(-170), 0}, 4.0), 4.0 * DegToRad(20),
              1e-12);
  EXPECT_NEAR(CylinderDistance_m({0, 1}, {0.75, 5}, 4.0), 5.0, 1e-12);
}

TEST(OrderTourTest, VisitsAPermutationAndBeatsTheInputOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> height(0.5, 5.0);
  std::vector<CylinderPoint> points;
  for (int i = 0; i < 40; ++i) points.push_back({angle(rng), height(rng)});
  const CylinderPoint start{0.0, 0.5};
  const std::vector<int> order = OrderTour(start, points, 4.0);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 40; ++i) ASSERT_EQ(sorted[i], i);
  std::vector<int> identity(40);
  for (int i = 0; i < 40; ++i) identity[i] = i;
  const double ordered_m = TourLength_m(start, points, order, 4.0);
  EXPECT_LT(ordered_m, 0.5 * TourLength_m(start, points, identity, 4.0));
  // 2-opt leaves no improving reversal.
  for (int i = 0; i < 40; ++i) {
    for (int j = i + 1; j < 40; ++j) {
      std::vector<int> reversed = order;
      std::reverse(reversed.begin() + i, reversed.begin() + j + 1);
      ASSERT_GE(TourLength_m(start, points, reversed, 4.0), ordered_m - 1e-9);
    }
  }
  EXPECT_EQ(OrderTour(start, points, 4.0), order);  // deterministic
}

TEST(OrderTourTest, PointsAlongAnArcAreVisitedInArcOrder) {
  // Bearings 10, 40, 20, 30 deg at one height from 0 deg: 10, 20, 30, 40.
  const std::vector<CylinderPoint> points = {
      {DegToRad(10), 2}, {DegToRad(40), 2}, {DegToRad(20), 2}, {DegToRad(30), 2}};
  EXPECT_EQ(OrderTour({0.0, 2.0}, points, 4.0), (std::vector<int>{0, 2, 3, 1}));
  EXPECT_TRUE(OrderTour({0.0, 2.0}, {}, 4.0).empty());
}

}  // namespace
}  // namespace uavrecon::planner
