# Standard flight log of every vehicle that logs (explicit vehicles do, fleet vehicles on
# request): truth state, rotors, battery at 50 Hz, written to <out>/<vehicle>/flight.csv
# (plots use these columns). Paths are relative to the vehicle (`self` is its plant).
vehicle_logs:
  flight:
    file: flight.csv
    rate_hz: 50
    variables:
      - self.truth.position_enu_m.*
      - self.truth.velocity_enu_mps.*
      - self.truth.roll_rad
      - self.truth.pitch_rad
      - self.truth.yaw_rad
      - self.truth.body_rate_flu_radps.*
      - self.truth.airspeed_mps
      - self.rotor*.speed_radps
      - self.rotor*.current_A
      - self.rotor*.thrust_N
      - self.truth.battery_voltage_V
      - self.truth.battery_current_A
      - self.truth.battery_soc
      - self.truth.energy_used_J
      - self.rotor*.throttle
