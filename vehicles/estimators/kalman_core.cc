#include "vehicles/estimators/kalman_core.h"

#include <array>
#include <cmath>

namespace cfswarm {

namespace {

// The table of FastSin/FastCos: sin at 512 equal steps of a turn, each rounded to 8 decimals as
// the firmware's math library prints its table (with pi = 3.14159265358979), then to float.
constexpr int kTrigTableSize = 512;
const std::array<float, kTrigTableSize + 1>& TrigTable() {
  static const std::array<float, kTrigTableSize + 1> table = [] {
    std::array<float, kTrigTableSize + 1> t{};
    for (int n = 0; n <= kTrigTableSize; ++n) {
      const double v = std::sin(2.0 * 3.14159265358979 * n / kTrigTableSize);
      t[static_cast<std::size_t>(n)] = static_cast<float>(std::nearbyint(v * 1e8) / 1e8);
    }
    return t;
  }();
  return table;
}

// Linear interpolation in the table at `turns` (the angle in turns, any sign), in single
// precision and in the firmware's order of operations.
float TrigInterpolate(float turns) {
  auto n = static_cast<std::int32_t>(turns);
  if (turns < 0.0f) --n;
  turns = turns - static_cast<float>(n);
  float findex = static_cast<float>(kTrigTableSize) * turns;
  auto index = static_cast<std::uint16_t>(findex);
  if (index >= kTrigTableSize) {
    index = 0;
    findex -= static_cast<float>(kTrigTableSize);
  }
  const float fract = findex - static_cast<float>(index);
  const auto& t = TrigTable();
  const float a = t[index];
  const float b = t[static_cast<std::size_t>(index) + 1];
  return (1.0f - fract) * a + fract * b;
}

// C = A B with every entry summed over k = 0..8 in order from 0, as the firmware's matrix
// product does; Eigen's products may group the sum differently, and the rounding differences
// grow through the filter's feedback.
KalmanMatrix Multiply(const KalmanMatrix& a, const KalmanMatrix& b) {
  KalmanMatrix c;
  for (int i = 0; i < kKalmanDim; ++i) {
    for (int j = 0; j < kKalmanDim; ++j) {
      float sum = 0.0f;
      for (int k = 0; k < kKalmanDim; ++k) sum += a(i, k) * b(k, j);
      c(i, j) = sum;
    }
  }
  return c;
}

// A P A' as the firmware computes it: (A P) first, then times A'.
KalmanMatrix Congruence(const KalmanMatrix& a, const KalmanMatrix& p) {
  return Multiply(Multiply(a, p), a.transpose());
}

// a (x) b for quaternions (w, x, y, z), Hamilton product: with b a rotation in the body frame this
// turns q_WB into the attitude rotated by b, as the firmware composes its increments.
void QuatMul(const float a[4], const float b[4], float out[4]) {
  out[0] = b[0] * a[0] - b[1] * a[1] - b[2] * a[2] - b[3] * a[3];
  out[1] = b[1] * a[0] + b[0] * a[1] + b[3] * a[2] - b[2] * a[3];
  out[2] = b[2] * a[0] - b[3] * a[1] + b[0] * a[2] + b[1] * a[3];
  out[3] = b[3] * a[0] + b[2] * a[1] - b[1] * a[2] + b[0] * a[3];
}

// The quaternion of a rotation vector v (rad), computed as the firmware does: the EPS added to the
// angle keeps the division finite and makes a zero vector the identity.
void RotationVectorToQuat(float v0, float v1, float v2, float eps, float dq[4]) {
  const float angle = std::sqrt(v0 * v0 + v1 * v1 + v2 * v2) + eps;
  const float ca = FastCos(angle / 2.0f);
  const float sa = FastSin(angle / 2.0f);
  dq[0] = ca;
  dq[1] = sa * v0 / angle;
  dq[2] = sa * v1 / angle;
  dq[3] = sa * v2 / angle;
}

void Normalize(const float in[4], float eps, float out[4]) {
  const float norm = std::sqrt(in[0] * in[0] + in[1] * in[1] + in[2] * in[2] + in[3] * in[3]) + eps;
  for (int i = 0; i < 4; ++i) out[i] = in[i] / norm;
}

// The attitude block of a covariance rotation: the second-order expansion
// I + [-d]x + [-d]x^2 / 2 of a rotation by -d, with d the firmware's "Rodrigues parameters"
// (half the rotation angle; docs/model.md §13 on what that means).
void SetAttitudeBlock(float d0, float d1, float d2, KalmanMatrix* A) {
  KalmanMatrix& a = *A;
  a(kKalmanD0, kKalmanD0) = 1 - d1 * d1 / 2 - d2 * d2 / 2;
  a(kKalmanD0, kKalmanD1) = d2 + d0 * d1 / 2;
  a(kKalmanD0, kKalmanD2) = -d1 + d0 * d2 / 2;
  a(kKalmanD1, kKalmanD0) = -d2 + d0 * d1 / 2;
  a(kKalmanD1, kKalmanD1) = 1 - d0 * d0 / 2 - d2 * d2 / 2;
  a(kKalmanD1, kKalmanD2) = d0 + d1 * d2 / 2;
  a(kKalmanD2, kKalmanD0) = d1 + d0 * d2 / 2;
  a(kKalmanD2, kKalmanD1) = -d0 + d1 * d2 / 2;
  a(kKalmanD2, kKalmanD2) = 1 - d0 * d0 / 2 - d1 * d1 / 2;
}

}  // namespace

float FastSin(float x) { return TrigInterpolate(x * 0.159154943092f); }
float FastCos(float x) { return TrigInterpolate(x * 0.159154943092f + 0.25f); }

Eigen::Matrix3f KalmanRotation(const float q[4]) {
  Eigen::Matrix3f R;
  R(0, 0) = q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3];
  R(0, 1) = 2 * q[1] * q[2] - 2 * q[0] * q[3];
  R(0, 2) = 2 * q[1] * q[3] + 2 * q[0] * q[2];
  R(1, 0) = 2 * q[1] * q[2] + 2 * q[0] * q[3];
  R(1, 1) = q[0] * q[0] - q[1] * q[1] + q[2] * q[2] - q[3] * q[3];
  R(1, 2) = 2 * q[2] * q[3] - 2 * q[0] * q[1];
  R(2, 0) = 2 * q[1] * q[3] - 2 * q[0] * q[2];
  R(2, 1) = 2 * q[2] * q[3] + 2 * q[0] * q[1];
  R(2, 2) = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3];
  return R;
}

