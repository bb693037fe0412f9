# Desktop simulation basics (the seed's DesktopSim.rfs, Fig. 4): base rate and the rate
# groups every single-workstation configuration uses. Include it first, then override.
scenario:
  name: desktop_sim
  duration_s: 30.0
  seed: 1
  base_rate_hz: 1000   # one tick = 1 ms; every rate group below is a whole number of ticks
  workers: 1
rate_groups:
  # Flight control and vehicle dynamics share the seed's 100 Hz rate group (§II-F: RK4 at
  # 0.01 s "matches the update rate of the onboard flight control system rate group").
  # Within a group modules run in data-flow order: sensors read x(t), control computes
  # u(t), the plant integrates to t + 0.01 s. Modules in other groups exchange values
  # through double buffers (one base tick of latency, deterministic).
  flight: {rate_hz: 100}
# Where the scenario is: its one geodetic origin, which the plants, the estimators, GNSS
# and geodetic positions (vehicles, sites, waypoints) all read (central Helsinki, ground
# at 20 m). No city unless a scenario adds one (fragments/default_city.yaml or a file).
world:
  origin: {latitude_deg: 60.1699, longitude_deg: 24.9384, altitude_m: 20.0}
  city: {source: none}
