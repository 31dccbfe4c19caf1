#include "vehicles/estimators/kalman_core.h"

#include <doctest/doctest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "engine/random.h"
#include "engine/rotation.h"
#include "tests/vehicles/kalman_test_util.h"
#include "vehicles/estimators/kalman_estimator.h"

namespace cfswarm {
namespace {

using test::ShippedKalmanParams;

TEST_CASE("Kalman: the shipped parameters are the firmware's defaults") {
  const KalmanParams p = ShippedKalmanParams();
  CHECK(p.core.std_initial_position_xy == 100.0f);
  CHECK(p.core.proc_noise_acc_xy == 0.5f);
  CHECK(p.core.proc_noise_acc_z == 1.0f);
  CHECK(p.core.meas_noise_gyro_rp == 0.1f);
  CHECK(p.core.max_covariance == 100.0f);
  CHECK(p.core.min_covariance == 1e-6f);
  CHECK(p.task_rate_hz == 1000);
  CHECK(p.predict_rate_hz == 100);
  CHECK(p.flow.npix == 35.0f);
  CHECK(p.drivers.ext_pos_std_dev_m == 0.01f);
}

TEST_CASE("Kalman: Init sets the initial variances and the attitude of the initial yaw") {
  KalmanCoreParams p = ShippedKalmanParams().core;
  p.initial_p_W = {1, 2, 0.5f};
  p.initial_yaw_rad = 0.8f;
  KalmanCore core(p);
  core.Init(42);
  const KalmanCoreData& d = core.data();
  CHECK(d.S(kKalmanX) == 1.0f);
  CHECK(d.S(kKalmanZ) == 0.5f);
  CHECK(d.P(kKalmanX, kKalmanX) == doctest::Approx(1e4));
  CHECK(d.P(kKalmanZ, kKalmanZ) == doctest::Approx(1.0));
  CHECK(d.P(kKalmanPX, kKalmanPX) == doctest::Approx(1e-4));
  CHECK(d.P(kKalmanD2, kKalmanD2) == doctest::Approx(1e-4));
  CHECK(d.P(kKalmanX, kKalmanY) == 0.0f);
  // The firmware's fast cosine and sine of 0.4 (the table's entries 160/161 and 16/17 of 512,
  // interpolated at 0.5949 and 0.2676), not the exact 0.9210610 and 0.3894183.
  CHECK(d.q[0] == doctest::Approx(0.9210442).epsilon(2e-7));
  CHECK(d.q[3] == doctest::Approx(0.3894113).epsilon(2e-7));
  // The firmware leaves R at the identity until the first finalization.
  CHECK(d.R == Eigen::Matrix3f::Identity());
  CHECK(d.last_prediction_ms == 42u);
}

// The continuous kinematics the filter discretises: p' = R v_B, v_B' = f_B - w x v_B + R^T g_W,
// q' = q (x) (0, w / 2), integrated with RK4.
struct Kinematics {
  Eigen::Vector3d p_W;
  Eigen::Vector3d v_B;
  Eigen::Quaterniond q_WB;
};

template <class Gyro, class Force>
Kinematics Integrate(Kinematics s, double t_end, double h, Gyro gyro, Force force) {
  const Eigen::Vector3d g_W(0, 0, -9.81);
  struct D {
    Eigen::Vector3d p, v;
    Eigen::Vector4d q;  // (w, x, y, z)
  };
  auto deriv = [&](double t, const Eigen::Vector3d& v, const Eigen::Vector4d& q4) {
    const Eigen::Quaterniond q(q4(0), q4(1), q4(2), q4(3));
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    const Eigen::Vector3d w = gyro(t);
    D d;
    d.p = R * v;
    d.v = force(t) - w.cross(v) + R.transpose() * g_W;
    const Eigen::Quaterniond qd = q * Eigen::Quaterniond(0, w.x(), w.y(), w.z());
    d.q = 0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
    return d;
  };
  Eigen::Vector4d q(s.q_WB.w(), s.q_WB.x(), s.q_WB.y(), s.q_WB.z());
  const int steps = static_cast<int>(std::llround(t_end / h));
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    const D k1 = deriv(t, s.v_B, q);
    const D k2 = deriv(t + h / 2, s.v_B + h / 2 * k1.v, q + h / 2 * k1.q);
    const D k3 = deriv(t + h / 2, s.v_B + h / 2 * k2.v, q + h / 2 * k2.q);
    const D k4 = deriv(t + h, s.v_B + h * k3.v, q + h * k3.q);
    s.p_W += h / 6 * (k1.p + 2 * k2.p + 2 * k3.p + k4.p);
    s.v_B += h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
    q += h / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q);
    q.normalize();
  }
  s.q_WB = Eigen::Quaterniond(q(0), q(1), q(2), q(3));
  return s;
}

