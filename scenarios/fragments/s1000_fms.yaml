# Add the flight management system (the seed's fs_addplanner.rff) to the S1000 template: the
# FMS flies the vehicle entry's `mission:` (a mission file or an inline map) through the
# autopilot facade. It reads the same sensor facade as the FCS (the EKF's with
# s1000_navigation.yaml, the truth facade with truth_navigation.yaml).
templates:
  s1000:
    modules:
      fms:
        type: flight_management_system
        rate_group: flight
    connections:
      fms.sensors: sensors.sensors
      fcs.autopilot: fms.autopilot
