# scenarios/figure8_mellinger.yaml flown on the estimate of the firmware's Kalman estimator
# (docs/model.md §13) from the IMU and 100 Hz motion capture (extPos), instead of the ideal state:
# take-off to 1 m, the 1 m x 0.5 m figure-eight with an 8 s period (twice), land. Everything
# starts 2 s later than there: the firmware flies only once its gyro is calibrated (about 1.2 s at
# rest), and crazyswarm scripts wait for the estimate before taking off.
# The filter is the firmware's with one parameter set for this airframe: its drag dragB_x/y (a
# Crazyflie's platform default is 0, so in flight the firmware predicts no drag at all). The
# profile's drag at hover is Foerster's k_xy times the sum of the rotor speeds over the mass,
# 9.1785e-7 N/((rad/s)(m/s)) x 7860 rad/s / 0.027 kg = 0.267 1/s; dragB_z stays 0 (the
# accelerometer's z axis, which the filter uses in flight, already measures that drag). With the
# default 0 the filter tilts its attitude to explain the drag it does not model and the controller
# flies that tilt (README "Kalman estimator and decks: measured").
duration: 34.0
seed: 1
physics_rate: 1000
world: {gravity: [0, 0, -9.81], ground: true}
vehicles:
  - id: cf1
    profile: crazyflie2_forster
    params: {sensors: {mocap: {enabled: true}}}
    spawn: [0, 0, 0.015]
    controller: mellinger
    estimator: kalman
    estimator_params: {core: {drag: [0.267, 0.267, 0]}}
    setpoints:
      - {t: 3.0, action: takeoff, height: 1.0, duration: 2.0}
      - {t: 7.0, action: trajectory, figure_eight: {size: [1.0, 0.5], period: 8.0, loops: 2}}
      - {t: 28.0, action: land, duration: 3.0}
