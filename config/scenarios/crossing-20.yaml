# The paper's motion planning test (section 5.2.2, Fig. "motion_plan_test"): fly
# (0,0,1.2) <-> (20,0,1.2) ten times while 20 human-sized ellipsoids (0.5x0.5x1.8 m)
# cross the path at 1-3 m/s. Obstacle states come from the sim's oracle limited to
# the camera FOV (85.2 x 58 deg, 8 m), as in the paper's comparison.
name: crossing-20
seed: 7
duration_s: 400
real_time_factor: 1.0
perception: oracle
vehicle: {start: [0, 0, 1.2], yaw_deg: 0, radius: 0.25}
mission:
  waypoints: [[20, 0, 1.2], [0, 0, 1.2]]
  repeat: 10
  tolerance: 0.3
camera:
  width: 424
  height: 240
  fps: 30
  hfov_deg: 85.2
  vfov_deg: 58
  max_range: 8.0
  depth_noise: 0.001
  mount: {xyz: [0.1, 0, 0], rpy_deg: [0, 0, 0]}
crossers:
  count: 20
  speed: [1, 3]
  shape: {shape: ellipsoid, size: [0.5, 0.5, 1.8]}
  region: {min: [2, -6, 0.9], max: [18, 6, 0.9]}