struct PredictionError {
  double position_m;
  double velocity_mps;
  double attitude_rad;
};

// Runs the estimator task on IMU samples only (1 kHz, the firmware's stream) and compares with the
// exact integration of the same signals.
template <class Gyro, class Force>
PredictionError PredictOnly(int predict_rate_hz, bool flying, Gyro gyro, Force force) {
  KalmanParams params = ShippedKalmanParams();
  params.predict_rate_hz = predict_rate_hz;
  params.core.attitude_reversion = 0;  // the pure prediction
  const Eigen::Vector3d p0(0.5, -0.3, 1.0);
  const double yaw0 = 0.3;
  KalmanEstimator estimator(params, 1000, p0, yaw0);
  const int ticks = 2000;
  for (int k = 0; k <= ticks; ++k) {
    const double t = k * 1e-3;
    estimator.Enqueue(GyroSample{gyro(t).template cast<float>()});
    estimator.Enqueue(AccelSample{force(t).template cast<float>()});
    estimator.Run(k, flying);
  }
  const Kinematics truth = Integrate({p0, Eigen::Vector3d::Zero(), FromEulerZyx(0, 0, yaw0)},
                                     ticks * 1e-3, 1e-4, gyro, force);
  const KalmanOutput& out = estimator.output();
  PredictionError e;
  e.position_m = (out.p_W - truth.p_W).norm();
  e.velocity_mps = (out.v_W - truth.q_WB * truth.v_B).norm();
  e.attitude_rad = out.q_WB.angularDistance(truth.q_WB);
  REQUIRE(estimator.counters().resets == 0);
  REQUIRE(estimator.flying() == flying);
  return e;
}

TEST_CASE("Kalman: FastSin and FastCos interpolate the firmware's table of 512 steps a turn") {
  // Exact at the nodes, including the table's rounding to 8 decimals: sin(2 pi 16 / 512).
  CHECK(FastSin(0.0f) == 0.0f);
  CHECK(FastCos(0.0f) == 1.0f);
  CHECK(FastSin(static_cast<float>(2 * M_PI * 16 / 512)) ==
        doctest::Approx(0.19509032).epsilon(2e-7));
  // Between them linear: cos(0.2) lies at 0.2975 between the entries 144 (0.98078528) and 145
  // (0.97831737), which gives 0.9800511 (the exact cosine is 0.9800666).
  CHECK(FastCos(0.2f) ==
        doctest::Approx(0.98078528 * 0.70249 + 0.97831737 * 0.29751).epsilon(2e-7));
  CHECK(std::fabs(FastCos(0.2f) - std::cos(0.2)) > 1e-5);
  // Periodic, odd and even as the functions they approximate; the error of the interpolation is at
  // most (2 pi / 512)^2 / 8 = 1.9e-5.
  double worst = 0;
  for (int i = -40000; i <= 40000; ++i) {
    const float x = static_cast<float>(i) * 1e-4f;
    worst = std::max(worst, std::fabs(FastCos(x) - std::cos(static_cast<double>(x))));
    worst = std::max(worst, std::fabs(FastSin(x) - std::sin(static_cast<double>(x))));
  }
  CHECK(worst < 1.9e-5);
  CHECK(worst > 1.8e-5);
  CHECK(FastSin(-0.3f) == doctest::Approx(-FastSin(0.3f)).epsilon(1e-6));
  CHECK(FastCos(0.3f + static_cast<float>(2 * M_PI)) ==
        doctest::Approx(FastCos(0.3f)).epsilon(1e-5));
}

