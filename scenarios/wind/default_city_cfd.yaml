# The default mission (scenarios/default.yaml: the S1000 city-block loop at 20 m AGL, 5 m/s,
# between the buildings of the default procedural city, seed 1) through that city's CFD
# wind field:
# data/wind/procedural_seed1_cfd.vtk, OpenFOAM simpleFoam (steady RANS, k-epsilon) of the
# central 4 x 4 blocks with a log-law inflow from the west-south-west (247.5 deg),
# 5 m/s at 10 m, z0 0.5 m (tools/cfd/run_city_cfd.py; docs/models/wind_cfd.md).
# Where the grid covers the vehicle the CFD field replaces the profile; outside it (below
# 2 m, above 82 m, outside x, y -310..230 m) the same log law as the CFD inflow applies.
# The default scenario's world (fragments/default_city.yaml) makes the wind zero inside its
# buildings whatever the grid's resolution (wind_field `world_solids`, default on).
include:
  - ../default.yaml
scenario:
  name: default_city_cfd
  description: S1000 city-block loop over the procedural city in its CFD wind field (WSW, 5 m/s at 10 m)
templates:
  s1000:
    modules:
      wind:   # the wind at this vehicle's position
        type: wind_field
        rate_group: flight
        params:
          profile: log_law
          speed_mps: 5.0              # at reference_height_m, as the CFD inflow
          from_deg: 247.5             # meteorological: from the WSW, as the CFD inflow
          reference_height_m: 10.0
          roughness_length_m: 0.5
          field_file: data/wind/procedural_seed1_cfd.vtk
          field_combine: replace      # the CFD solution is the whole mean flow where it exists
          field_outside: profile
    connections:
      self.wind_enu_mps: wind.wind_enu_mps
      wind.truth: self.truth
    logs:
      wind:
        file: wind.csv
        rate_hz: 10
        variables: ["wind.wind_enu_mps.*", "wind.inside_solid", "self.truth.position_enu_m.*",
                    "self.truth.roll_rad", "self.truth.pitch_rad"]
