# Common set-up of the NASA NESC atmospheric check cases (NASA/TM-2015-218675, "Check-Cases
# for Verification of 6-Degree-of-Freedom Flight Vehicle Simulations", 2015): rotating WGS-84
# ellipsoidal Earth with J2 gravitation, U.S. Standard Atmosphere 1976, still air, a rigid
# body template `nesc_body`, and one CSV log at 0.1 s whose columns carry the reference
# tools' names and US units, so the output (<out>/body/nesc_case_NN.csv) diffs directly
# against data/nesc/Atmos_XX_*/Atmos_XX_sim_NN.csv. Each case file
# (scenarios/validation/nesc_case_NN.yaml) includes this and instantiates the template as
# vehicle `body` with its vehicle file, initial condition and log file name.
scenario:
  duration_s: 30.0  # every atmospheric check case used here runs 30 s (TM; reference files end at t = 30.0)
  seed: 1
  base_rate_hz: 1000  # 1 ms base tick
  workers: 1
rate_groups:
  # RK4 at 100 Hz. The ballistic and tumbling motions here are slow next to 0.01 s (body
  # rates below 40 deg/s): running the plant at 1 kHz instead changes altitude by < 4e-7 ft,
  # Euler angles by < 3e-5 deg and body rates by < 5e-6 deg/s over 30 s (docs/validation.md),
  # three orders of magnitude inside the check tolerances.
  dynamics: {rate_hz: 100}
# The origin: equator / prime meridian on the ellipsoid. No city: a free body in still air.
world:
  origin: {latitude_deg: 0.0, longitude_deg: 0.0, altitude_m: 0.0}
  city: {source: none}
templates:
  nesc_body:
    modules:
      self:
        type: multicopter_plant
        rate_group: dynamics
        params:
          world:
            earth: round  # W = ECEF, rotating at 7.292115e-5 rad/s
            gravity: wgs84  # (round Earth always uses the J2 field; stated for the reader)
            atmosphere: standard  # U.S. Standard Atmosphere 1976, no temperature offset
          integrator: rk4
    logs:
      nesc:
        rate_hz: 10  # the reference tools' 0.1 s output interval
        columns:
          - {name: altitudeMsl_ft, variable: self.truth.altitude_msl_m, unit: ft}  # above the WGS-84 ellipsoid, as the TM's "MSL"
          - {name: feVelocity_ft_s_X, variable: self.truth.velocity_ned_mps.x, unit: ft/s}  # Earth-relative, local NED north
          - {name: feVelocity_ft_s_Y, variable: self.truth.velocity_ned_mps.y, unit: ft/s}  # east
          - {name: feVelocity_ft_s_Z, variable: self.truth.velocity_ned_mps.z, unit: ft/s}  # down
          - {name: altitudeRateWrtMsl_ft_min, variable: self.truth.velocity_enu_mps.z, unit: ft/min}  # up component = dh/dt
          - {name: eulerAngle_deg_Yaw, variable: self.truth.yaw_rad, unit: deg}  # FRD relative to local NED, (-180, 180]
          - {name: eulerAngle_deg_Pitch, variable: self.truth.pitch_rad, unit: deg}
          - {name: eulerAngle_deg_Roll, variable: self.truth.roll_rad, unit: deg}
          - {name: bodyAngularRateWrtEi_deg_s_Roll, variable: self.truth.body_rate_frd_radps.x, unit: deg/s}  # inertial p
          - {name: bodyAngularRateWrtEi_deg_s_Pitch, variable: self.truth.body_rate_frd_radps.y, unit: deg/s}  # inertial q
          - {name: bodyAngularRateWrtEi_deg_s_Yaw, variable: self.truth.body_rate_frd_radps.z, unit: deg/s}  # inertial r
          - {name: longitude_deg, variable: self.truth.longitude_rad, unit: deg}
          - {name: latitude_deg, variable: self.truth.latitude_rad, unit: deg}  # geodetic
          - {name: trueAirspeed_nmi_h, variable: self.truth.airspeed_mps, unit: nmi/h}  # still air: |Earth-relative velocity|
