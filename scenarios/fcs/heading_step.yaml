# S1000 heading step: hover at 30 m, 90 deg heading command at t = 5 s (HDGMODE_HDG_CMD,
# selected through the panel: preselect at 4 s, select at 5 s).
include:
  - ../fragments/desktop_sim.yaml
  - ../fragments/s1000_vehicle.yaml
  - ../fragments/s1000_flight_system.yaml
  - ../fragments/s1000_navigation.yaml
  - ../fragments/flight_logs.yaml
scenario:
  name: s1000_heading_step
  duration_s: 20.0
templates:
  s1000:
    modules:
      panel:
        type: autopilot_panel
        rate_group: flight
        params:
          engaged: true
          modes: {lat: LATMODE_GNDSPDHOLD, lon: LONMODE_GNDSPDHOLD, hdg: HDGMODE_HDG_CMD, thr: THRMODE_ALT_AGL_HOLD}
          targets: {heading_deg: 0.0, altitude_m: 30.0, forward_speed_mps: 0.0, lateral_speed_mps: 0.0}
          schedule:
            - {time_s: 4.0, preselect: {heading_deg: 90.0}}
            - {time_s: 5.0, select: [heading_deg]}
    connections:
      fcs.autopilot: panel.autopilot
    logs:
      fcs:
        file: fcs.csv
        rate_hz: 50
        variables: ["fcs.status.*", "self.truth.*"]
vehicles:
  uav1: {template: s1000, position_enu_m: [0.0, 0.0, 30.0]}