void KalmanCore::Init(std::uint32_t now_ms) {
  data_ = KalmanCoreData{};
  data_.S.segment<3>(kKalmanX) = params_.initial_p_W;
  data_.initial_q[0] = FastCos(params_.initial_yaw_rad / 2);
  data_.initial_q[1] = 0;
  data_.initial_q[2] = 0;
  data_.initial_q[3] = FastSin(params_.initial_yaw_rad / 2);
  for (int i = 0; i < 4; ++i) data_.q[i] = data_.initial_q[i];
  // R stays the identity whatever the yaw: the firmware refreshes it only in Finalize, which runs
  // after the first prediction.
  data_.R.setIdentity();
  const auto square = [](float x) { return x * x; };
  KalmanMatrix& P = data_.P;
  P.setZero();
  P(kKalmanX, kKalmanX) = square(params_.std_initial_position_xy);
  P(kKalmanY, kKalmanY) = square(params_.std_initial_position_xy);
  P(kKalmanZ, kKalmanZ) = square(params_.std_initial_position_z);
  P(kKalmanPX, kKalmanPX) = square(params_.std_initial_velocity);
  P(kKalmanPY, kKalmanPY) = square(params_.std_initial_velocity);
  P(kKalmanPZ, kKalmanPZ) = square(params_.std_initial_velocity);
  P(kKalmanD0, kKalmanD0) = square(params_.std_initial_roll_pitch);
  P(kKalmanD1, kKalmanD1) = square(params_.std_initial_roll_pitch);
  P(kKalmanD2, kKalmanD2) = square(params_.std_initial_yaw);
  data_.is_updated = false;
  data_.last_prediction_ms = now_ms;
  data_.last_process_noise_ms = now_ms;
}

