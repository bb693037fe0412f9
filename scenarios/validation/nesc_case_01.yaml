# NASA NESC atmospheric check case 1: dropped sphere without drag (NASA/TM-2015-218675).
# A 1-slug sphere released 30,000 ft above the equator / prime-meridian intersection, at
# rest relative to the rotating Earth (and so to the still air) but not rotating inertially:
# relative to the Earth it rolls at -0.004178 deg/s, and its roll angle relative to local
# NED reaches -0.1254 deg at 30 s. It falls under J2 gravitation alone (CD = 0).
# Reference: data/nesc/Atmos_01_DroppedSphere/Atmos_01_sim_NN.csv. Checked by
# tests/validation/nesc_check_cases_test.cpp; results in docs/validation.md.
include:
  - fragments/nesc_round_earth.yaml
scenario:
  name: nesc_case_01
  description: NESC check case 1, dropped sphere without drag, rotating WGS-84 Earth
vehicles:
  body:
    template: nesc_body
    modules:
      self:
        params:
          vehicle_file: data/vehicles/nesc_sphere.yaml
          vehicle:
            aero:
              high:
                cd0: 0.0  # check case 1 has no drag (TM; reference aero_bodyForce = 0)
          initial:
            position_enu_m: [0.0, 0.0, 9144.0]  # 30,000 ft above the ellipsoid at lat = lon = 0
            velocity_enu_mps: [0.0, 0.0, 0.0]  # at rest relative to the Earth
            euler_deg: [0.0, 0.0, 0.0]  # body x north, z down
            body_rate_dps: [0.0, 0.0, 0.0]  # inertially non-rotating
            body_rate_frame: inertial
templates:
  nesc_body:
    logs:
      nesc:
        file: nesc_case_01.csv