TEST_CASE("Kalman: a scalar update leaves the covariance exactly symmetric") {
  // The firmware computes p = 0.5 P_ij + 0.5 P_ji + (K_i r) K_j once per pair i <= j and writes it
  // to both entries; (K_j r) K_i rounds differently for some pairs, so a dense gain would leave
  // the two triangles a rounding apart if each were computed on its own.
  KalmanCore core(ShippedKalmanParams().core);
  core.Init(0);
  Rng rng(7);
  KalmanMatrix L;
  for (int i = 0; i < kKalmanDim; ++i) {
    for (int j = 0; j < kKalmanDim; ++j) L(i, j) = static_cast<float>(0.1 * rng.Normal());
  }
  core.mutable_data().P = L * L.transpose() + 0.01f * KalmanMatrix::Identity();
  core.mutable_data().P = (0.5f * core.data().P + 0.5f * core.data().P.transpose()).eval();
  for (int n = 0; n < 200; ++n) {
    KalmanRow h;
    for (int i = 0; i < kKalmanDim; ++i) h(i) = static_cast<float>(rng.Normal());
    core.ScalarUpdate(h, static_cast<float>(rng.Normal()), 0.05f);
    REQUIRE(core.data().P == core.data().P.transpose());
  }
}

TEST_CASE("Kalman: P h' is summed in index order, as the firmware's matrix product") {
  // Row 0 of P is (1, 2^-24, 2^-24, 2^-24, 2^-24, 0...): in index order each 2^-24 is half an ulp
  // of 1 and rounds away (ties to even), so (P h')_0 = 1 for h = (1, 1, 1, 1, 1, 0...); any other
  // grouping adds two of them first and gets 1 + 2^-23 or more. Rows 1-4 are (2^-24, ..., 1 on the
  // diagonal): 1 too. Then h P h' + r = 5 + 3 = 8 and every gain is 1/8 exactly.
  KalmanCore core(ShippedKalmanParams().core);
  core.Init(0);
  KalmanMatrix& P = core.mutable_data().P;
  P.setZero();
  const float tiny = std::ldexp(1.0f, -24);
  for (int k = 1; k <= 4; ++k) {
    P(0, k) = P(k, 0) = tiny;
    P(k, k) = 1;
  }
  P(0, 0) = 1;
  for (int k = 5; k < kKalmanDim; ++k) P(k, k) = 1;
  core.mutable_data().S.setZero();
  KalmanRow h = KalmanRow::Zero();
  h.head<5>().setOnes();
  core.ScalarUpdate(h, 1.0f, std::sqrt(3.0f));
  for (int k = 0; k < 5; ++k) CHECK(core.data().S(k) == 0.125f);
}

