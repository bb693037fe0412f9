# NASA NESC atmospheric check case 10: sphere (CD = 0.1) launched ballistically northward
# along the prime meridian (NASA/TM-2015-218675). From h = 0 ft at lat = lon = 0 with
# V_NED = (+1000, 0, -1000) ft/s relative to the Earth, psi = 0, at rest rotationally relative
# to the Earth. 30 s, as the TM's reference runs. No reference data in this repository; the
# test checks the energy budget and the westward Coriolis drift of a rising body.
include:
  - fragments/nesc_round_earth.yaml
scenario:
  name: nesc_case_10
  description: NESC check case 10, sphere launched northward along the prime meridian
vehicles:
  body:
    template: nesc_body
    modules:
      self:
        params:
          vehicle_file: data/vehicles/nesc_sphere.yaml  # CD = 0.1 from the file
          initial:
            position_enu_m: [0.0, 0.0, 0.0]  # h = 0 ft at lat = lon = 0
            velocity_enu_mps: [0.0, 304.8, 304.8]  # ENU of V_NED = (+1000, 0, -1000) ft/s
            euler_deg: [0.0, 0.0, 0.0]  # nose north
            body_rate_dps: [0.0, 0.0, 0.0]  # no rotation relative to the Earth
            body_rate_frame: earth
templates:
  nesc_body:
    logs:
      nesc:
        file: nesc_case_10.csv
