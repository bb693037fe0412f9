# NASA NESC atmospheric check case 9: sphere (CD = 0.1) launched ballistically eastward
# along the equator (NASA/TM-2015-218675). From h = 0 ft at lat = lon = 0 with
# V_NED = (0, +1000, -1000) ft/s relative to the Earth (45 deg up, heading east), psi = 90 deg,
# at rest rotationally relative to the Earth. 30 s, as the TM's reference runs (they end at
# t = 30.0). No reference data in this repository; the test checks the energy budget and the
# Coriolis (Eotvos) difference to the northward launch of case 10.
include:
  - fragments/nesc_round_earth.yaml
scenario:
  name: nesc_case_09
  description: NESC check case 9, sphere launched eastward along the equator
vehicles:
  body:
    template: nesc_body
    modules:
      self:
        params:
          vehicle_file: data/vehicles/nesc_sphere.yaml  # CD = 0.1 from the file
          initial:
            position_enu_m: [0.0, 0.0, 0.0]  # h = 0 ft at lat = lon = 0
            velocity_enu_mps: [304.8, 0.0, 304.8]  # ENU of V_NED = (0, +1000, -1000) ft/s
            euler_deg: [0.0, 0.0, 90.0]  # roll, pitch, yaw: nose east
            body_rate_dps: [0.0, 0.0, 0.0]  # no rotation relative to the Earth
            body_rate_frame: earth
templates:
  nesc_body:
    logs:
      nesc:
        file: nesc_case_09.csv
