# The wall-following mission with a steady 5 m/s crosswind from the west (toward the wall).
include:
  - wall_follow.yaml
scenario:
  name: s1000_wall_follow_wind
modules:
  wind:   # one uniform wind for the whole scenario
    type: uniform_wind
    rate_group: flight
    params: {speed_mps: 5.0, from_deg: 270.0}
templates:
  s1000:
    connections:
      self.wind_enu_mps: /wind.wind_enu_mps
