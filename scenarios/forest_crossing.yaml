# Nine Crazyflies cross the forest (worlds/forest.yaml) at a safe height: take off beside it, climb
# to 3 m (the pillars are 2.5 m tall), fly 8 m in +x over 8 s, descend beyond it and land.
duration: 24.0
seed: 1
world: forest
crash: {policy: motors_off}
swarms:
  - id_prefix: cf
    formation: {type: grid, count: 9, columns: 3, spacing: 0.6, origin: [-4.6, -0.6, 0.015], yaw: 0}
    stagger: 0.2
    template:
      profile: crazyflie2_forster
      controller: mellinger
      setpoints:
        - {t: 0.5, action: takeoff, height: 3.0, duration: 3.0}
        - {t: 5.0, action: goto, pos: [8.0, 0, 0], relative: true, duration: 8.0}
        - {t: 15.0, action: goto, pos: [0, 0, -2.0], relative: true, duration: 3.0}
        - {t: 19.0, action: land, duration: 3.0}