KalmanMatrix KalmanCore::PredictionJacobian(const Eigen::Vector3f& gyro_B, float dt_s,
                                            bool flying) const {
  const Eigen::Matrix3f& R = data_.R;
  const KalmanVector& S = data_.S;
  const float g = params_.gravity;
  const float dt = dt_s;
  KalmanMatrix A = KalmanMatrix::Identity();

  // Position from the body velocity: x' = R v_B.
  A.block<3, 3>(kKalmanX, kKalmanPX) = R * dt;

  // Position from the attitude error: R (I + [d]x) v_B differentiated by d is -R [v_B]x.
  const float px = S(kKalmanPX), py = S(kKalmanPY), pz = S(kKalmanPZ);
  for (int i = 0; i < 3; ++i) {
    A(kKalmanX + i, kKalmanD0) = (py * R(i, 2) - pz * R(i, 1)) * dt;
    A(kKalmanX + i, kKalmanD1) = (-px * R(i, 2) + pz * R(i, 0)) * dt;
    A(kKalmanX + i, kKalmanD2) = (px * R(i, 1) - py * R(i, 0)) * dt;
  }

  // Body velocity from body velocity: the Coriolis term -w x v_B, and in flight the drag.
  const float wx = gyro_B.x(), wy = gyro_B.y(), wz = gyro_B.z();
  A(kKalmanPX, kKalmanPX) = flying ? 1 - dt * params_.drag_B.x() : 1;
  A(kKalmanPY, kKalmanPX) = -wz * dt;
  A(kKalmanPZ, kKalmanPX) = wy * dt;
  A(kKalmanPX, kKalmanPY) = wz * dt;
  A(kKalmanPY, kKalmanPY) = flying ? 1 - dt * params_.drag_B.y() : 1;
  A(kKalmanPZ, kKalmanPY) = -wx * dt;
  A(kKalmanPX, kKalmanPZ) = -wy * dt;
  A(kKalmanPY, kKalmanPZ) = wx * dt;
  A(kKalmanPZ, kKalmanPZ) = flying ? 1 - dt * params_.drag_B.z() : 1;

  // Body velocity from the attitude error: gravity in the body frame, -g (I - [d]x) R^T e3.
  A(kKalmanPX, kKalmanD0) = 0;
  A(kKalmanPY, kKalmanD0) = -g * R(2, 2) * dt;
  A(kKalmanPZ, kKalmanD0) = g * R(2, 1) * dt;
  A(kKalmanPX, kKalmanD1) = g * R(2, 2) * dt;
  A(kKalmanPY, kKalmanD1) = 0;
  A(kKalmanPZ, kKalmanD1) = -g * R(2, 0) * dt;
  A(kKalmanPX, kKalmanD2) = -g * R(2, 1) * dt;
  A(kKalmanPY, kKalmanD2) = g * R(2, 0) * dt;
  A(kKalmanPZ, kKalmanD2) = 0;

  // Attitude error from attitude error. The prediction rotates q directly instead of growing d,
  // so the covariance of d is rotated along (firmware: d = gyro dt / 2).
  SetAttitudeBlock(wx * dt / 2, wy * dt / 2, wz * dt / 2, &A);
  return A;
}

void KalmanCore::Predict(const Eigen::Vector3f& acc_B, const Eigen::Vector3f& gyro_B,
                         std::uint32_t now_ms, bool flying) {
  const float dt = static_cast<float>(now_ms - data_.last_prediction_ms) / 1000.0f;
  const float dt2 = dt * dt;
  const float g = params_.gravity;

  // The covariance first, linearised about the state before the step; the process noise is added
  // separately (AddProcessNoise).
  data_.P = Congruence(PredictionJacobian(gyro_B, dt, flying), data_.P);

  KalmanVector& S = data_.S;
  const Eigen::Matrix3f& R = data_.R;
  const float wx = gyro_B.x(), wy = gyro_B.y(), wz = gyro_B.z();
  // In flight the accelerometer sees thrust along body z only (plus drag), so x and y are not
  // used; on the ground (or carried) every axis is.
  const float ax = flying ? 0.0f : acc_B.x();
  const float ay = flying ? 0.0f : acc_B.y();
  const float az = acc_B.z();

  // Displacement in the body frame, rotated into the world; gravity acts on z.
  const float dx = S(kKalmanPX) * dt + ax * dt2 / 2.0f;
  const float dy = S(kKalmanPY) * dt + ay * dt2 / 2.0f;
  const float dz = S(kKalmanPZ) * dt + az * dt2 / 2.0f;
  S(kKalmanX) += R(0, 0) * dx + R(0, 1) * dy + R(0, 2) * dz;
  S(kKalmanY) += R(1, 0) * dx + R(1, 1) * dy + R(1, 2) * dz;
  S(kKalmanZ) += R(2, 0) * dx + R(2, 1) * dy + R(2, 2) * dz - g * dt2 / 2.0f;

  // Body velocity: specific force, minus w x v_B, minus gravity in the body frame (R^T e3 is the
  // bottom row of R), minus, in flight, the drag on the velocity of the centre of pressure.
  const float vx = S(kKalmanPX), vy = S(kKalmanPY), vz = S(kKalmanPZ);
  if (flying) {
    const Eigen::Vector3f& cop = params_.cop_B;
    const Eigen::Vector3f& drag = params_.drag_B;
    const float cop_vx = vx + wy * cop.z() - wz * cop.y();
    const float cop_vy = vy + wz * cop.x() - wx * cop.z();
    const float cop_vz = vz + wx * cop.y() - wy * cop.x();
    S(kKalmanPX) += dt * (wz * vy - wy * vz - g * R(2, 0) - drag.x() * cop_vx);
    S(kKalmanPY) += dt * (-wz * vx + wx * vz - g * R(2, 1) - drag.y() * cop_vy);
    S(kKalmanPZ) += dt * (az + wy * vx - wx * vy - g * R(2, 2) - drag.z() * cop_vz);
  } else {
    S(kKalmanPX) += dt * (ax + wz * vy - wy * vz - g * R(2, 0));
    S(kKalmanPY) += dt * (ay - wz * vx + wx * vz - g * R(2, 1));
    S(kKalmanPZ) += dt * (az + wy * vx - wx * vy - g * R(2, 2));
  }

  // Attitude: rotate q by the gyro's angle over dt, in the body frame.
  float dq[4];
  RotationVectorToQuat(dt * wx, dt * wy, dt * wz, params_.eps, dq);
  float q[4];
  QuatMul(data_.q, dq, q);
  if (!flying) {
    // On the ground the attitude slowly returns to the initial one.
    const float keep = 1.0f - params_.attitude_reversion;
    for (int i = 0; i < 4; ++i) {
      q[i] = keep * q[i] + params_.attitude_reversion * data_.initial_q[i];
    }
  }
  Normalize(q, params_.eps, data_.q);

  data_.is_updated = true;
  data_.last_prediction_ms = now_ms;
}

