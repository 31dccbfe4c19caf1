// The Crazyflie firmware's error-state extended Kalman filter (kalman_core.c; Mueller, Hamer and
// D'Andrea 2015, with the covariance correction of Mueller, Hehn and D'Andrea 2016), written anew
// for cfswarm (docs/model.md §13). Like the firmware it computes in single precision, so that it
// rounds and clamps where the firmware does.
//
// The state is 9 numbers: position in the world (m), velocity in the body frame (m/s), and an
// attitude error (rad, body frame) about a reference quaternion q that is kept outside the state.
// After every batch of measurement updates the error is moved into q and the covariance is
// rotated with it (Finalize); the error is then zero again.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace cfswarm {

// Indices into the error state (the firmware's kalmanCoreStateIdx_t).
enum KalmanIndex : int {
  kKalmanX = 0,  // position, world, m
  kKalmanY,
  kKalmanZ,
  kKalmanPX,  // velocity, body frame, m/s
  kKalmanPY,
  kKalmanPZ,
  kKalmanD0,  // attitude error, body frame, rad
  kKalmanD1,
  kKalmanD2,
  kKalmanDim
};

using KalmanVector = Eigen::Matrix<float, kKalmanDim, 1>;
using KalmanRow = Eigen::Matrix<float, 1, kKalmanDim>;
using KalmanMatrix = Eigen::Matrix<float, kKalmanDim, kKalmanDim>;

// The filter's parameters (the firmware's kalmanCoreParams_t and the #defines of kalman_core.c).
// Values, with their firmware names: vehicles/estimators/kalman.yaml.
struct KalmanCoreParams {
  // Initial standard deviations: unsure where, but still and nearly level.
  float std_initial_position_xy = 0;  // stdDevInitialPosition_xy, m
  float std_initial_position_z = 0;   // stdDevInitialPosition_z, m
  float std_initial_velocity = 0;     // stdDevInitialVelocity, m/s
  float std_initial_roll_pitch = 0;   // stdDevInitialAttitude_rollpitch, rad
  float std_initial_yaw = 0;          // stdDevInitialAttitude_yaw, rad
  // Process noise. The firmware adds (a dt^2 + v dt + p)^2 to a position variance and
  // (a dt + v)^2 to a velocity variance per elapsed dt.
  float proc_noise_acc_xy = 0;    // procNoiseAcc_xy, m/s^2
  float proc_noise_acc_z = 0;     // procNoiseAcc_z, m/s^2
  float proc_noise_vel = 0;       // procNoiseVel, m/s
  float proc_noise_pos = 0;       // procNoisePos, m
  float proc_noise_att = 0;       // procNoiseAtt, rad
  float meas_noise_gyro_rp = 0;   // measNoiseGyro_rollpitch, rad/s
  float meas_noise_gyro_yaw = 0;  // measNoiseGyro_yaw, rad/s
  float attitude_reversion = 0;   // attitudeReversion: pull towards the initial attitude on
                                  // the ground, per prediction, 1
  Eigen::Vector3f drag_B = Eigen::Vector3f::Zero();  // dragB_x/y/z, 1/s (0 on a Crazyflie)
  Eigen::Vector3f cop_B = Eigen::Vector3f::Zero();   // cop_x/y/z, centre of pressure, m
  float gravity = 0;                                 // GRAVITY_MAGNITUDE, m/s^2
  // Bounds every covariance update ends with.
  float max_covariance = 0;  // MAX_COVARIANCE, any entry, m^2 / (m/s)^2 / rad^2
  float min_covariance = 0;  // MIN_COVARIANCE, diagonal entries
  float eps = 0;             // EPS, added to norms before dividing
  // The attitude error is moved into q only when some component exceeds the first and none
  // exceeds the second.
  float finalize_min_error_rad = 0;  // 0.1e-3 in kalmanCoreFinalize, rad
  float finalize_max_error_rad = 0;  // 10 in kalmanCoreFinalize, rad

