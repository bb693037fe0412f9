# Open-loop S1000: a DJI S1000 at 7.36 kg over central Helsinki,
# flown open loop on motor commands until the flight control system arrives: hover at the
# trim throttle (canyon trim data/vehicles/dji_s1000.yaml --mass-kg 7.356 gives 0.468), a 2 s climb
# pulse, then hover throttle again while the battery sags and thrust with it.
include:
  - fragments/desktop_sim.yaml
  - fragments/s1000_vehicle.yaml
  - fragments/flight_logs.yaml
scenario:
  name: s1000_open_loop_hover
  description: S1000 open-loop hover, climb pulse and battery sag
  duration_s: 30.0
templates:
  s1000:
    modules:
      commands:
        type: motor_command_profile
        rate_group: flight
        params:
          motors: 8
          profile: [[0.0, 0.468], [10.0, 0.468], [10.2, 0.55], [12.0, 0.55], [12.2, 0.468], [30.0, 0.468]]
    connections:   # input: output
      self.actuators: commands.commands
vehicles:
  uav1: {template: s1000, position_enu_m: [0.0, 0.0, 10.0]}
