# S1000 hover at 30 m AGL (scenarios/hover.yaml) in a log-law wind from the west with
# light Dryden turbulence and two discrete 1 - cosine gusts: a 5 m/s eastward gust in time
# and a 2 m/s vertical gust in space (met at the speed through the air mass). The wind
# module samples the vehicle's truth and feeds the plant, which applies the wind through
# the relative velocity of the airframe (seed Eq. 3) and of each rotor (seed Eq. 20).
# Models and config keys: docs/models/wind.md.
include:
  - ../hover.yaml
scenario:
  name: s1000_hover_gust_turbulence
  duration_s: 40.0
templates:
  s1000:
    modules:
      wind:
        type: wind_field
        rate_group: flight
        params:
          profile: log_law
          speed_mps: 3.0              # at reference_height_m
          from_deg: 270.0             # meteorological: from the west, blowing east
          reference_height_m: 10.0
          roughness_length_m: 0.5     # suburban
          gusts:
            - {start_s: 10.0, duration_s: 6.0, amplitude_enu_mps: [5.0, 0.0, 0.0]}
            - {start_s: 25.0, length_m: 30.0, amplitude_enu_mps: [0.0, 0.0, 2.0]}
          turbulence: {model: dryden, intensity: light}
    connections:
      self.wind_enu_mps: wind.wind_enu_mps
      wind.truth: self.truth
      fcs.sensors: sensors.sensors   # on truth: the wind's effect on the vehicle is the point
    logs:
      wind:
        file: wind.csv
        rate_hz: 50
        variables: ["wind.wind_enu_mps.*", "wind.mean_enu_mps.*", "wind.gust_enu_mps.*",
                    "wind.turbulence_enu_mps.*", "self.truth.position_enu_m.*",
                    "self.truth.roll_rad", "self.truth.pitch_rad"]
