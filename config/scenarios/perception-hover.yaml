# The paper's dynamic perception test (section 5.2.1, Fig. 9): the vehicle hovers at
# (-6, 0, 1.2) facing +x; one moving ball and two people (one walking, one running)
# reciprocate on straight lines that pass close to each other and to static objects,
# 3-7 m in front of the camera. They turn round at the ends with bounded acceleration
# (motion.turn_accel), as real people do, instead of the sim's default instant
# reversal: the walker 2 m/s^2 (0.6 s from 1.2 m/s to rest), the runner 3 m/s^2
# (0.9 s from 2.7 m/s, a shuttle-run turn), the ball 3 m/s^2. Remove the keys for the
# instant reversal of the figures before issue 8's turnaround (perception README).
name: perception-hover
seed: 11
duration_s: 60
real_time_factor: 1.0
perception: pipeline
vehicle: {start: [-6, 0, 1.2], yaw_deg: 0, radius: 0.25}
mission: {waypoints: [], repeat: 1, tolerance: 0.3}   # hover at the start
camera:
  width: 424
  height: 240
  fps: 30
  hfov_deg: 85.2
  vfov_deg: 58
  max_range: 8.0
  depth_noise: 0.001
  mount: {xyz: [0.1, 0, 0], rpy_deg: [0, 0, 0]}
obstacles:
  # walking person, straight across the view 4 m ahead
  - {shape: human, height: 1.75, width: 0.5, center: [-2, -3, 0.875], color: [60, 110, 200],
     motion: {type: reciprocate, to: [-2, 3, 0.875], speed: 1.2, turn_accel: 2.0}}
  # running person on a diagonal that crosses the walker's line
  - {shape: human, height: 1.8, width: 0.5, center: [0.5, 3, 0.9], color: [210, 70, 60],
     motion: {type: reciprocate, to: [-1.5, -3, 0.9], speed: 2.7, turn_accel: 3.0}}
  # a ball at the camera's height
  - {shape: sphere, radius: 0.25, center: [-3, -2, 1.2], color: [230, 200, 40],
     motion: {type: reciprocate, to: [0, 2, 1.2], speed: 1.5, phase: 0.3, turn_accel: 3.0}}
  # static objects near the paths
  - {shape: box, size: [0.8, 0.8, 1.5], center: [0.3, -1.6, 0.75], color: [150, 120, 90]}
  - {shape: cylinder, radius: 0.25, height: 2.0, center: [-1.0, 2.3, 1.0], color: [90, 160, 90]}
  - {shape: box, size: [1.0, 1.0, 1.0], center: [1.0, 1.0, 0.5], color: [170, 170, 170], yaw_deg: 30}
