# Add the flight control system (the seed's fs/_addcontroller.rff) to the hexa_3p6kg template: the FCS reads the
# vehicle-sensor facade and the autopilot facade and drives the vehicle-actuator facade.
# Tuning of the hexa_3p6kg: the S1000's normalized gains (angular accelerations per unit
# error, multiplied by this vehicle's inertia) meet the same figures (docs/fcs.md).
templates:
  hexa_3p6kg:
    modules:
      fcs:
        type: flight_control_system
        rate_group: flight
        params:
          vehicle_file: data/vehicles/hexa_3p6kg.yaml
          gains:
            roll:  {kp: 64.0, ki: 8.0, kd: 16.0, ref_natural_frequency_radps: 10.0, ref_damping: 1.0}
            pitch: {kp: 64.0, ki: 8.0, kd: 16.0, ref_natural_frequency_radps: 10.0, ref_damping: 1.0}
            yaw:   {kp: 16.0, ki: 1.0, kd: 8.0, ref_natural_frequency_radps: 1.6, ref_damping: 1.0}
            altitude: {kp: 2.0, ki: 0.4, kd: 2.6, integrator_limit: 2.0, ref_natural_frequency_radps: 0.9, ref_damping: 1.0}
            vertical_speed: {kp: 2.5, ki: 0.8, integrator_limit: 2.0}
            ground_speed: {kp: 1.2, ki: 0.2, integrator_limit: 2.0}
            cross_track_gain_per_s: 0.6
            max_intercept_speed_mps: 3.0
          limits:
            max_roll_deg: 30
            max_pitch_deg: 30
            max_yaw_rate_dps: 90
            heading_slew_dps: 60
            max_climb_mps: 3.0
            max_descent_mps: 2.0
            max_forward_speed_mps: 15.0
            min_safe_agl_m: 2.0
    connections:   # input: output
      fcs.sensors: sensors.sensors
      self.actuators: fcs.actuators
