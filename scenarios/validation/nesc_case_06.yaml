# NASA NESC atmospheric check case 6: sphere with drag dropped over the rotating ellipsoidal
# Earth, no wind (NASA/TM-2015-218675). Case 1 with the cannonball's CD = 0.1
# (cannonball_aero.dml): released from 30,000 ft at rest relative to the Earth, inertially
# non-rotating. No reference data in this repository; the test checks that the descent
# follows dV/dt = g - D/m (D = 1/2 rho V^2 S CD) and stays below the local terminal speed.
include:
  - fragments/nesc_round_earth.yaml
scenario:
  name: nesc_case_06
  description: NESC check case 6, dropped sphere with CD 0.1, rotating WGS-84 Earth
vehicles:
  body:
    template: nesc_body
    modules:
      self:
        params:
          vehicle_file: data/vehicles/nesc_sphere.yaml  # CD = 0.1 from the file
          initial:
            position_enu_m: [0.0, 0.0, 9144.0]  # 30,000 ft above the ellipsoid at lat = lon = 0
            velocity_enu_mps: [0.0, 0.0, 0.0]  # at rest relative to the Earth
            euler_deg: [0.0, 0.0, 0.0]
            body_rate_dps: [0.0, 0.0, 0.0]  # inertially non-rotating
            body_rate_frame: inertial
templates:
  nesc_body:
    logs:
      nesc:
        file: nesc_case_06.csv