TEST_CASE("Kalman: prediction alone follows the exact integration of the IMU stream") {
  const auto gyro = [](double t) {
    return Eigen::Vector3d(0.2 * std::sin(1.3 * t), 0.15 * std::cos(0.9 * t),
                           0.4 * std::sin(0.7 * t + 1));
  };
  SUBCASE("on the ground: the whole accelerometer") {
    const auto force = [](double t) {
      return Eigen::Vector3d(0.5 * std::sin(1.1 * t), -0.4 * std::cos(1.7 * t),
                             9.81 + 0.8 * std::sin(2.3 * t));
    };
    const PredictionError coarse = PredictOnly(100, false, gyro, force);
    const PredictionError fine = PredictOnly(500, false, gyro, force);
    MESSAGE("100 Hz: ", coarse.position_m, " m, ", coarse.velocity_mps, " m/s, ",
            coarse.attitude_rad, " rad; 500 Hz: ", fine.position_m, " m, ", fine.velocity_mps,
            " m/s, ", fine.attitude_rad, " rad");
    // Forward Euler at 10 ms over 2 s: first-order errors of about 2 cm and 2 cm/s. The attitude
    // error is the IMU's own: a sample stands for the millisecond after it (0.5 ms of lag).
    CHECK(coarse.position_m < 0.03);
    CHECK(coarse.velocity_mps < 0.03);
    CHECK(coarse.attitude_rad < 1e-3);
    // The error is the discretisation's: it shrinks with the prediction period.
    CHECK(fine.position_m < coarse.position_m / 3);
    CHECK(fine.velocity_mps < coarse.velocity_mps / 3);
  }
  SUBCASE("in flight: thrust along body z only") {
    const auto force = [](double t) {
      return Eigen::Vector3d(0, 0, 9.81 + 0.8 * std::sin(2.3 * t));
    };
    const PredictionError coarse = PredictOnly(100, true, gyro, force);
    const PredictionError fine = PredictOnly(500, true, gyro, force);
    MESSAGE("100 Hz: ", coarse.position_m, " m, ", coarse.velocity_mps, " m/s, ",
            coarse.attitude_rad, " rad; 500 Hz: ", fine.position_m, " m, ", fine.velocity_mps,
            " m/s");
    CHECK(coarse.position_m < 0.03);
    CHECK(coarse.velocity_mps < 0.03);
    CHECK(coarse.attitude_rad < 1e-3);
    CHECK(fine.position_m < coarse.position_m / 3);
    CHECK(fine.velocity_mps < coarse.velocity_mps / 3);
  }
}

// One prediction of `data` over dt, as the error of the result with respect to `nominal_after`:
// position and body velocity differences, and the body-frame rotation vector of the attitude.
Eigen::Matrix<double, kKalmanDim, 1> PredictedError(const KalmanCoreParams& params,
                                                    const KalmanCoreData& data,
                                                    const KalmanCoreData& nominal_after,
                                                    const Eigen::Vector3f& acc,
                                                    const Eigen::Vector3f& gyro, bool flying) {
  KalmanCore core(params);
  core.mutable_data() = data;
  core.mutable_data().last_prediction_ms = 0;
  core.Predict(acc, gyro, 10, flying);
  Eigen::Matrix<double, kKalmanDim, 1> e;
  e.head<6>() = (core.data().S.head<6>() - nominal_after.S.head<6>()).cast<double>();
  e.tail<3>() = test::RotationVector(test::ToQuat(nominal_after.q), test::ToQuat(core.data().q));
  return e;
}