void KalmanCore::AddProcessNoise(std::uint32_t now_ms) {
  const float dt = static_cast<float>(now_ms - data_.last_process_noise_ms) / 1000.0f;
  if (!(dt > 0.0f)) return;
  const KalmanCoreParams& p = params_;
  const auto square = [](float x) { return x * x; };
  KalmanMatrix& P = data_.P;
  const float pos_xy =
      square(p.proc_noise_acc_xy * dt * dt + p.proc_noise_vel * dt + p.proc_noise_pos);
  const float pos_z =
      square(p.proc_noise_acc_z * dt * dt + p.proc_noise_vel * dt + p.proc_noise_pos);
  const float vel_xy = square(p.proc_noise_acc_xy * dt + p.proc_noise_vel);
  const float vel_z = square(p.proc_noise_acc_z * dt + p.proc_noise_vel);
  const float att_rp = square(p.meas_noise_gyro_rp * dt + p.proc_noise_att);
  const float att_yaw = square(p.meas_noise_gyro_yaw * dt + p.proc_noise_att);
  P(kKalmanX, kKalmanX) += pos_xy;
  P(kKalmanY, kKalmanY) += pos_xy;
  P(kKalmanZ, kKalmanZ) += pos_z;
  P(kKalmanPX, kKalmanPX) += vel_xy;
  P(kKalmanPY, kKalmanPY) += vel_xy;
  P(kKalmanPZ, kKalmanPZ) += vel_z;
  P(kKalmanD0, kKalmanD0) += att_rp;
  P(kKalmanD1, kKalmanD1) += att_rp;
  P(kKalmanD2, kKalmanD2) += att_yaw;
  BoundCovariance();
  data_.last_process_noise_ms = now_ms;
}