  // Where the filter starts (kalman.initialX/Y/Z, kalman.initialYaw). Not in the file: they come
  // from the vehicle's spawn pose.
  Eigen::Vector3f initial_p_W = Eigen::Vector3f::Zero();  // m
  float initial_yaw_rad = 0;                              // rad
};

// Everything the filter holds (the firmware's kalmanCoreData_t). Plain data: a copy is a snapshot.
struct KalmanCoreData {
  KalmanVector S = KalmanVector::Zero();
  float q[4] = {1, 0, 0, 0};  // reference attitude q_WB, (w, x, y, z)
  // q as a rotation matrix, body to world. Refreshed by Finalize only: the prediction reads the
  // matrix of the last finalization, not of the quaternion it has just propagated.
  Eigen::Matrix3f R = Eigen::Matrix3f::Identity();
  KalmanMatrix P = KalmanMatrix::Zero();
  float initial_q[4] = {1, 0, 0, 0};  // for the attitude reversion
  bool is_updated = false;            // S or q changed since the last Finalize
  std::uint32_t last_prediction_ms = 0;
  std::uint32_t last_process_noise_ms = 0;
};

class KalmanCore {
 public:
  explicit KalmanCore(const KalmanCoreParams& params) : params_(params) {}

  // Zero velocity and attitude error, q from the initial yaw, R the identity (as the firmware
  // does: it only affects the first prediction), the initial variances on the diagonal.
  void Init(std::uint32_t now_ms);

  // The prediction over dt = now - last prediction, from the mean accelerometer (specific force,
  // body, m/s^2) and gyro (rad/s) samples since then. In flight only the body-z specific force is
  // used (thrust, plus the optional drag); on the ground the whole accelerometer.
  void Predict(const Eigen::Vector3f& acc_B, const Eigen::Vector3f& gyro_B, std::uint32_t now_ms,
               bool flying);
  // The linearised dynamics A of one prediction over dt (firmware predictDt), from the state
  // before it. Predict uses it; tests compare it with finite differences.
  KalmanMatrix PredictionJacobian(const Eigen::Vector3f& gyro_B, float dt_s, bool flying) const;

  // Process noise for the time since the last call (the firmware calls it every task loop).
  void AddProcessNoise(std::uint32_t now_ms);

  // One scalar measurement: innovation `error` = measured - predicted, its row of the Jacobian h
  // and standard deviation. The Joseph form, then symmetry and the covariance bounds.
  void ScalarUpdate(const KalmanRow& h, float error, float std_dev);

  // Moves the attitude error into q and rotates the covariance with it; refreshes R; zeroes the
  // error; symmetry and bounds. False (and nothing changed) if nothing was updated since the last
  // call.
  bool Finalize();

  // The firmware's kalman_supervisor: every position within +-max_position and every body
  // velocity within +-max_velocity (a bound <= 0 is not checked).
  bool IsStateWithinBounds(float max_position_m, float max_velocity_mps) const;

  // Zero the x, y states and decouple them (kalmanCoreDecoupleXY, for height-only decks).
  void DecoupleXY();

  const KalmanCoreData& data() const { return data_; }
  // For measurement models (they read S, q and R) and tests (they set states).
  KalmanCoreData& mutable_data() { return data_; }
  const KalmanCoreParams& params() const { return params_; }

  // Velocity in the world frame, R v_B.
  Eigen::Vector3f VelocityWorld() const { return data_.R * data_.S.segment<3>(kKalmanPX); }

 private:
  // Symmetrise, replace NaN or entries above max by max, raise diagonal entries below min.
  void BoundCovariance();

  const KalmanCoreParams params_;
  KalmanCoreData data_;
};

// The firmware's sine and cosine (its math library's fast versions): linear interpolation in a
// table of sin at 512 equal steps of a turn, off the exact values by up to 1.9e-5. The filter
// uses them where the firmware does (the initial yaw, the rotation of q by the gyro and by the
// attitude error).
float FastSin(float x_rad);
float FastCos(float x_rad);

// The rotation matrix (body to world) of a unit quaternion (w, x, y, z), in the firmware's order
// of operations.
Eigen::Matrix3f KalmanRotation(const float q[4]);

}  // namespace cfswarm
