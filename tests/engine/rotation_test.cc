#include "engine/rotation.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace cfswarm {
namespace {

TEST_CASE("Rotation conventions: positive roll tilts thrust toward -y, positive pitch toward +x") {
  const double a = 0.3;
  const Eigen::Vector3d up_roll = FromEulerZyx(a, 0, 0) * Eigen::Vector3d::UnitZ();
  CHECK((up_roll - Eigen::Vector3d(0, -std::sin(a), std::cos(a))).norm() < 1e-15);
  const Eigen::Vector3d up_pitch = FromEulerZyx(0, a, 0) * Eigen::Vector3d::UnitZ();
  CHECK((up_pitch - Eigen::Vector3d(std::sin(a), 0, std::cos(a))).norm() < 1e-15);
  // Positive yaw turns body x from world x toward world y (ENU, counter-clockwise from above).
  const Eigen::Vector3d x_yaw = FromEulerZyx(0, 0, a) * Eigen::Vector3d::UnitX();
  CHECK((x_yaw - Eigen::Vector3d(std::cos(a), std::sin(a), 0)).norm() < 1e-15);
}

TEST_CASE("Rotation: ZYX Euler angles round-trip, and the composition order is yaw, pitch, roll") {
  for (double roll : {-2.5, -0.4, 0.0, 0.7, 3.0}) {
    for (double pitch : {-1.4, -0.3, 0.0, 0.5, 1.2}) {
      for (double yaw : {-3.0, -1.0, 0.0, 0.2, 2.9}) {
        const Eigen::Quaterniond q = FromEulerZyx(roll, pitch, yaw);
        const Eigen::Vector3d rpy = EulerZyx(q);
        CAPTURE(roll);
        CAPTURE(pitch);
        CAPTURE(yaw);
        CHECK(rpy.x() == doctest::Approx(roll).epsilon(1e-9));
        CHECK(rpy.y() == doctest::Approx(pitch).epsilon(1e-9));
        CHECK(rpy.z() == doctest::Approx(yaw).epsilon(1e-9));
        // R = Rz(yaw) Ry(pitch) Rx(roll), written out.
        const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch),
                     sp = std::sin(pitch), cy = std::cos(yaw), sy = std::sin(yaw);
        Eigen::Matrix3d R;
        R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
            sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
            -sp, cp * sr, cp * cr;
        CHECK((q.toRotationMatrix() - R).norm() < 1e-12);
      }
    }
  }
}

TEST_CASE("WrapPi maps any angle onto the half-open interval from -pi to pi") {
  CHECK(WrapPi(0.0) == 0.0);
  CHECK(WrapPi(M_PI) == doctest::Approx(M_PI));
  CHECK(WrapPi(-M_PI) == doctest::Approx(M_PI));
  CHECK(WrapPi(3.5) == doctest::Approx(3.5 - 2 * M_PI).epsilon(1e-12));
  CHECK(WrapPi(-3.5) == doctest::Approx(2 * M_PI - 3.5).epsilon(1e-12));
  CHECK(WrapPi(7 * M_PI + 0.1) == doctest::Approx(-M_PI + 0.1).epsilon(1e-9));
  for (double a = -20.0; a < 20.0; a += 0.01) {
    const double w = WrapPi(a);
    REQUIRE(w > -M_PI);
    REQUIRE(w <= M_PI);
    // Same angle: differs by a whole number of turns.
    const double turns = (a - w) / (2 * M_PI);
    REQUIRE(std::abs(turns - std::round(turns)) < 1e-9);
  }
}

}  // namespace
}  // namespace cfswarm

namespace cfswarm {

TEST_CASE("RotatedZ is the z component of Eigen's q * v, bit for bit") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5), len(-0.2, 0.2);
  for (int k = 0; k < 100000; ++k) {
    // Unit and not quite unit quaternions, vectors of a drone's size and larger.
    Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
    if (k % 2 == 0) q.normalize();
    const Eigen::Vector3d v = k % 3 == 0 ? Eigen::Vector3d(u(rng), u(rng), u(rng))
                                         : Eigen::Vector3d(len(rng), len(rng), len(rng));
    const double full = (q * v).z(), z = RotatedZ(q, v);
    REQUIRE(std::memcmp(&full, &z, sizeof z) == 0);
  }
}

}  // namespace cfswarm