TEST_CASE("Kalman: the prediction's Jacobian matches finite differences of the prediction") {
  KalmanCoreParams params = ShippedKalmanParams().core;
  // The reversion towards the initial attitude on the ground is not part of the linearisation.
  params.attitude_reversion = 0;
  KalmanCoreData data;
  data.S << 0.3f, -0.2f, 1.1f, 0.4f, -0.3f, 0.2f, 0, 0, 0;
  test::SetAttitude(&data, FromEulerZyx(0.2, -0.15, 0.7));
  const Eigen::Vector3f gyro(0.8f, -0.5f, 1.2f);
  const Eigen::Vector3f acc(0.3f, -0.2f, 9.5f);
  const float dt = 0.01f;
  for (const bool flying : {false, true}) {
    CAPTURE(flying);
    KalmanCore core(params);
    core.mutable_data() = data;
    const KalmanMatrix A = core.PredictionJacobian(gyro, dt, flying);
    core.mutable_data().last_prediction_ms = 0;
    core.Predict(acc, gyro, 10, flying);
    const KalmanCoreData nominal_after = core.data();
    Eigen::Matrix<double, kKalmanDim, kKalmanDim> fd;
    const double delta = 1e-3;
    for (int j = 0; j < kKalmanDim; ++j) {
      fd.col(j) = (PredictedError(params, test::Perturbed(data, j, delta), nominal_after, acc, gyro,
                                  flying) -
                   PredictedError(params, test::Perturbed(data, j, -delta), nominal_after, acc,
                                  gyro, flying)) /
                  (2 * delta);
    }
    // Position and velocity rows: exact for the Euler step, up to the acceleration's dt^2 / 2
    // term the firmware leaves out of the position-from-attitude entries (g dt^2 / 2 = 5e-4).
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < kKalmanDim; ++j) {
        CAPTURE(i);
        CAPTURE(j);
        CHECK(std::abs(static_cast<double>(A(i, j)) - fd(i, j)) < 7e-4);
      }
    }
    // Attitude rows: nothing but the attitude error moves the attitude.
    CHECK(fd.block<3, 6>(6, 0).cwiseAbs().maxCoeff() < 1e-4);
    CHECK(A.block<3, 6>(6, 0).cwiseAbs().maxCoeff() == 0.0f);
    // The attitude block. The exact error dynamics rotate the error by -w dt (finite differences
    // give that); the firmware's block is the second-order rotation by -w dt / 2, because it
    // feeds half the angle ("Rodrigues parameters") to the exponential (docs/model.md §13).
    const Eigen::Vector3d wdt = (gyro * dt).cast<double>();
    const Eigen::Matrix3d full =
        Eigen::AngleAxisd(-wdt.norm(), wdt.normalized()).toRotationMatrix();
    const Eigen::Matrix3d half =
        Eigen::AngleAxisd(-wdt.norm() / 2, wdt.normalized()).toRotationMatrix();
    CHECK((fd.block<3, 3>(6, 6) - full).cwiseAbs().maxCoeff() < 1e-4);
    CHECK((A.block<3, 3>(6, 6).cast<double>() - half).cwiseAbs().maxCoeff() < 1e-6);
  }
}

TEST_CASE("Kalman: the process noise added over dt follows its closed form") {
  const KalmanCoreParams p = ShippedKalmanParams().core;
  KalmanCore core(p);
  core.Init(0);
  // Small variances, so that float resolves the increments (and above MIN_COVARIANCE, so the
  // bounds leave them alone).
  core.mutable_data().P = KalmanMatrix::Identity() * 1e-5f;
  const KalmanMatrix before = core.data().P;
  core.AddProcessNoise(7);
  const double dt = 0.007;
  const KalmanMatrix& P = core.data().P;
  const double acc_xy = 0.5, acc_z = 1.0, gyro = 0.1;
  CHECK(P(kKalmanX, kKalmanX) - before(kKalmanX, kKalmanX) ==
        doctest::Approx(std::pow(acc_xy * dt * dt, 2)).epsilon(1e-2));
  CHECK(P(kKalmanPX, kKalmanPX) - before(kKalmanPX, kKalmanPX) ==
        doctest::Approx(std::pow(acc_xy * dt, 2)).epsilon(1e-3));
  CHECK(P(kKalmanPZ, kKalmanPZ) - before(kKalmanPZ, kKalmanPZ) ==
        doctest::Approx(std::pow(acc_z * dt, 2)).epsilon(1e-3));
  CHECK(P(kKalmanD2, kKalmanD2) - before(kKalmanD2, kKalmanD2) ==
        doctest::Approx(std::pow(gyro * dt, 2)).epsilon(1e-3));
  // A second call at the same time adds nothing.
  const KalmanMatrix again = P;
  core.AddProcessNoise(7);
  CHECK(core.data().P == again);
}

