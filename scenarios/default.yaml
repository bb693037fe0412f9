# The default scenario (README's main job): a DJI S1000 at 7.36 kg takes off from a park
# of the default procedural city (placed in central Helsinki, with cars and pedestrians),
# flies round a 110 m city block at 20 m AGL and 5 m/s along the streets between the
# buildings under the flight management and flight control systems, returns to the park
# and lands (missions/city_block_loop.yaml). The flight control and management systems fly
# on the INS/GNSS EKF's estimate (IMU, barometer, magnetometer, GNSS whose satellites the
# buildings block and reflect); truth is logged beside it.
include:
  - waypoint_loop.yaml
  - fragments/default_city.yaml
scenario:
  name: default
  duration_s: 170.0
  description: S1000 city-block loop through the default procedural city (FMS + FCS, calm air)
templates:
  s1000:
    modules:
      # How close the flight comes to buildings and obstacles (truth; summary metric).
      clearance:
        type: clearance_monitor
        rate_group: flight
      # A Velodyne VLP-16 on top of the airframe scanning the city (cars and pedestrians
      # included); every 100th scan (every 10 s) is written to out/default/uav1/lidar/*.pcd.
      lidar:
        type: lidar
        rate_group: flight
        params:
          preset: data/sensors/lidar/velodyne_vlp16.yaml
          mount_position_m: [0.0, 0.0, 0.15]
          write_every_n_scans: 100
      # A forward camera pitched 20 deg down, 1 frame per second, every 10th frame written
      # to out/default/uav1/camera/ as rgb_*.png and depth_*.png (16-bit, mm).
      camera:
        type: camera
        rate_group: camera
        params: {width: 320, height: 240, hfov_deg: 90, mount_rpy_deg: [0.0, 20.0, 0.0], write_every_n_frames: 10}
    connections:
      clearance.truth: self.truth
      lidar.truth: self.truth
      camera.truth: self.truth
rate_groups:
  camera: {rate_hz: 1}
vehicles:
  uav1:
    position_enu_m: [-55.0, -165.0, 0.5]   # in the park south of the block
    mission: missions/city_block_loop.yaml
