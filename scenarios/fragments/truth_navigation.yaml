# Fly on the truth again: the S1000's FCS and FMS read the truth facade `sensors.sensors`
# (s1000_vehicle.yaml) instead of the EKF's `nav.sensors`. Include it last, after
# s1000_navigation.yaml; the sensors and the EKF keep running open loop, so navigation.csv
# and the nav.* summary metrics still show how the estimator would have done.
# For a template without an FMS (hover, the step responses) wire only the FCS instead:
#   templates: {s1000: {connections: {fcs.sensors: sensors.sensors}}}
templates:
  s1000:
    connections:
      fcs.sensors: sensors.sensors
      fms.sensors: sensors.sensors
