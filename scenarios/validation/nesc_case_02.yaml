# NASA NESC atmospheric check case 2: tumbling brick without damping (NASA/TM-2015-218675).
# The 5 lbm brick released 30,000 ft above lat = lon = 0, at rest relative to the Earth,
# level (Euler angles 0), tumbling at inertial body rates p, q, r = 10, 20, 30 deg/s
# (reference files at t = 0: bodyAngularRateWrtEi = 10, 20, 30). No aerodynamic force or
# moment: torque-free rigid-body motion in J2 gravitation.
# Reference: data/nesc/Atmos_02_TumblingBrickNoDamping/Atmos_02_sim_NN.csv.
include:
  - fragments/nesc_round_earth.yaml
scenario:
  name: nesc_case_02
  description: NESC check case 2, tumbling brick without damping, rotating WGS-84 Earth
vehicles:
  body:
    template: nesc_body
    modules:
      self:
        params:
          vehicle_file: data/vehicles/nesc_brick.yaml
          vehicle:
            aero:
              high:
                cd0: 0.0  # the reference tools fly case 2 without the brick's CD = 0.01 (data/vehicles/nesc_brick.yaml)
                c_roll_p: 0.0  # "no damping"
                cm_q: 0.0
                cn_r: 0.0
          initial:
            position_enu_m: [0.0, 0.0, 9144.0]  # 30,000 ft above the ellipsoid at lat = lon = 0
            velocity_enu_mps: [0.0, 0.0, 0.0]  # at rest relative to the Earth
            euler_deg: [0.0, 0.0, 0.0]
            body_rate_dps: [10.0, -20.0, -30.0]  # body FLU; = FRD p, q, r = 10, 20, 30 deg/s
            body_rate_frame: inertial
templates:
  nesc_body:
    logs:
      nesc:
        file: nesc_case_02.csv
