#include "sim/planner/nbv_positioning.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "sim/geometry/pose.h"

namespace uavrecon::planner {
namespace {

// Below this the horizontal part of a direction is treated as zero.
constexpr double kMinHorizontal = 1e-6;

}  // namespace

std::optional<Eigen::Vector3d> EstimateSurfaceNormal(std::span<const Eigen::Vector3f> neighbours_m,
                                                     const Eigen::Vector3d& centroid_m) {
  if (neighbours_m.size() < 3) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : neighbours_m) mean += p.cast<double>();
  mean /= static_cast<double>(neighbours_m.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& p : neighbours_m) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  if (solver.info() != Eigen::Success) return std::nullopt;
  const Eigen::Vector3d eigenvalues = solver.eigenvalues();  // ascending
  // A line (two tiny eigenvalues) has no defined normal.
  if (eigenvalues(1) <= 1e-9 * std::max(eigenvalues(2), 1e-12)) return std::nullopt;
  Eigen::Vector3d normal = solver.eigenvectors().col(0).normalized();
  // Thesis 3.4: the NBV lies away from the object, so the normal points away from the axis.
  const Eigen::Vector2d outward = centroid_m.head<2>();
  if (outward.norm() > kMinHorizontal) {
    if (normal.head<2>().dot(outward) < 0) normal = -normal;
  } else if (normal.z() < 0) {
    normal = -normal;
  }
  return normal;
}

ViewPose PositionNbvOnCylinder(const Eigen::Vector3d& centroid_m, const Eigen::Vector3d& normal,
                               const NbvPlacement& placement) {
  const double radius_m = placement.polar_radius_m;
  const Eigen::Vector2d c = centroid_m.head<2>();
  // Thesis Algorithm 3 moves the centroid along the surface normal onto the cylinder. We move
  // along the normal's horizontal part and keep the centroid's height, so the vertical placement
  // is exactly thesis 4.2's offset: a PCA normal on a curved, one-sided patch (at the object's
  // rims and hole edges) tilts by 5-10 deg, which would shift NBVs vertically by 0.1-0.2 m.
  Eigen::Vector2d d = normal.head<2>();
  if (d.norm() < kMinHorizontal || d.dot(c) < 0) {
    d = c.norm() > kMinHorizontal ? c : Eigen::Vector2d::UnitX();
  }
  d.normalize();
  // The ray c + s * d meets x^2 + y^2 = R^2 at the positive root of
  // s^2 + 2 (c.d) s + |c|^2 - R^2 = 0 (one positive root, as c is inside).
  const double b = c.dot(d);
  const double q = c.squaredNorm() - radius_m * radius_m;
  const double s = -b + std::sqrt(std::max(b * b - q, 0.0));
  Eigen::Vector3d position(c.x() + s * d.x(), c.y() + s * d.y(), centroid_m.z());
  // Project exactly onto the cylinder (removes rounding) and apply thesis 4.2's offset.
  position.head<2>() *= radius_m / position.head<2>().norm();
  position.z() =
      std::clamp(position.z() + placement.z_offset_m, placement.min_z_m, placement.max_z_m);
  ViewPose view;
  view.position_m = position;
  view.yaw_rad = geometry::YawFacingAxis(position);
  view.pitch_rad = placement.pitch_rad;
  return view;
}

ViewPose PositionTopView(const Eigen::Vector3d& centroid_m, double polar_radius_m,
                         double top_pitch_rad, double fallback_theta_rad) {
  const double centroid_radius_m = centroid_m.head<2>().norm();
  const double theta = centroid_radius_m > kMinHorizontal
                           ? std::atan2(centroid_m.y(), centroid_m.x())
                           : fallback_theta_rad;
  // Looking down by the pitch over the horizontal distance to the centroid.
  const double horizontal_m = polar_radius_m - centroid_radius_m;
  ViewPose view;
  view.position_m =
      Eigen::Vector3d(polar_radius_m * std::cos(theta), polar_radius_m * std::sin(theta),
                      centroid_m.z() + horizontal_m * std::tan(top_pitch_rad));
  view.yaw_rad = geometry::YawFacingAxis(view.position_m);
  view.pitch_rad = top_pitch_rad;
  return view;
}

}  // namespace uavrecon::planner
