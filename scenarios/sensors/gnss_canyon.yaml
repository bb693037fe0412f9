# GNSS in a street canyon: the S1000 hovers 10 m above a 20 m wide north-south street
# between two rows of 40-60 m buildings in central Helsinki while a GPS + Galileo receiver
# (5 Hz, 0.2 s latency, specular NLOS reception) computes its fixes. Compare direct signals
# only (`--set templates.s1000.modules.gps.params.nlos.mode=none`) and flying above the
# roofs (`--set 'vehicles.uav1.position_enu_m=[0,50,70]' --set
# templates.s1000.modules.panel.params.targets.altitude_m=70`). docs/models/gnss.md has the model and figures.
include:
  - ../fragments/desktop_sim.yaml
  - ../fragments/s1000_vehicle.yaml
  - ../fragments/s1000_flight_system.yaml
scenario:
  name: gnss_canyon
  duration_s: 60.0
world:
  city: {source: none}
  obstacles:
    - {type: box, name: east_a, min_enu_m: [10, -300, 0], max_enu_m: [30, -210, 50]}
    - {type: box, name: east_b, min_enu_m: [10, -190, 0], max_enu_m: [30, 10, 60]}
    - {type: box, name: east_c, min_enu_m: [10, 30, 0], max_enu_m: [30, 300, 45]}
    - {type: box, name: west_a, min_enu_m: [-30, -300, 0], max_enu_m: [-10, -110, 40]}
    - {type: box, name: west_b, min_enu_m: [-30, -90, 0], max_enu_m: [-10, 120, 55]}
    - {type: box, name: west_c, min_enu_m: [-30, 140, 0], max_enu_m: [-10, 300, 48]}
rate_groups:
  gnss: {rate_hz: 5}
templates:
  s1000:
    modules:
      panel:
        type: autopilot_panel
        rate_group: flight
        params:
          modes: {lat: LATMODE_GNDSPDHOLD, lon: LONMODE_GNDSPDHOLD, hdg: HDGMODE_HDG_CMD, thr: THRMODE_ALT_AGL_HOLD}
          targets: {heading_deg: 0.0, altitude_m: 10.0, forward_speed_mps: 0.0, lateral_speed_mps: 0.0}
      gps:
        type: gnss_receiver
        rate_group: gnss
        params:
          constellation: [nominal_gps, nominal_galileo]
          epoch: {gps_week: 2300, gps_seconds: 302400}
          elevation_mask_deg: 10
          antenna_lever_arm_flu_m: [0.0, 0.0, 0.3]
          latency_s: 0.2
          nlos: {mode: specular, reflection_loss_db: 8}
          # The shipped scenarios' one error budget (fragments/s1000_navigation.yaml).
          errors: {ephemeris_clock_sigma_m: 0.6, ionosphere_zenith_sigma_m: 0.1}
    connections:
      fcs.autopilot: panel.autopilot
      gps.truth: self.truth
    logs:
      gnss:
        file: gnss.csv
        rate_hz: 5
        variables: ["gps.fix.*", "gps.horizontal_error_m", "gps.vertical_error_m", "self.truth.position_enu_m.*"]
vehicles:
  uav1: {template: s1000, position_enu_m: [0.0, 50.0, 10.0]}
