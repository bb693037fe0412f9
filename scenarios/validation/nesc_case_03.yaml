# NASA NESC atmospheric check case 3: tumbling brick with dynamic damping
# (NASA/TM-2015-218675). Case 2's initial condition with the brick_aero.dml rate damping
# Clp = Cmq = Cnr = -1 /rad (Mod C), so the tumble decays to a near-zero inertial rate by 30 s.
# Reference: data/nesc/Atmos_03_TumblingBrickDamping/Atmos_03_sim_NN.csv.
include:
  - fragments/nesc_round_earth.yaml
scenario:
  name: nesc_case_03
  description: NESC check case 3, tumbling brick with rate damping, rotating WGS-84 Earth
vehicles:
  body:
    template: nesc_body
    modules:
      self:
        params:
          vehicle_file: data/vehicles/nesc_brick.yaml  # damping from the file (brick_aero.dml)
          vehicle:
            aero:
              high:
                cd0: 0.0  # the reference tools fly case 3 without the brick's CD = 0.01 (data/vehicles/nesc_brick.yaml)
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
        file: nesc_case_03.csv
