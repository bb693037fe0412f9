include:
  - ../fragments/desktop_sim.yaml
  - ../fragments/hexa_3p6kg_vehicle.yaml
  - ../fragments/hexa_3p6kg_flight_system.yaml
  - ../fragments/flight_logs.yaml
scenario:
  name: hexa_3p6kg_step_responses
  description: hexa_3p6kg hover, then a 90 deg heading step at 5 s, a 10 m climb at 15 s and 5 m/s forward at 30 s
  duration_s: 45.0
templates:
  hexa_3p6kg:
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
  uav1: {template: hexa_3p6kg, position_enu_m: [0.0, 0.0, 30.0]}
