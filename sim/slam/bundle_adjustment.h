// A small bundle adjustment solver: keyframe poses and map points are refined together by
// Levenberg-Marquardt on the robust (Huber) reprojection cost of reprojection_error.h. The
// normal equations are reduced to the poses by the Schur complement on the points (Triggs et
// al., "Bundle Adjustment - A Modern Synthesis", 2000, section 6.1; ORB-SLAM2 does the same
// through g2o): each point's 3x3 block is inverted on its own, and the reduced camera system,
// 6 x (free poses) square, is dense and solved by Cholesky. Local BA has at most ~11 free
// poses, so the reduced system is at most 66 x 66. Only its blocks on and below the diagonal
// are formed (the Cholesky reads the lower triangle alone): 28% fewer instructions in the
// solve, the same bits (issue 20).
//
// Step control follows Ceres's Levenberg-Marquardt (Madsen, Nielsen and Tingleff, "Methods
// for non-linear least squares problems", 2004, section 3.2): the diagonal of the normal
// matrix is scaled by (1 + lambda), lambda starts at 1e-4, and after each step it shrinks by
// max(1/3, 1 - (2 rho - 1)^3) if the cost fell (rho: actual over predicted decrease) or grows
// by a doubling factor if it did not. Each linear solve counts as one iteration. Ours instead
// of Ceres: Ceres's problem set-up and automatic derivatives made local BA 3.5-4x slower on the
// same problems (docs/slam.md, "Bundle adjustment").
//
// Single-threaded and deterministic: the result depends only on the inputs and their order.
#ifndef UAVRECON_SIM_SLAM_BUNDLE_ADJUSTMENT_H_
#define UAVRECON_SIM_SLAM_BUNDLE_ADJUSTMENT_H_

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/slam/types.h"

namespace uavrecon::slam {

// One keypoint's observation of a point. u_right_px < 0 marks a monocular observation (two
// residual rows), otherwise it is stereo (three rows: u, v and disparity).
struct BundleObservation {
  int pose = 0;   // index into BundleProblem::T_camera_world
  int point = 0;  // index into BundleProblem::points_world
  double u_px = 0, v_px = 0, u_right_px = -1;
  double inv_sigma = 1;  // 1 / sigma of the keypoint's pyramid level, in 1/px
};

struct BundleProblem {
  std::vector<Eigen::Isometry3d> T_camera_world;
  std::vector<char> pose_fixed;  // same size as T_camera_world; fixed poses never move
  std::vector<Eigen::Vector3d> points_world;  // every point is free
  std::vector<BundleObservation> observations;
};

struct BundleSolveSummary {
  int iterations = 0;             // linear solves, accepted or not
  int successful_iterations = 0;  // steps that lowered the cost
  double initial_cost = 0, final_cost = 0;  // sum of Huber costs of the whitened residuals
};

// Refines the free poses and all points of `problem` in place, with at most `max_iterations`
// linear solves. Preconditions: pose_fixed.size() == T_camera_world.size(); every observation
// indexes an existing pose and point. Observations whose point lies behind the camera add no
// cost. A problem without free parameters or observations is left unchanged.
BundleSolveSummary SolveBundleAdjustment(const StereoCameraModel& camera, int max_iterations,
                                         BundleProblem* problem);

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_BUNDLE_ADJUSTMENT_H_
