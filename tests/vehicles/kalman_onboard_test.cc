#include "vehicles/estimators/kalman_onboard.h"

#include <doctest/doctest.h>

#include <cmath>

#include "engine/rotation.h"
#include "tests/vehicles/kalman_test_util.h"

namespace cfswarm {
namespace {

ImuSample Still() {
  ImuSample s;
  s.accel_B = {0, 0, 9.81};
  return s;
}

TEST_CASE("Kalman onboard: the controller flies the state of the previous task step") {
  KalmanOnboard onboard(test::ShippedKalmanParams(), 1000, 1000);
  onboard.Reset(Eigen::Vector3d(0, 0, 0.5), 0.3);
  CHECK(onboard.estimate().p_W.z() == doctest::Approx(0.5));
  // The initial quaternion comes from the firmware's fast cosine and sine (FastCos, FastSin),
  // which put the yaw 8e-6 rad short of 0.3, as on the Crazyflie.
  CHECK(onboard.estimate().rpy.z() == doctest::Approx(0.3).epsilon(5e-5));
  SensorReadings none;
  // The task runs once the gyro bias is found (not before 1 s).
  Tick k = 0;
  for (; !onboard.imu_path().bias_found(); ++k) onboard.Update(Still(), true, none, false, k);
  CHECK(k >= 1000);
  for (const Tick end = k + 100; k < end; ++k) onboard.Update(Still(), true, none, false, k);
  // A position measurement at tick k: fused by the task of tick k, flown from tick k + 1.
  SensorReadings mocap;
  mocap.mocap =
      MotionCaptureSample{Eigen::Vector3d(1.0, -2.0, 0.5), Eigen::Quaterniond::Identity(), false};
  const StateEstimate at_k = onboard.Update(Still(), true, mocap, false, k);
  CHECK(at_k.p_W.x() == doctest::Approx(0.0).scale(1).epsilon(1e-6));
  CHECK(onboard.estimator().output().p_W.x() == doctest::Approx(1.0).epsilon(1e-3));
  const StateEstimate at_next = onboard.Update(Still(), true, none, false, k + 1);
  CHECK(at_next.p_W.x() == doctest::Approx(1.0).epsilon(1e-3));
  CHECK(at_next.p_W.y() == doctest::Approx(-2.0).epsilon(1e-3));
}

TEST_CASE(
    "Kalman onboard: no task iteration before the gyro bias is found, as the stabilizer waits") {
  KalmanOnboard onboard(test::ShippedKalmanParams(), 1000, 1000);
  onboard.Reset(Eigen::Vector3d(0, 0, 0.5), 0.0);
  SensorReadings mocap;
  mocap.mocap =
      MotionCaptureSample{Eigen::Vector3d(1, 0, 0.5), Eigen::Quaterniond::Identity(), false};
  Tick k = 0;
  for (;; ++k) {
    onboard.Update(Still(), true, k % 10 == 0 ? mocap : SensorReadings{}, false, k);
    if (onboard.imu_path().bias_found()) break;
    REQUIRE(onboard.estimator().counters().predictions == 0);
    REQUIRE(onboard.estimate().p_W.x() == 0.0);
  }
  CHECK(k >= 1000);
  // The first iteration (the tick the bias was found) started the filter afresh, predicted over
  // no time and fused what the queue kept: its first measurements (a frame at tick 0 among them);
  // the rest of the wait was dropped.
  const std::int64_t queued = 2 * (k + 1) + k / 10 + 1;  // gyro and accel per tick, 100 Hz frames
  CHECK(onboard.estimator().counters().dropped == queued - test::ShippedKalmanParams().queue_size);
  CHECK(onboard.estimator().counters().predictions == 1);
  CHECK(onboard.estimator().output().p_W.x() == doctest::Approx(1.0).epsilon(0.01));
  CHECK(onboard.estimator().output().v_W.norm() < 1e-3);
}

TEST_CASE("Kalman onboard: at rest with extPose the estimate settles on the truth") {
  KalmanOnboard onboard(test::ShippedKalmanParams(), 1000, 1000);
  const Eigen::Vector3d p(0.3, 0.4, 0.015);
  const Eigen::Quaterniond q = FromEulerZyx(0.02, -0.01, 1.2);
  // Started at the true yaw, as crazyswarm2 sets kalman.initialYaw: on the ground the firmware
  // pulls the attitude towards the initial one at every prediction (attitudeReversion).
  onboard.Reset(Eigen::Vector3d::Zero(), 1.2);
  ImuSample imu;
  imu.accel_B = q.conjugate() * Eigen::Vector3d(0, 0, 9.81);
  for (Tick k = 0; k < 3000; ++k) {
    SensorReadings r;
    if (k % 10 == 0) r.mocap = MotionCaptureSample{p, q, true};
    onboard.Update(imu, true, r, false, k);
  }
  const StateEstimate& e = onboard.estimate();
  CHECK((e.p_W - p).norm() < 1e-3);
  // A tilt error left by the reversion leaks g x error into the ground-mode prediction.
  CHECK(e.v_W.norm() < 5e-3);
  // Within the firmware's attitude dead band (docs/model.md §13.4).
  CHECK(e.q_WB.angularDistance(q) < 3e-3);
  CHECK(onboard.estimator().core().data().P(kKalmanX, kKalmanX) < 1e-4f);
  CHECK(onboard.imu_path().bias_found());
}

}  // namespace
}  // namespace cfswarm
