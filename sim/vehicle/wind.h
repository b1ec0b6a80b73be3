// Wind at the vehicle: a constant velocity plus gusts, each axis an independent first-order
// Gauss-Markov process (Ornstein-Uhlenbeck) with stationary standard deviation sigma and time
// constant tau. Discretised exactly for a fixed step dt:
//   g[k+1] = a g[k] + sigma sqrt(1 - a^2) xi[k],   a = exp(-dt / tau),   xi ~ N(0, 1)
// and started from the stationary distribution (g[0] ~ N(0, sigma^2)), so the gust statistics
// do not depend on the sim time. This is the first-order form of the gust models in MIL-F-8785C
// reduced to one time constant per axis.
//
// Randomness comes only from the seed given to the constructor: a std::mt19937_64 (whose output
// sequence the C++ standard fixes) feeding our own Box-Muller transform (std::normal_distribution
// is implementation-defined). The same seed gives the same gusts bit for bit on one build.
//
// Thread-safety: a GustWind is a value with no shared state; distinct objects may be used from
// distinct threads, one object needs external synchronisation.
#ifndef UAVRECON_SIM_VEHICLE_WIND_H_
#define UAVRECON_SIM_VEHICLE_WIND_H_

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace uavrecon::vehicle {

class GustWind {
 public:
  // Requires gust_stddev_m_s >= 0 and, when it is > 0, gust_time_constant_s > 0.
  GustWind(const Eigen::Vector3d& constant_velocity_m_s, double gust_stddev_m_s,
           double gust_time_constant_s, uint64_t seed);

  // Current wind velocity in the world frame: constant plus gust.
  Eigen::Vector3d velocity_m_s() const { return constant_velocity_m_s_ + gust_m_s_; }
  const Eigen::Vector3d& gust_m_s() const { return gust_m_s_; }

  // Advances the gust process by dt_s > 0.
  void Advance(double dt_s);

 private:
  double StandardNormal();

  Eigen::Vector3d constant_velocity_m_s_;
  double gust_stddev_m_s_;
  double gust_time_constant_s_;
  std::mt19937_64 engine_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
  Eigen::Vector3d gust_m_s_ = Eigen::Vector3d::Zero();
};

}  // namespace uavrecon::vehicle

#endif  // UAVRECON_SIM_VEHICLE_WIND_H_
