#include "vehicles/crazyflie2_params.h"

#include <cmath>
#include <stdexcept>

namespace cfswarm {

RotorLayout MakeRotorLayout(const Crazyflie2Params& params) {
  const double a = params.arm_length_m / std::sqrt(2.0);
  const double h = params.rotor_height_m;
  RotorLayout layout;
  layout.p_B = {Eigen::Vector3d(+a, -a, h), Eigen::Vector3d(-a, -a, h), Eigen::Vector3d(-a, +a, h),
                Eigen::Vector3d(+a, +a, h)};
  layout.spin = {+1.0, -1.0, +1.0, -1.0};
  return layout;
}

}  // namespace cfswarm
