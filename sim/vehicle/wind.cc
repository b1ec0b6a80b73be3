#include "sim/vehicle/wind.h"

#include <cmath>
#include <numbers>

#include "base/check.h"

namespace uavrecon::vehicle {

GustWind::GustWind(const Eigen::Vector3d& constant_velocity_m_s, double gust_stddev_m_s,
                   double gust_time_constant_s, uint64_t seed)
    : constant_velocity_m_s_(constant_velocity_m_s),
      gust_stddev_m_s_(gust_stddev_m_s),
      gust_time_constant_s_(gust_time_constant_s),
      engine_(seed) {
  UAVRECON_CHECK(gust_stddev_m_s >= 0.0);
  UAVRECON_CHECK(gust_stddev_m_s == 0.0 || gust_time_constant_s > 0.0);
  if (gust_stddev_m_s_ > 0.0) {
    for (int axis = 0; axis < 3; ++axis) gust_m_s_(axis) = gust_stddev_m_s_ * StandardNormal();
  }
}

void GustWind::Advance(double dt_s) {
  if (gust_stddev_m_s_ == 0.0) return;
  const double decay = std::exp(-dt_s / gust_time_constant_s_);
  const double drive_m_s = gust_stddev_m_s_ * std::sqrt(1.0 - decay * decay);
  for (int axis = 0; axis < 3; ++axis) {
    gust_m_s_(axis) = decay * gust_m_s_(axis) + drive_m_s * StandardNormal();
  }
}

double GustWind::StandardNormal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  // Two uniforms from the top 53 bits; u1 in (0, 1] so the logarithm is finite.
  constexpr double kInv2Pow53 = 1.0 / 9007199254740992.0;
  const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * kInv2Pow53;
  const double u2 = static_cast<double>(engine_() >> 11) * kInv2Pow53;
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle_rad = 2.0 * std::numbers::pi * u2;
  spare_normal_ = radius * std::sin(angle_rad);
  has_spare_normal_ = true;
  return radius * std::cos(angle_rad);
}

}  // namespace uavrecon::vehicle