TEST_CASE("Kalman: a scalar update follows the Kalman gain's closed form and the bounds") {
  const KalmanCoreParams p = ShippedKalmanParams().core;
  KalmanCore core(p);
  core.Init(0);
  KalmanRow h = KalmanRow::Zero();
  h(kKalmanZ) = 2.0f;  // a gain of 2 on z
  const double pzz = 1.0, r = 0.3 * 0.3;
  core.ScalarUpdate(h, 0.5f, 0.3f);
  // K = P h' / (h P h' + r); z += K e; Pzz+ = Pzz r / (4 Pzz + r).
  const double k = 2 * pzz / (4 * pzz + r);
  CHECK(core.data().S(kKalmanZ) == doctest::Approx(0.5 * k).epsilon(1e-6));
  CHECK(core.data().P(kKalmanZ, kKalmanZ) ==
        doctest::Approx(pzz * r / (4 * pzz + r)).epsilon(1e-5));
  // The initial 100 m standard deviation of x is cut to MAX_COVARIANCE (10 m) by the bounds.
  CHECK(core.data().P(kKalmanX, kKalmanX) == p.max_covariance);
  CHECK(core.data().is_updated);

  SUBCASE("a variance that would fall below MIN_COVARIANCE is raised to it") {
    for (int i = 0; i < 50; ++i) core.ScalarUpdate(h, 0.0f, 1e-5f);
    CHECK(core.data().P(kKalmanZ, kKalmanZ) == p.min_covariance);
  }
  SUBCASE("a non-finite measurement is not fused") {
    const KalmanCoreData before = core.data();
    core.ScalarUpdate(h, std::nanf(""), 0.3f);
    core.ScalarUpdate(h, 1.0f, std::numeric_limits<float>::infinity());
    CHECK(core.data().S == before.S);
    CHECK(core.data().P == before.P);
  }
}

TEST_CASE("Kalman: Finalize moves the attitude error into q and rotates the covariance") {
  const KalmanCoreParams p = ShippedKalmanParams().core;
  KalmanCore core(p);
  core.Init(0);
  KalmanCoreData& d = core.mutable_data();
  test::SetAttitude(&d, FromEulerZyx(0.1, 0.2, 0.3));
  const Eigen::Quaterniond q_before = test::ToQuat(d.q);
  d.P(kKalmanX, kKalmanX) = d.P(kKalmanY, kKalmanY) = 1.0f;  // within the bounds
  d.P(kKalmanD0, kKalmanD1) = d.P(kKalmanD1, kKalmanD0) = 2e-5f;
  d.P(kKalmanX, kKalmanD2) = d.P(kKalmanD2, kKalmanX) = 3e-3f;
  const Eigen::Vector3f v(0.02f, -0.01f, 0.03f);
  d.S.segment<3>(kKalmanD0) = v;
  d.is_updated = true;
  const KalmanMatrix P_before = d.P;
  REQUIRE(core.Finalize());
  // q <- q (x) exp(v), body frame.
  const Eigen::Vector3d vd = v.cast<double>();
  const Eigen::Quaterniond expected =
      q_before * Eigen::Quaterniond(Eigen::AngleAxisd(vd.norm(), vd.normalized()));
  CHECK(test::ToQuat(core.data().q).angularDistance(expected) < 1e-6);
  CHECK(core.data().S.segment<3>(kKalmanD0).isZero());
  CHECK(core.data().R.isApprox(expected.toRotationMatrix().cast<float>(), 1e-5f));
  // Sigma+ = A Sigma A' with A the second-order rotation by -v/2 on the attitude block.
  Eigen::Matrix<double, kKalmanDim, kKalmanDim> A =
      Eigen::Matrix<double, kKalmanDim, kKalmanDim>::Identity();
  const Eigen::Vector3d dd = vd / 2;
  Eigen::Matrix3d skew;
  skew << 0, -dd.z(), dd.y(), dd.z(), 0, -dd.x(), -dd.y(), dd.x(), 0;
  A.block<3, 3>(6, 6) = Eigen::Matrix3d::Identity() - skew + skew * skew / 2;
  const Eigen::Matrix<double, kKalmanDim, kKalmanDim> expected_P =
      A * P_before.cast<double>() * A.transpose();
  CHECK((core.data().P.cast<double>() - expected_P).cwiseAbs().maxCoeff() < 1e-9);
  // Nothing new: nothing to do.
  CHECK_FALSE(core.Finalize());
  // An error below 0.1 mrad is dropped, not applied.
  core.mutable_data().S(kKalmanD0) = 5e-5f;
  core.mutable_data().is_updated = true;
  const Eigen::Quaterniond q_now = test::ToQuat(core.data().q);
  REQUIRE(core.Finalize());
  CHECK(test::ToQuat(core.data().q).angularDistance(q_now) == 0.0);
  CHECK(core.data().S(kKalmanD0) == 0.0f);
}

