# The embedded default world: a procedural city (8 x 8 blocks of 90 m, 20 m streets, heights
# lognormal around 15 m rising to ~37 m in the centre; models/world/procedural_city.hpp)
# placed at the scenario origin in central Helsinki (desktop_sim.yaml). Streets are centred on
# x, y = 0, +-110, +-220, ... m, so the origin is a street crossing. No download needed.
world:
  city:
    source: procedural
    procedural: {seed: 1, blocks_east: 8, blocks_north: 8, block_size_m: 90.0, street_width_m: 20.0}
  # Cars on the streets and pedestrians on the sidewalks: seen by LIDAR and cameras,
  # collidable. Their poses are a function of time, moved 50 times a second.
  traffic: {cars: 40, pedestrians: 80, seed: 1, update_rate_hz: 50}
