# The city-block loop with a steady 5 m/s wind from the south-west, flown on the estimated
# state (sensors + INS/GNSS EKF, fragments/s1000_navigation.yaml). waypoint_loop.yaml itself
# stays on the truth: default.yaml is built on it.
include:
  - waypoint_loop.yaml
  - fragments/s1000_navigation.yaml
scenario:
  name: s1000_waypoint_loop_wind
modules:
  wind:   # one uniform wind for the whole scenario
    type: uniform_wind
    rate_group: flight
    params: {speed_mps: 5.0, from_deg: 225.0}
templates:
  s1000:
    connections:
      self.wind_enu_mps: /wind.wind_enu_mps
