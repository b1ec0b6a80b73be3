// Direction and order of the flight through NBVs on the polar cylinder: the thesis's shorter
// way round (3.6, Algorithm 4) and NBV+'s tour ordering (ours, thesis 6.2 item 2).
#ifndef UAVRECON_SIM_PLANNER_NBV_ORDERING_H_
#define UAVRECON_SIM_PLANNER_NBV_ORDERING_H_

#include <vector>

namespace uavrecon::planner {

enum class TurnDirection { kNone, kCounterClockwise, kClockwise };

// Thesis Algorithm 4: the direction of the shorter way from bearing `start_rad` to `dest_rad`
// (any values; compared modulo 2 pi). Exactly opposite bearings turn counter-clockwise.
// kNone when they coincide. Thread-safe (pure).
TurnDirection ShorterTurnDirection(double start_rad, double dest_rad);

// The signed turn of the shorter way, in [-pi, pi): positive is counter-clockwise.
double ShorterTurn_rad(double start_rad, double dest_rad);

// A point on the cylinder in its own coordinates.
struct CylinderPoint {
  double theta_rad = 0.0;
  double z_m = 0.0;
};

// Flight distance on the unrolled cylinder of `radius_m`: hypot(radius * shorter turn, dz).
double CylinderDistance_m(const CylinderPoint& a, const CylinderPoint& b, double radius_m);

// NBV+ (c): an open tour from `start` through all `points`: greedy nearest neighbour by
// CylinderDistance_m, then 2-opt until no reversal shortens it (at most `max_passes` passes).
// Returns the visiting order as indices into `points`. Ties go to the lower index, so the
// result is deterministic. Thread-safe (pure).
std::vector<int> OrderTour(const CylinderPoint& start, const std::vector<CylinderPoint>& points,
                           double radius_m, int max_passes = 50);

// Length of the open tour start -> points[order[0]] -> ... .
double TourLength_m(const CylinderPoint& start, const std::vector<CylinderPoint>& points,
                    const std::vector<int>& order, double radius_m);

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_NBV_ORDERING_H_
