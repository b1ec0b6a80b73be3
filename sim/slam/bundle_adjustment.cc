#include "sim/slam/bundle_adjustment.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "sim/slam/reprojection_error.h"

namespace uavrecon::slam {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix63d = Eigen::Matrix<double, 6, 3>;

constexpr double kInitialLambda = 1e-4;       // Ceres: 1 / initial_trust_region_radius (1e4)
constexpr double kMinLambda = 1e-16;          // Ceres: 1 / max_trust_region_radius
constexpr double kMaxLambda = 1e32;           // Ceres: 1 / min_trust_region_radius
constexpr double kMinDiagonal = 1e-6;         // Ceres: min_lm_diagonal
constexpr double kMinRelativeDecrease = 1e-3; // Ceres: a step is kept above this gain ratio
constexpr double kFunctionTolerance = 1e-6;   // Ceres: relative cost change that ends the solve
constexpr double kParameterTolerance = 1e-8;  // Ceres: relative step size that ends the solve

// The normal equations of the robust cost at the current estimate, split into pose and point
// blocks. Only free poses have blocks; `free_index` maps a pose to its block or -1.
struct NormalEquations {
  std::vector<Matrix6d> H_pose;
  std::vector<Vector6d> g_pose;
  std::vector<Eigen::Matrix3d> H_point;
  std::vector<Eigen::Vector3d> g_point;
  std::vector<Matrix63d> H_pose_point;  // per observation (zero for fixed poses)
  double cost = 0;
};

struct Structure {
  std::vector<int> free_index;        // pose -> block, -1 if fixed
  int free_poses = 0;
  std::vector<int> by_point;          // observation indices grouped by point
  std::vector<int> point_begin;       // by_point[point_begin[p] .. point_begin[p+1]) are p's
};

Structure MakeStructure(const BundleProblem& problem) {
  Structure s;
  s.free_index.assign(problem.T_camera_world.size(), -1);
  for (size_t i = 0; i < problem.T_camera_world.size(); ++i) {
    if (!problem.pose_fixed[i]) s.free_index[i] = s.free_poses++;
  }
  const int points = static_cast<int>(problem.points_world.size());
  s.point_begin.assign(points + 1, 0);
  for (const auto& o : problem.observations) ++s.point_begin[o.point + 1];
  std::partial_sum(s.point_begin.begin(), s.point_begin.end(), s.point_begin.begin());
  s.by_point.resize(problem.observations.size());
  std::vector<int> next(s.point_begin.begin(), s.point_begin.end() - 1);
  for (size_t k = 0; k < problem.observations.size(); ++k) {
    s.by_point[next[problem.observations[k].point]++] = static_cast<int>(k);
  }
  return s;
}

double ObservationCost(const StereoCameraModel& camera, const BundleObservation& o,
                       const Eigen::Isometry3d& T, const Eigen::Vector3d& p_world) {
  double r[3], weight;
  const int rows = WhitenedResidual(camera, T * p_world, o.u_px, o.v_px, o.u_right_px,
                                    o.inv_sigma, r, nullptr);
  if (rows == 0) return 0;
  double s = 0;
  for (int i = 0; i < rows; ++i) s += r[i] * r[i];
  return HuberCost(s, rows == 3 ? kChi2Stereo : kChi2Mono, &weight);
}

NormalEquations Linearize(const StereoCameraModel& camera, const BundleProblem& problem,
                          const Structure& s) {
  NormalEquations n;
  n.H_pose.assign(s.free_poses, Matrix6d::Zero());
  n.g_pose.assign(s.free_poses, Vector6d::Zero());
  n.H_point.assign(problem.points_world.size(), Eigen::Matrix3d::Zero());
  n.g_point.assign(problem.points_world.size(), Eigen::Vector3d::Zero());
  n.H_pose_point.assign(problem.observations.size(), Matrix63d::Zero());
  for (size_t k = 0; k < problem.observations.size(); ++k) {
    const BundleObservation& o = problem.observations[k];
    const Eigen::Isometry3d& T = problem.T_camera_world[o.pose];
    const Eigen::Vector3d p = T * problem.points_world[o.point];
    double r[3], weight;
    Eigen::Matrix3d dr_dp;
    const int rows = WhitenedResidual(camera, p, o.u_px, o.v_px, o.u_right_px, o.inv_sigma, r,
                                      &dr_dp);
    if (rows == 0) continue;
    double squared = 0;
    for (int i = 0; i < rows; ++i) squared += r[i] * r[i];
    n.cost += HuberCost(squared, rows == 3 ? kChi2Stereo : kChi2Mono, &weight);
    const Eigen::Vector3d wr = weight * Eigen::Vector3d(r[0], r[1], rows == 3 ? r[2] : 0.0);
    if (rows == 2) dr_dp.row(2).setZero();
    const Eigen::Matrix3d J_point = dr_dp * T.linear();  // d p / d p_world = R
    n.H_point[o.point].noalias() += weight * J_point.transpose() * J_point;
    n.g_point[o.point].noalias() += J_point.transpose() * wr;
    const int block = s.free_index[o.pose];
    if (block < 0) continue;
    Eigen::Matrix<double, 3, 6> J_pose = Eigen::Matrix<double, 3, 6>::Zero();
    PoseJacobian(dr_dp, p, rows, &J_pose);
    n.H_pose[block].noalias() += weight * J_pose.transpose() * J_pose;
    n.g_pose[block].noalias() += J_pose.transpose() * wr;
    n.H_pose_point[k].noalias() = weight * J_pose.transpose() * J_point;
  }
  return n;
}

// One damped Gauss-Newton step (H + lambda D) delta = -g by the Schur complement on the
// points. Returns false if the reduced system is not positive definite. `predicted_decrease`
// is the decrease of the linearised cost, -g'delta + lambda delta'D delta.
bool SolveStep(const NormalEquations& n, const Structure& s, const BundleProblem& problem,
               double lambda, std::vector<Vector6d>* delta_pose,
               std::vector<Eigen::Vector3d>* delta_point, double* predicted_decrease) {
  const int size = 6 * s.free_poses;
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(size, size);
  Eigen::VectorXd rhs(size);
  double damping_term = 0;  // delta' (lambda D) delta, accumulated below
  for (int b = 0; b < s.free_poses; ++b) {
    Matrix6d H = n.H_pose[b];
    for (int i = 0; i < 6; ++i) H(i, i) += lambda * std::max(H(i, i), kMinDiagonal);
    S.block<6, 6>(6 * b, 6 * b) = H;
    rhs.segment<6>(6 * b) = -n.g_pose[b];
  }
  const int points = static_cast<int>(problem.points_world.size());
  std::vector<Eigen::Matrix3d> H_point_inverse(points);
  std::vector<Matrix63d> W(problem.observations.size());  // H_pose_point * H_point^-1
  for (int p = 0; p < points; ++p) {
    Eigen::Matrix3d A = n.H_point[p];
    for (int i = 0; i < 3; ++i) A(i, i) += lambda * std::max(A(i, i), kMinDiagonal);
    H_point_inverse[p] = A.inverse();
    if (!H_point_inverse[p].allFinite()) H_point_inverse[p].setZero();
    for (int a = s.point_begin[p]; a < s.point_begin[p + 1]; ++a) {
      const int ka = s.by_point[a];
      const int ia = s.free_index[problem.observations[ka].pose];
      if (ia < 0) continue;
      W[ka].noalias() = n.H_pose_point[ka] * H_point_inverse[p];
      rhs.segment<6>(6 * ia).noalias() += W[ka] * n.g_point[p];
      // Only the blocks on and below the diagonal (ib <= ia): the Cholesky reads the lower
      // triangle alone, so the blocks above it, which would mirror these, stay zero unread.
      for (int b = s.point_begin[p]; b < s.point_begin[p + 1]; ++b) {
        const int kb = s.by_point[b];
        const int ib = s.free_index[problem.observations[kb].pose];
        if (ib < 0 || ib > ia) continue;
        S.block<6, 6>(6 * ia, 6 * ib).noalias() -= W[ka] * n.H_pose_point[kb].transpose();
      }
    }
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(size);
  if (size > 0) {
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (llt.info() != Eigen::Success) return false;
    x = llt.solve(rhs);
    if (!x.allFinite()) return false;
  }
  *predicted_decrease = 0;
  delta_pose->assign(s.free_poses, Vector6d::Zero());
  for (int b = 0; b < s.free_poses; ++b) {
    (*delta_pose)[b] = x.segment<6>(6 * b);
    const Vector6d& d = (*delta_pose)[b];
    for (int i = 0; i < 6; ++i) damping_term += lambda * std::max(n.H_pose[b](i, i), kMinDiagonal) * d[i] * d[i];
    *predicted_decrease -= n.g_pose[b].dot(d);
  }
  delta_point->assign(points, Eigen::Vector3d::Zero());
  for (int p = 0; p < points; ++p) {
    Eigen::Vector3d rhs_point = -n.g_point[p];
    for (int a = s.point_begin[p]; a < s.point_begin[p + 1]; ++a) {
      const int ka = s.by_point[a];
      const int ia = s.free_index[problem.observations[ka].pose];
      if (ia >= 0) rhs_point.noalias() -= n.H_pose_point[ka].transpose() * (*delta_pose)[ia];
    }
    const Eigen::Vector3d d = H_point_inverse[p] * rhs_point;
    (*delta_point)[p] = d;
    for (int i = 0; i < 3; ++i) damping_term += lambda * std::max(n.H_point[p](i, i), kMinDiagonal) * d[i] * d[i];
    *predicted_decrease -= n.g_point[p].dot(d);
  }
  *predicted_decrease += damping_term;
  return true;
}

// The estimate moved by the step: free poses T <- exp(delta) T, points p <- p + delta.
struct Estimate {
  std::vector<Eigen::Isometry3d> T_camera_world;
  std::vector<Eigen::Vector3d> points_world;
};

Estimate Stepped(const Structure& s, const BundleProblem& problem,
                 const std::vector<Vector6d>& delta_pose,
                 const std::vector<Eigen::Vector3d>& delta_point) {
  Estimate e{problem.T_camera_world, problem.points_world};
  for (size_t i = 0; i < e.T_camera_world.size(); ++i) {
    const int b = s.free_index[i];
    if (b >= 0) e.T_camera_world[i] = ApplyIncrement(delta_pose[b].data(), e.T_camera_world[i]);
  }
  for (size_t p = 0; p < e.points_world.size(); ++p) e.points_world[p] += delta_point[p];
  return e;
}

double Cost(const StereoCameraModel& camera, const std::vector<BundleObservation>& observations,
            const std::vector<Eigen::Isometry3d>& T_camera_world,
            const std::vector<Eigen::Vector3d>& points_world) {
  double cost = 0;
  for (const auto& o : observations) {
    cost += ObservationCost(camera, o, T_camera_world[o.pose], points_world[o.point]);
  }
  return cost;
}

double StepNormSquared(const std::vector<Vector6d>& delta_pose,
                       const std::vector<Eigen::Vector3d>& delta_point) {
  double squared = 0;
  for (const auto& d : delta_pose) squared += d.squaredNorm();
  for (const auto& d : delta_point) squared += d.squaredNorm();
  return squared;
}

double ParameterNormSquared(const BundleProblem& problem) {
  double squared = 0;
  for (const auto& T : problem.T_camera_world) squared += T.translation().squaredNorm();
  for (const auto& p : problem.points_world) squared += p.squaredNorm();
  return squared;
}

}  // namespace

BundleSolveSummary SolveBundleAdjustment(const StereoCameraModel& camera, int max_iterations,
                                         BundleProblem* problem) {
  BundleSolveSummary summary;
  const Structure s = MakeStructure(*problem);
  NormalEquations n = Linearize(camera, *problem, s);
  summary.initial_cost = summary.final_cost = n.cost;
  if (problem->observations.empty()) return summary;
  double lambda = kInitialLambda, growth = 2.0;
  std::vector<Vector6d> delta_pose;
  std::vector<Eigen::Vector3d> delta_point;
  while (summary.iterations < max_iterations && lambda <= kMaxLambda) {
    ++summary.iterations;
    double predicted = 0;
    if (!SolveStep(n, s, *problem, lambda, &delta_pose, &delta_point, &predicted) ||
        predicted <= 0) {
      lambda *= growth;
      growth *= 2.0;
      continue;
    }
    Estimate candidate = Stepped(s, *problem, delta_pose, delta_point);
    const double candidate_cost =
        Cost(camera, problem->observations, candidate.T_camera_world, candidate.points_world);
    const double rho = (n.cost - candidate_cost) / predicted;
    if (!(rho > kMinRelativeDecrease)) {
      lambda *= growth;
      growth *= 2.0;
      continue;
    }
    const double previous_cost = n.cost;
    const bool small_step = std::sqrt(StepNormSquared(delta_pose, delta_point)) <=
                            kParameterTolerance * (std::sqrt(ParameterNormSquared(*problem)) + kParameterTolerance);
    problem->T_camera_world = std::move(candidate.T_camera_world);
    problem->points_world = std::move(candidate.points_world);
    ++summary.successful_iterations;
    lambda = std::max(kMinLambda, lambda * std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
    growth = 2.0;
    if (summary.iterations == max_iterations) {
      summary.final_cost = candidate_cost;
      break;
    }
    n = Linearize(camera, *problem, s);
    summary.final_cost = n.cost;
    if (previous_cost - n.cost <= kFunctionTolerance * previous_cost || small_step) break;
  }
  return summary;
}

}  // namespace uavrecon::slam
