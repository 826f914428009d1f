# Held-out copy B of perception-hover (the same layout and camera): another seed, the
# walker at 1.4 m/s and the runner at 2.2 m/s, starting elsewhere on their lines
# (motion.phase). A change to perception is tuned on perception-hover and checked
# here and on copy C, which it was not tuned on (scripts/compare.py replay).
name: perception-hover-b
seed: 12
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
     motion: {type: reciprocate, to: [-2, 3, 0.875], speed: 1.4, phase: 0.4, turn_accel: 2.0}}
  # running person on a diagonal that crosses the walker's line
  - {shape: human, height: 1.8, width: 0.5, center: [0.5, 3, 0.9], color: [210, 70, 60],
     motion: {type: reciprocate, to: [-1.5, -3, 0.9], speed: 2.2, phase: 0.25, turn_accel: 3.0}}
  # a ball at the camera's height
  - {shape: sphere, radius: 0.25, center: [-3, -2, 1.2], color: [230, 200, 40],
     motion: {type: reciprocate, to: [0, 2, 1.2], speed: 1.5, phase: 0.3, turn_accel: 3.0}}
  # static objects near the paths
  - {shape: box, size: [0.8, 0.8, 1.5], center: [0.3, -1.6, 0.75], color: [150, 120, 90]}
  - {shape: cylinder, radius: 0.25, height: 2.0, center: [-1.0, 2.3, 1.0], color: [90, 160, 90]}
  - {shape: box, size: [1.0, 1.0, 1.0], center: [1.0, 1.0, 0.5], color: [170, 170, 170], yaw_deg: 30}
