# Fly on the estimated state (docs/estimation.md, "Flying on the estimate"): adds to the
# S1000 template its onboard sensors and the INS/GNSS EKF, whose vehicle-sensor facade
# `nav.sensors` replaces the truth facade `sensors.sensors` as what the FCS reads (a
# template with an FMS also wires `fms.sensors: nav.sensors`; s1000_fms.yaml wires the
# truth facade). Include it after s1000_vehicle.yaml,
# s1000_flight_system.yaml and s1000_fms.yaml. Back to truth: fragments/truth_navigation.yaml
# (the EKF then still runs and logs its error, open loop). The EKF starts at the vehicle's
# start position and heading and uses the scenario's origin (world: origin:).
#
# IMU in the `flight` group (100 Hz, the plant's group: it samples x(t) with no latency,
# deltas over 10 ms); barometer, magnetometer, battery monitor and motor telemetry in their
# own groups, offset from each other; GNSS at 5 Hz; the EKF in the IMU's group.
rate_groups:
  baro: {rate_hz: 50, offset_ticks: 1}
  mag: {rate_hz: 50, offset_ticks: 3}
  monitors: {rate_hz: 10, offset_ticks: 5}
  esc: {rate_hz: 50, offset_ticks: 7}
  gnss: {rate_hz: 5, offset_ticks: 9}
