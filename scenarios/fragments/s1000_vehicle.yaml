# The S1000 vehicle template (the seed's sim/_addoctocopter.rff): plant and truth sensor
# facade, written once without instance names. A scenario instantiates it under
# `vehicles:` or `fleets:` (docs/scenarios.md, "Vehicles and fleets"); the plant is the
# vehicle itself (`self`, registered as e.g. `uav1`), every other module is `uav1.<name>`.
# Commands arrive at self.actuators from whatever drives it (the FCS fragment wires it).
# Where the vehicle starts, its mission, and the origin are not here: they are the
# vehicle entry's and the scenario's (world: origin:).
templates:
  s1000:
    description: DJI S1000 octocopter, plant and truth facade
    start_height_m: 0.3   # CG above the ground standing on the skids (0.29 m measured; placement at sites and grids)
    modules:
      self:
        type: multicopter_plant
        rate_group: flight
        params:
          vehicle_file: data/vehicles/dji_s1000.yaml
          world: {earth: flat, gravity: wgs84, atmosphere: standard}
          initial: {rotor_speed: hover}
      sensors:
        type: truth_sensor_facade
        rate_group: flight
    connections:   # input: output
      sensors.truth: self.truth
