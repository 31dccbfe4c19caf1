# The mellinger controller trackin rest), land with the motors off. Profg: take-off to 1 m, a 1 m x 0.5 m figure-eight with an 8 s period
# (twice, entered anz left at rest), land with the motors oller: mellinger
    estimator: none
   ,setpoints:
      - {t: 2.0, action: takeoff, height: 1.0, duration: 2.0}
      - {t: 5.0, action: trajectory, figure_eight: {size: [1.0, 0.5], period: 8.0, loops: 2}}
      - {t: 26.0, action: land, duration: 3.0}
