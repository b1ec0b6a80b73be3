#include "sim/planner/nbv_ordering.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sim/geometry/angles.h"

namespace uavrecon::planner {

double ShorterTurn_rad(double start_rad, double dest_rad) {
  // Thesis Algorithm 4 compares A_DIFF = U_START - U_DEST against 0 and +-pi per quadrant;
  // wrapping the difference into [-pi, pi) is the same decision for every quadrant pair.
  return geometry::WrapToPi(dest_rad - start_rad);
}

TurnDirection ShorterTurnDirection(double start_rad, double dest_rad) {
  const double turn_rad = ShorterTurn_rad(start_rad, dest_rad);
  if (std::abs(turn_rad) < 1e-12) return TurnDirection::kNone;
  // WrapToPi maps an exact half turn to -pi; the thesis has no preference, we go
  // counter-clockwise (positive omega, as the helix does).
  if (turn_rad <= -std::numbers::pi + 1e-12) return TurnDirection::kCounterClockwise;
  return turn_rad > 0 ? TurnDirection::kCounterClockwise : TurnDirection::kClockwise;
}

double CylinderDistance_m(const CylinderPoint& a, const CylinderPoint& b, double radius_m) {
  return std::hypot(radius_m * ShorterTurn_rad(a.theta_rad, b.theta_rad), b.z_m - a.z_m);
}

double TourLength_m(const CylinderPoint& start, const std::vector<CylinderPoint>& points,
                    const std::vector<int>& order, double radius_m) {
  double length_m = 0.0;
  const CylinderPoint* previous = &start;
  for (const int index : order) {
    length_m += CylinderDistance_m(*previous, points[index], radius_m);
    previous = &points[index];
  }
  return length_m;
}

std::vector<int> OrderTour(const CylinderPoint& start, const std::vector<CylinderPoint>& points,
                           double radius_m, int max_passes) {
  const int n = static_cast<int>(points.size());
  // Node 0 is the start, node i + 1 is points[i]; distances precomputed once.
  std::vector<CylinderPoint> nodes;
  nodes.reserve(n + 1);
  nodes.push_back(start);
  nodes.insert(nodes.end(), points.begin(), points.end());
  std::vector<double> distance_m((n + 1) * (n + 1));
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      distance_m[i * (n + 1) + j] = CylinderDistance_m(nodes[i], nodes[j], radius_m);
    }
  }
  const auto d = [&](int i, int j) { return distance_m[i * (n + 1) + j]; };

  // Greedy nearest neighbour from the start.
  std::vector<int> path = {0};
  std::vector<bool> used(n + 1, false);
  used[0] = true;
  for (int step = 0; step < n; ++step) {
    int best = -1;
    double best_m = std::numeric_limits<double>::infinity();
    for (int j = 1; j <= n; ++j) {
      if (!used[j] && d(path.back(), j) < best_m) {
        best_m = d(path.back(), j);
        best = j;
      }
    }
    used[best] = true;
    path.push_back(best);
  }

  // 2-opt on the open path with a fixed start: reversing path[i..j] replaces the edges
  // (i-1, i) and (j, j+1) by (i-1, j) and (i, j+1); the last node has no outgoing edge.
  constexpr double kMinGain_m = 1e-9;
  for (int pass = 0; pass < max_passes; ++pass) {
    bool improved = false;
    for (int i = 1; i < n; ++i) {
      for (int j = i + 1; j <= n; ++j) {
        const int a = path[i - 1];
        const int b = path[i];
        const int c = path[j];
        double before_m = d(a, b);
        double after_m = d(a, c);
        if (j < n) {
          const int e = path[j + 1];
          before_m += d(c, e);
          after_m += d(b, e);
        }
        if (after_m < before_m - kMinGain_m) {
          std::reverse(path.begin() + i, path.begin() + j + 1);
          improved = true;
        }
      }
    }
    if (!improved) break;
  }
  std::vector<int> order;
  order.reserve(n);
  for (int k = 1; k <= n; ++k) order.push_back(path[k] - 1);
  return order;
}

}  // namespace uavrecon::planner
