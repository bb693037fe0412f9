include:
  - ../fragments/desktop_sim.yaml
  - ../fragments/s1000_vehicle.yaml
  - ../fragments/s1000_flight_system.yaml
  - ../fragments/s1000_navigation.yaml
  - ../fragments/flight_logs.yaml
scenario:
  name: s1000_step_responses
  description: s1000 hover, then a 90 deg heading step at 5 s, a 10 m climb at 15 s and 5 m/s forward at 30 s
  duration_s: 45.0
templates:
  s1000:
    modules:
      panel:
        type: autopilot_panel
        rate_group: flight
        params:
          modes: {lat: LATMODE_GNDSPDHOLD, lon: LONMODE_GNDSPDHOLD, hdg: HDGMODE_HDG_CMD, thr: THRMODE_ALT_AGL_HOLD}
          targets: {heading_deg: 0.0, altitude_m: 30.0, forward_speed_mps: 0.0, lateral_speed_mps: 0.0}
          schedule:
            - {time_s: 5.0, targets: {heading_deg: 90.0}}
            - {time_s: 15.0, targets: {altitude_m: 40.0}}
            - {time_s: 30.0, targets: {forward_speed_mps: 5.0}}
    connections:
      fcs.autopilot: panel.autopilot
    logs:
      fcs:
        file: fcs.csv
        rate_hz: 50
        variables: ["fcs.status.*", "self.truth.*"]
vehicles:
  uav1: {template: s1000, position_enu_m: [0.0, 0.0, 30.0]}