void KalmanCore::ScalarUpdate(const KalmanRow& h, float error, float std_dev) {
  KalmanMatrix& P = data_.P;
  KalmanVector PHt;
  for (int i = 0; i < kKalmanDim; ++i) {
    float sum = 0.0f;
    for (int k = 0; k < kKalmanDim; ++k) sum += P(i, k) * h(k);
    PHt(i) = sum;
  }
  const float r = std_dev * std_dev;
  // Innovation variance h P h' + r, summed in the firmware's order.
  float hphr = r;
  for (int i = 0; i < kKalmanDim; ++i) hphr += h(i) * PHt(i);
  // The firmware asserts here (and reboots); a simulated drone skips the update instead, so a
  // non-finite measurement can never reach the state.
  if (!std::isfinite(hphr) || !(hphr > 0.0f) || !std::isfinite(error)) return;

  const KalmanVector K = PHt / hphr;
  data_.S += K * error;

  // Joseph form (KH - I) P (KH - I)', then + K r K' with symmetry and bounds below.
  KalmanMatrix KH_I = K * h;
  KH_I.diagonal().array() -= 1.0f;
  P = Congruence(KH_I, P);
  // + K r K', symmetry and the bounds, element by element as the firmware's loop over i <= j:
  // p = 0.5 P_ij + 0.5 P_ji + (K_i r) K_j, written to both (i, j) and (j, i). (K_j r) K_i can
  // round differently, so the lower triangle must not be computed on its own.
  for (int i = 0; i < kKalmanDim; ++i) {
    for (int j = i; j < kKalmanDim; ++j) {
      const float p = 0.5f * P(i, j) + 0.5f * P(j, i) + K(i) * r * K(j);
      float bounded = p;
      if (!(p <= params_.max_covariance)) {
        bounded = params_.max_covariance;  // NaN too
      } else if (i == j && p < params_.min_covariance) {
        bounded = params_.min_covariance;
      }
      P(i, j) = bounded;
      P(j, i) = bounded;
    }
  }
  data_.is_updated = true;
}

bool KalmanCore::Finalize() {
  if (!data_.is_updated) return false;
  KalmanVector& S = data_.S;
  const float v0 = S(kKalmanD0), v1 = S(kKalmanD1), v2 = S(kKalmanD2);
  const float lo = params_.finalize_min_error_rad;
  const float hi = params_.finalize_max_error_rad;
  const bool large_enough = std::fabs(v0) > lo || std::fabs(v1) > lo || std::fabs(v2) > lo;
  const bool small_enough = std::fabs(v0) < hi && std::fabs(v1) < hi && std::fabs(v2) < hi;
  if (large_enough && small_enough) {
    float dq[4];
    RotationVectorToQuat(v0, v1, v2, params_.eps, dq);
    float q[4];
    QuatMul(data_.q, dq, q);
    Normalize(q, params_.eps, data_.q);

    // The covariance follows the reference: Sigma+ = exps(-d) Sigma exps(-d)', to second order,
    // with d = v / 2 (first order of tan(|v|/2) v/|v|); Mueller, Hehn and D'Andrea 2016.
    KalmanMatrix A = KalmanMatrix::Identity();
    SetAttitudeBlock(v0 / 2, v1 / 2, v2 / 2, &A);
    data_.P = Congruence(A, data_.P);
  }
  data_.R = KalmanRotation(data_.q);
  S(kKalmanD0) = 0;
  S(kKalmanD1) = 0;
  S(kKalmanD2) = 0;
  BoundCovariance();
  data_.is_updated = false;
  return true;
}

bool KalmanCore::IsStateWithinBounds(float max_position_m, float max_velocity_mps) const {
  const KalmanVector& S = data_.S;
  for (int i = 0; i < 3; ++i) {
    if (max_position_m > 0.0f) {
      if (S(kKalmanX + i) > max_position_m || S(kKalmanX + i) < -max_position_m) return false;
    }
    if (max_velocity_mps > 0.0f) {
      if (S(kKalmanPX + i) > max_velocity_mps || S(kKalmanPX + i) < -max_velocity_mps) return false;
    }
  }
  return true;
}

void KalmanCore::DecoupleXY() {
  for (const int s : {kKalmanX, kKalmanPX, kKalmanY, kKalmanPY}) {
    data_.P.row(s).setZero();
    data_.P.col(s).setZero();
    data_.P(s, s) = params_.max_covariance;
    data_.S(s) = 0;
  }
}

void KalmanCore::BoundCovariance() {
  // For every pair i <= j the firmware sets both entries to p = 0.5 P_ij + 0.5 P_ji, replaced by
  // MAX_COVARIANCE if NaN or above it, and a diagonal p below MIN_COVARIANCE by that. The same,
  // on the whole matrix at once (p is the same number for (i, j) and (j, i)).
  KalmanMatrix& P = data_.P;
  const KalmanMatrix sym = 0.5f * P + 0.5f * P.transpose();
  const float hi = params_.max_covariance;
  // NaN compares false, so !(sym <= hi) catches it with the entries above the bound.
  P = (sym.array() <= hi).select(sym, hi);
  for (int i = 0; i < kKalmanDim; ++i) {
    if (P(i, i) < params_.min_covariance) P(i, i) = params_.min_covariance;
  }
}

}  // namespace cfswarm
