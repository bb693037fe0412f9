# Fleet stress scenario: 1,000 DJI S1000s over the default procedural city, each with the
# full-fidelity plant (8 electrical motors, battery, aero, contact with the city), the flight
# control system and the flight management system, flying on truth navigation from the
# street crossings of the city to other crossings (seeded origin/destination pairs, cruise
# 50-90 m AGL above the roofs, 10 m/s), with the separation monitor on (loss of well clear
# and NMAC, summary.json "separation") and every track in fleet_tracks.csv.
#
#   ./build/bin/canyon run scenarios/fleet/stress_1000.yaml --out out/stress_1000
#   ./build/bin/canyon plot out/stress_1000          # fleet_tracks.png: all tracks over the city
#
# Vehicles leave their crossing one after the other, `departure_interval_s` apart (13 share
# a crossing, 4 m apart), so they do not climb through each other; arrivals land on the
# destination's pads in turn. Nothing deconflicts them in the air: the summary counts the
# losses of well clear, NMACs and collisions (measured: 908 of 1,000 missions complete,
# 4,462 NMACs). bench/fleet_bench.cpp runs this file at other sizes (BM_Fleet_TruthNav).
include:
  - ../fragments/desktop_sim.yaml
  - ../fragments/s1000_vehicle.yaml
  - ../fragments/s1000_flight_system.yaml
  - ../fragments/s1000_fms.yaml
  - ../fragments/default_city.yaml
scenario:
  name: fleet_stress_1000
  description: 1,000 S1000s on truth navigation between the street crossings of the default city
  duration_s: 300.0
  workers: 2
# The 81 street crossings of the default city (streets every 110 m, 20 m wide; generated
# as x{i}y{j} = [-440 + 110 i, -440 + 110 j] m, local ENU).
sites:
  x0y0: [-440.0, -440.0]
  x0y1: [-440.0, -330.0]
  x0y2: [-440.0, -220.0]
  x0y3: [-440.0, -110.0]
  x0y4: [-440.0, 0.0]
  x0y5: [-440.0, 110.0]
  x0y6: [-440.0, 220.0]
  x0y7: [-440.0, 330.0]
  x0y8: [-440.0, 440.0]
  x1y0: [-330.0, -440.0]
  x1y1: [-330.0, -330.0]
  x1y2: [-330.0, -220.0]
  x1y3: [-330.0, -110.0]
  x1y4: [-330.0, 0.0]
  x1y5: [-330.0, 110.0]
  x1y6: [-330.0, 220.0]
  x1y7: [-330.0, 330.0]
  x1y8: [-330.0, 440.0]
  x2y0: [-220.0, -440.0]
  x2y1: [-220.0, -330.0]
  x2y2: [-220.0, -220.0]
  x2y3: [-220.0, -110.0]
  x2y4: [-220.0, 0.0]
  x2y5: [-220.0, 110.0]
  x2y6: [-220.0, 220.0]
  x2y7: [-220.0, 330.0]
  x2y8: [-220.0, 440.0]
  x3y0: [-110.0, -440.0]
  x3y1: [-110.0, -330.0]
  x3y2: [-110.0, -220.0]
  x3y3: [-110.0, -110.0]
  x3y4: [-110.0, 0.0]
  x3y5: [-110.0, 110.0]
  x3y6: [-110.0, 220.0]
  x3y7: [-110.0, 330.0]
  x3y8: [-110.0, 440.0]
  x4y0: [0.0, -440.0]
  x4y1: [0.0, -330.0]
  x4y2: [0.0, -220.0]
  x4y3: [0.0, -110.0]
  x4y4: [0.0, 0.0]
  x4y5: [0.0, 110.0]
  x4y6: [0.0, 220.0]
  x4y7: [0.0, 330.0]
  x4y8: [0.0, 440.0]
  x5y0: [110.0, -440.0]
  x5y1: [110.0, -330.0]
  x5y2: [110.0, -220.0]
  x5y3: [110.0, -110.0]
  x5y4: [110.0, 0.0]
  x5y5: [110.0, 110.0]
  x5y6: [110.0, 220.0]
  x5y7: [110.0, 330.0]
  x5y8: [110.0, 440.0]
  x6y0: [220.0, -440.0]
  x6y1: [220.0, -330.0]
  x6y2: [220.0, -220.0]
  x6y3: [220.0, -110.0]
  x6y4: [220.0, 0.0]
  x6y5: [220.0, 110.0]
  x6y6: [220.0, 220.0]
  x6y7: [220.0, 330.0]
  x6y8: [220.0, 440.0]
  x7y0: [330.0, -440.0]
  x7y1: [330.0, -330.0]
  x7y2: [330.0, -220.0]
  x7y3: [330.0, -110.0]
  x7y4: [330.0, 0.0]
  x7y5: [330.0, 110.0]
  x7y6: [330.0, 220.0]
  x7y7: [330.0, 330.0]
  x7y8: [330.0, 440.0]
  x8y0: [440.0, -440.0]
  x8y1: [440.0, -330.0]
  x8y2: [440.0, -220.0]
  x8y3: [440.0, -110.0]
  x8y4: [440.0, 0.0]
  x8y5: [440.0, 110.0]
  x8y6: [440.0, 220.0]
  x8y7: [440.0, 330.0]
  x8y8: [440.0, 440.0]
fleets:
  swarm:
    template: s1000
    count: 1000
    name_prefix: s
    placement: {sites: {per_site: 13, spacing_m: 4.0}}
    departure_interval_s: 4.0
    missions: {origin_destination: {cruise_agl_m: [50.0, 90.0], speed_mps: 10.0}}
# The crossings are the take-off and landing pads: no cars or pedestrians on them.
world:
  traffic: !delete
# Two drones 50 m / 15 m apart are "not well clear"; the NMAC is the small-UAS one of MIT
# Lincoln Laboratory (docs/models/separation.md).
separation: {rate_hz: 10}
tracks: {rate_hz: 1}
