# S1000 flies a city-block loop mission (missions/block_loop.yaml) in calm air, on the
# estimated state (sensors + INS/GNSS EKF; fragments/truth_navigation.yaml flies on truth).
include:
  - fragments/desktop_sim.yaml
  - fragments/s1000_vehicle.yaml
  - fragments/s1000_flight_system.yaml
  - fragments/s1000_fms.yaml
  - fragments/flight_logs.yaml
  - fragments/s1000_navigation.yaml
scenario:
  name: s1000_waypoint_loop
  duration_s: 150.0
templates:
  s1000:
    connections:
      fms.sensors: nav.sensors   # the FMS flies on the estimate too
    logs:
      fcs:
        file: fcs.csv
        rate_hz: 20
        variables: ["fcs.status.*", "fms.status.*", "self.truth.heading_rad", "self.truth.roll_rad", "self.truth.pitch_rad", "self.truth.position_enu_m.*"]
vehicles:
  uav1:
    template: s1000
    position_enu_m: [0.0, 0.0, 0.5]
    mission: missions/block_loop.yaml
