# S1000 follows the building faces on the right side of a street for three city blocks
# (missions/wall_follow.yaml), with an idealized range sensor pointing right. Blocks are
# 80 m long with 20 m cross streets; the wall faces are 10 m east of the start.
include:
  - fragments/desktop_sim.yaml
  - fragments/s1000_vehicle.yaml
  - fragments/s1000_flight_system.yaml
  - fragments/s1000_fms.yaml
  - fragments/s1000_navigation.yaml
  - fragments/flight_logs.yaml
scenario:
  name: s1000_wall_follow
  duration_s: 150.0
templates:
  s1000:
    modules:
      wall:
        type: ideal_range_sensor
        rate_group: flight
        params:
          direction: right
          max_range_m: 20.0
          buildings:
            - {min_enu_m: [10.0, 20.0], max_enu_m: [60.0, 100.0], height_m: 40.0}
            - {min_enu_m: [10.0, 120.0], max_enu_m: [60.0, 200.0], height_m: 25.0}
            - {min_enu_m: [10.0, 220.0], max_enu_m: [60.0, 300.0], height_m: 60.0}
            - {min_enu_m: [10.0, 320.0], max_enu_m: [60.0, 400.0], height_m: 30.0}
    connections:
      fms.sensors: nav.sensors   # the FMS flies on the estimate too
      wall.truth: self.truth
    logs:
      fcs:
        file: fcs.csv
        rate_hz: 20
        variables: ["fcs.status.*", "fms.status.*", "wall.measurement.*", "self.truth.heading_rad", "self.truth.roll_rad", "self.truth.pitch_rad", "self.truth.position_enu_m.*"]
vehicles:
  uav1:
    template: s1000
    position_enu_m: [0.0, 0.0, 0.5]
    mission: missions/wall_follow.yaml
