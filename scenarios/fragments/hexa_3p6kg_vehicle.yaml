# The hexa_3p6kg vehicle template: plant and truth sensor facade, written once without
# instance names (see s1000_vehicle.yaml; docs/scenarios.md "Vehicles and fleets").
# Commands arrive at self.actuators from whatever drives it (the FCS fragment wires it).
templates:
  hexa_3p6kg:
    description: hexa_3p6kg multicopter, plant and truth facade
    modules:
      self:
        type: multicopter_plant
        rate_group: flight
        params:
          vehicle_file: data/vehicles/hexa_3p6kg.yaml
          world: {earth: flat, gravity: wgs84, atmosphere: standard}
          initial: {rotor_speed: hover}
      sensors:
        type: truth_sensor_facade
        rate_group: flight
    connections:   # input: output
      sensors.truth: self.truth