templates:
  s1000:
    modules:
      imu:
        type: imu
        rate_group: flight
        params:
          preset: data/sensors/imu/icm20602.yaml   # consumer MEMS, flight-controller class
          position_flu_m: [0.0, 0.0, 0.0]          # at the CG: the EKF has no IMU lever arm
      baro:
        type: barometer
        rate_group: baro
        params: {preset: data/sensors/baro/ms5611.yaml}
      mag:
        type: magnetometer
        rate_group: mag
        params:
          # Helsinki survey-class values (ESTIMATE: WMM2020 at 60.17 N, 24.94 E, 2025 gives
          # about 51.5 uT, 74.9 deg dip, 10.6 deg east); the EKF below uses the same declination.
          field: {model: fixed, intensity_uT: 51.5, inclination_deg: 74.9, declination_deg: 10.6}
          noise_sigma_uT: 0.3   # ESTIMATE: a consumer 3-axis magnetometer at 50 Hz
          lsb_uT: 0.15
      battery:
        type: battery_monitor
        rate_group: monitors
        params:  # ESTIMATE: a hobby power module
          voltage: {noise_sigma_V: 0.02, lsb_V: 0.01}
          current: {noise_sigma_A: 0.2, offset_A: 0.1, lsb_A: 0.05}
      esc:
        type: motor_telemetry
        rate_group: esc
        params: {motors: 8, speed: {noise_sigma_rpm: 5.0, lsb_rpm: 1.0}}
      gps:
        type: gnss_receiver
        rate_group: gnss
        params:
          constellation: [nominal_gps, nominal_galileo]
          epoch: {gps_week: 2300, gps_seconds: 302400}
          elevation_mask_deg: 10
          antenna_lever_arm_flu_m: [0.0, 0.0, 0.3]   # mast on the top plate
          # The EKF applies a fix at the time it arrives (no latency compensation), so the
          # receiver publishes at its epoch; study a latency with
          # --set templates.s1000.modules.gps.params.latency_s=0.2
          latency_s: 0.0
          # The one GNSS error budget of every shipped scenario: today's GPS/Galileo signal
          # in space and a dual-frequency receiver (no first-order ionosphere); the
          # receiver's built-in default is the 1990s L1 C/A budget of Parkinson & Spilker
          # (~5 m UERE), docs/models/gnss.md "Error budget". Errors stay correlated over
          # minutes, so a fix is off by a slowly varying metre or two.
          errors: {ephemeris_clock_sigma_m: 0.6, ionosphere_zenith_sigma_m: 0.1}
      nav:
        type: ins_gnss_ekf
        rate_group: flight
        params:
          gravity: wgs84                 # = uav1 world.gravity
          imu:  # the ICM-20602 preset in the EKF's datasheet units (docs/estimation.md)
            accel_vrw_mps_per_rth: 0.0588      # 100 ug/sqrt(Hz) x 9.80665e-6 x 60
            # The preset's 4 mdps/sqrt(Hz) is 0.24 deg/sqrt(h); raised 20x to cover its
            # unmodelled +-1 % scale factor and +-2 % cross-axis sensitivity, which leave up to
            # ~2.7 deg of tilt error after a 90 deg turn. With 0.24 the filter is that much
            # overconfident: at the first corner of the block loop it rejected every GNSS fix
            # and diverged (measured, docs/estimation.md "Flying on the estimate").
            gyro_arw_deg_per_rth: 5.0
            # Bias walks q = B sqrt(2 / tau) of the preset's instability (60 ug, 5 deg/h, 100 s):
            # 0.005 m/s^2/sqrt(h) and 42 (deg/h)/sqrt(h); raised for the same unmodelled terms.
            accel_bias_rw_mps2_per_rth: 0.02
            gyro_bias_rw_dph_per_rth: 60.0
            accel_bias_sigma_mps2: 0.35        # 25 mg turn-on (0.245) and 2 % cross-axis of g (0.2), RSS
            gyro_bias_sigma_dps: 1.0           # 1 dps turn-on tolerance
          # Velocity floor 0.2 m/s (receiver figure ~0.06): covers the time-correlated errors the
          # filter treats as white and the landing (the accelerometer misses the ground's
          # support, see docs/estimation.md).
          gnss: {antenna_flu_m: [0.0, 0.0, 0.3], position_floor_m: 0.5, velocity_floor_mps: 0.2}
          # 1.2 Pa RMS and 1 Pa steps are 0.1 m at sea level; doubled for the preset's few-Pa
          # drift, which the bias state follows slowly.
          baro: {noise_m: 0.2, estimate_bias: true, bias_rw_m_per_rth: 0.6}
          mag: {declination_deg: 10.6, direction_sigma_deg: 1.0}   # 0.3 uT of 51.5 uT is 0.33 deg per axis
          battery: {capacity_Ah: 15.0, initial_soc: 1.0}           # 6S2P Kokam 7.5 Ah
          # Started at the take-off point, as an autopilot starts from its home position: the
          # FCS and FMS latch their references and home on their first step, so the facade must
          # be valid from t = 0 (with `mode: gnss` it is zero until the first fix). The
          # position and heading are the vehicle's start (its entry under `vehicles:` or its
          # fleet placement); GNSS then takes over.
          initialization:
            mode: configured
            position_sigma_m: [2.0, 2.0, 0.2]
            velocity_sigma_mps: [0.1, 0.1, 0.1]
            attitude_sigma_deg: [2.0, 2.0, 10.0]
    connections:   # input: output
      imu.truth: self.truth
      baro.truth: self.truth
      mag.truth: self.truth
      battery.truth: self.truth
      esc.truth: self.truth
      gps.truth: self.truth
      nav.imu: imu.measurement
      nav.gnss: gps.fix
      nav.baro: baro.measurement
      nav.mag: mag.measurement
      nav.battery: battery.measurement
      nav.motors: esc.measurement
      nav.truth: self.truth      # evaluation only: the error output and the summary metrics
      fcs.sensors: nav.sensors
    # Truth, estimate and estimation error side by side (50 Hz), the GNSS fixes (5 Hz) and the
    # filter's bookkeeping. nav.error.* is estimate minus truth (position, velocity, attitude
    # as a rotation vector in ENU, yaw) with the NEES of each block.
    logs:
      navigation:
        file: navigation.csv
        rate_hz: 50
        variables:
          - self.truth.position_enu_m.*
          - nav.estimate.position_enu_m.*
          - nav.error.position_enu_m.*
          - nav.estimate.position_sigma_m.*
          - self.truth.velocity_enu_mps.*
          - nav.estimate.velocity_enu_mps.*
          - nav.error.velocity_enu_mps.*
          - self.truth.roll_rad
          - self.truth.pitch_rad
          - self.truth.yaw_rad
          - nav.estimate.roll_rad
          - nav.estimate.pitch_rad
          - nav.estimate.yaw_rad
          - nav.error.attitude_enu_rad.*
          - nav.error.yaw_rad
          - nav.estimate.attitude_sigma_rad.*
          - nav.error.nees_*
          - nav.estimate.accel_bias_mps2.*
          - nav.estimate.gyro_bias_radps.*
          - nav.estimate.gnss_used
          - nav.estimate.gnss_outage_s
          - nav.estimate.rejected_updates
          - nav.sensors.altitude_agl_m
      gnss:
        file: gnss.csv
        rate_hz: 5
        variables:
          - gps.fix.valid
          - gps.fix.satellites_used
          - gps.fix.satellites_nlos
          - gps.fix.hdop
          - gps.fix.position_enu_m.*
          - gps.fix.horizontal_accuracy_m
          - gps.fix.vertical_accuracy_m
          - gps.horizontal_error_m
          - gps.vertical_error_m
