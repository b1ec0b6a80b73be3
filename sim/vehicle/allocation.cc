#include "sim/vehicle/allocation.h"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace uavrecon::vehicle {

RotorLayout HexarotorLayout(double arm_length_m, double tilt_rad) {
  RotorLayout layout;
  for (int i = 0; i < kNumRotors; ++i) {
    const double azimuth_rad = std::numbers::pi / 6.0 + i * std::numbers::pi / 3.0;
    const Eigen::Vector3d arm(std::cos(azimuth_rad), std::sin(azimuth_rad), 0.0);
    const int spin = (i % 2 == 0) ? 1 : -1;
    layout.hub_position_m[i] = arm_length_m * arm;
    layout.thrust_axis[i] = Eigen::AngleAxisd(spin * tilt_rad, arm) * Eigen::Vector3d::UnitZ();
    layout.spin_direction[i] = spin;
  }
  return layout;
}

Matrix6d AllocationMatrix(const RotorLayout& layout, double drag_torque_m) {
  Matrix6d allocation;
  for (int i = 0; i < kNumRotors; ++i) {
    const Eigen::Vector3d& n = layout.thrust_axis[i];
    // A rotor spinning counter-clockwise (seen from above) pushes the body clockwise: its
    // reaction torque points along -n.
    const Eigen::Vector3d torque =
        layout.hub_position_m[i].cross(n) - layout.spin_direction[i] * drag_torque_m * n;
    allocation.col(i) << n, torque;
  }
  return allocation;
}

Matrix6d AllocationMatrix(double arm_length_m, double tilt_rad, double drag_torque_m) {
  return AllocationMatrix(HexarotorLayout(arm_length_m, tilt_rad), drag_torque_m);
}

int AllocationRank(const Matrix6d& allocation, double relative_tolerance) {
  const Eigen::JacobiSVD<Matrix6d> svd(allocation);
  const Vector6d& sigma = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < 6; ++i) {
    if (sigma(i) > relative_tolerance * sigma(0)) ++rank;
  }
  return rank;
}

}  // namespace uavrecon::vehicle

namespace uavrecon::vehicle {
namespace {

// The largest s in [0, 1] with 0 <= base + s * direction <= max elementwise, or nullopt when
// no s in [0, 1] fits.
std::optional<double> LargestFittingScale(const Vector6d& base, const Vector6d& direction,
                                          double max_thrust_n) {
  constexpr double kSlack_n = 1e-9;
  double low = 0.0;
  double high = 1.0;
  for (int i = 0; i < kNumRotors; ++i) {
    if (std::abs(direction(i)) < 1e-12) {
      if (base(i) < -kSlack_n || base(i) > max_thrust_n + kSlack_n) return std::nullopt;
      continue;
    }
    const double to_zero = (0.0 - base(i)) / direction(i);
    const double to_max = (max_thrust_n - base(i)) / direction(i);
    low = std::max(low, std::min(to_zero, to_max));
    high = std::min(high, std::max(to_zero, to_max));
  }
  if (high < low) return std::nullopt;
  return high;
}

}  // namespace

ThrustAllocator::ThrustAllocator(const Matrix6d& allocation, double max_thrust_n)
    : allocation_(allocation),
      inverse_(allocation.completeOrthogonalDecomposition().pseudoInverse()),
      max_thrust_n_(max_thrust_n) {}

ThrustCommand ThrustAllocator::Allocate(const WrenchCommand& wrench) const {
  Vector6d weight_wrench, correction_wrench, torque_wrench;
  weight_wrench << wrench.weight_force_n, Eigen::Vector3d::Zero();
  correction_wrench << wrench.correction_force_n, Eigen::Vector3d::Zero();
  torque_wrench << Eigen::Vector3d::Zero(), wrench.torque_n_m;
  const Vector6d weight = inverse_ * weight_wrench;
  const Vector6d correction = inverse_ * correction_wrench;
  const Vector6d torque = inverse_ * torque_wrench;

  ThrustCommand command;
  Vector6d thrust;
  if (const auto scale = LargestFittingScale(weight + torque, correction, max_thrust_n_)) {
    command.correction_scale = *scale;
    thrust = weight + torque + *scale * correction;
  } else if (const auto torque_scale = LargestFittingScale(weight, torque, max_thrust_n_)) {
    command.correction_scale = 0.0;
    command.torque_scale = *torque_scale;
    thrust = weight + *torque_scale * torque;
  } else if (const auto weight_scale = LargestFittingScale(torque, weight, max_thrust_n_)) {
    // The weight cannot be held at this attitude: keep the attitude, give up height.
    command.correction_scale = 0.0;
    command.weight_scale = *weight_scale;
    thrust = torque + *weight_scale * weight;
  } else {
    // Nothing fits exactly: the nearest thrusts to weight + torque, rotor by rotor.
    command.correction_scale = 0.0;
    command.torque_scale = 0.0;
    command.weight_scale = 0.0;
    thrust = weight + torque;
  }
  command.saturated =
      command.correction_scale < 1.0 || command.torque_scale < 1.0 || command.weight_scale < 1.0;
  for (int i = 0; i < kNumRotors; ++i) {
    command.thrust_n[i] = std::clamp(thrust(i), 0.0, max_thrust_n_);
  }
  return command;
}

}  // namespace uavrecon::vehicle

namespace uavrecon::vehicle {

PitchRange HoverPitchRange(const Matrix6d& allocation, double max_thrust_n, double weight_n,
                           double margin_n) {
  const Matrix6d inverse = allocation.completeOrthogonalDecomposition().pseudoInverse();
  const auto fits = [&](double pitch_rad) {
    // Weight support in the body frame of R = Rz(yaw) Ry(pitch), any yaw.
    Vector6d wrench;
    wrench << -weight_n * std::sin(pitch_rad), 0.0, weight_n * std::cos(pitch_rad), 0.0, 0.0, 0.0;
    const Vector6d thrust = inverse * wrench;
    return thrust.minCoeff() >= margin_n && thrust.maxCoeff() <= max_thrust_n - margin_n;
  };
  PitchRange range;
  if (!fits(0.0)) return range;
  for (const double sign : {1.0, -1.0}) {
    double inside_rad = 0.0;
    double outside_rad = sign * std::numbers::pi / 2;
    for (int i = 0; i < 60; ++i) {
      const double mid_rad = 0.5 * (inside_rad + outside_rad);
      (fits(mid_rad) ? inside_rad : outside_rad) = mid_rad;
    }
    (sign > 0 ? range.max_rad : range.min_rad) = inside_rad;
  }
  return range;
}

}  // namespace uavrecon::vehicle