TEST_CASE("Kalman: 10^6 attitude resets keep the covariance symmetric positive definite") {
  const KalmanCoreParams p = ShippedKalmanParams().core;
  KalmanCore core(p);
  core.Init(0);
  Rng rng(7);
  auto normal = [&](double s) { return static_cast<float>(s * rng.Normal()); };
  std::uint32_t now_ms = 0;
  int resets = 0;
  int not_finalized = 0;
  double min_eigenvalue = 1e9;
  for (int i = 1; i <= 1'000'000; ++i) {
    if (i % 10 == 0) {
      now_ms += 10;
      const Eigen::Vector3f gyro(normal(1.0), normal(1.0), normal(1.0));
      const Eigen::Vector3f acc(normal(0.5), normal(0.5), 9.81f + normal(0.5));
      core.Predict(acc, gyro, now_ms, i % 20 == 0);
      core.AddProcessNoise(now_ms);
    }
    // An attitude measurement with a random axis and a position measurement: each step moves a
    // random attitude error into q and rotates the covariance.
    KalmanRow h = KalmanRow::Zero();
    h(kKalmanD0 + static_cast<int>(rng.NextU64() % 3)) = 1;
    core.ScalarUpdate(h, normal(0.02), 4.5e-3f);
    KalmanRow hp = KalmanRow::Zero();
    hp(static_cast<int>(rng.NextU64() % 3)) = 1;
    core.ScalarUpdate(hp, normal(0.01), 0.01f);
    // Keep the states small (the test is about the covariance).
    core.mutable_data().S.head<6>() *= 0.5f;
    if (core.data().S.segment<3>(kKalmanD0).cwiseAbs().maxCoeff() > p.finalize_min_error_rad) {
      ++resets;
    }
    if (!core.Finalize()) ++not_finalized;
    if (i % 1000 == 0) {
      const KalmanMatrix& P = core.data().P;
      REQUIRE(P == P.transpose());
      REQUIRE(P.allFinite());
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, kKalmanDim, kKalmanDim>> eig(
          P.cast<double>());
      min_eigenvalue = std::min(min_eigenvalue, eig.eigenvalues().minCoeff());
      REQUIRE(eig.eigenvalues().minCoeff() > 0);
    }
  }
  MESSAGE(resets, " attitude resets; smallest eigenvalue seen ", min_eigenvalue);
  CHECK(not_finalized == 0);
  CHECK(resets > 900'000);
  const Eigen::LLT<Eigen::Matrix<double, kKalmanDim, kKalmanDim>> llt(core.data().P.cast<double>());
  CHECK(llt.info() == Eigen::Success);
}

TEST_CASE("Kalman: the supervisor's bounds reset the filter at the next iteration") {
  KalmanParams params = ShippedKalmanParams();
  KalmanEstimator estimator(params, 1000, Eigen::Vector3d(0, 0, 0), 0);
  estimator.Run(0, false);
  // A position measurement beyond maxPos (100 m) pulls the state out of bounds.
  PositionMeasurement far;
  far.p_W = {150, 0, 0};
  far.std_dev_m = 0.01f;
  estimator.Enqueue(far);
  estimator.Run(1, false);
  CHECK(estimator.core().data().S(kKalmanX) > 100.0f);
  CHECK(estimator.counters().resets == 1);
  estimator.Run(2, false);
  CHECK(estimator.core().data().S(kKalmanX) == 0.0f);
  CHECK(estimator.core().data().P(kKalmanX, kKalmanX) == doctest::Approx(1e4));
}

TEST_CASE("Kalman: the task's rates: prediction at 100 Hz, process noise and fusion every ms") {
  KalmanParams params = ShippedKalmanParams();
  KalmanEstimator estimator(params, 1000, Eigen::Vector3d(0, 0, 0), 0);
  for (Tick k = 0; k <= 1000; ++k) {
    estimator.Enqueue(GyroSample{});
    estimator.Enqueue(AccelSample{Eigen::Vector3f(0, 0, 9.81f)});
    estimator.Run(k, false);
  }
  // Ticks 0, 10, ..., 1000.
  CHECK(estimator.counters().predictions == 101);
  CHECK(estimator.counters().finalizations == 101);
  // Still on the ground, the estimate stays (almost) still. It sinks at 2e-5 m/s^2: the EPS the
  // firmware adds to the quaternion's norm shrinks q0 by 1e-6 at every normalisation, so R22 is
  // 1 - 2e-6 and gravity is not quite cancelled by the accelerometer's 9.81.
  CHECK(estimator.output().p_W.norm() < 2e-5);
  CHECK(estimator.output().v_W.norm() < 3e-5);
  CHECK(estimator.core().data().R(2, 2) == doctest::Approx(1 - 2e-6).epsilon(1e-7));
  // At 2 kHz physics the task still runs at 1 kHz.
  KalmanEstimator fast(params, 2000, Eigen::Vector3d(0, 0, 0), 0);
  for (Tick k = 0; k <= 2000; ++k) fast.Run(k, false);
  CHECK(fast.counters().predictions == 101);
  // A rate the task cannot keep is refused.
  CHECK_THROWS_AS(KalmanEstimator(params, 500, Eigen::Vector3d::Zero(), 0), std::invalid_argument);
}

TEST_CASE("Kalman: a full queue drops measurements, as the firmware's does") {
  KalmanParams params = ShippedKalmanParams();
  KalmanEstimator estimator(params, 1000, Eigen::Vector3d(0, 0, 0), 0);
  int accepted = 0;
  for (int i = 0; i < 25; ++i) accepted += estimator.Enqueue(GyroSample{}) ? 1 : 0;
  CHECK(accepted == 20);
  CHECK(estimator.counters().dropped == 5);
  estimator.Run(0, false);
  CHECK(estimator.Enqueue(GyroSample{}));
}

TEST_CASE("Kalman: flying is a motor above idle within the last 2 s, decided at 25 Hz") {
  KalmanParams params = ShippedKalmanParams();
  KalmanEstimator estimator(params, 1000, Eigen::Vector3d(0, 0, 0), 0);
  estimator.Run(0, false);
  CHECK_FALSE(estimator.flying());
  // Motors start at tick 5: noticed at the next supervisor step, tick 40.
  for (Tick k = 1; k < 40; ++k) estimator.Run(k, k >= 5);
  CHECK_FALSE(estimator.flying());
  estimator.Run(40, true);
  CHECK(estimator.flying());
  // Motors stop at tick 1000: the last supervisor step that saw them is 960; flying until 2 s
  // after it, i.e. false from the supervisor step at 2960.
  for (Tick k = 41; k < 2960; ++k) estimator.Run(k, k < 1000);
  CHECK(estimator.flying());
  estimator.Run(2960, false);
  CHECK_FALSE(estimator.flying());
}

}  // namespace
}  // namespace cfswarm
