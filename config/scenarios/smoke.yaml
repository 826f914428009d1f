# CI integration smoke test: a 7 m flight past one static box off the path while
# one slow person-sized ellipsoid crosses. Short and cheap.
name: smoke
seed: 1
duration_s: 30
real_time_factor: 1.0
perception: pipeline
vehicle: {start: [0, 0, 1.2], yaw_deg: 0, radius: 0.25}
mission:
  waypoints: [[7, 0, 1.2]]
  repeat: 1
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
obstacles:
  - {shape: box, size: [1.0, 1.0, 2.0], center: [3.5, 1.8, 1.0], color: [180, 60, 60]}
  - {shape: ellipsoid, size: [0.5, 0.5, 1.8], center: [5, -3.5, 0.9], color: [60, 60, 200],
     motion: {type: reciprocate, to: [5, 3.5, 0.9], speed: 0.6}}
