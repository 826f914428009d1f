# The paper's system test (Fig. 1 / Fig. 11a): static boxes, then a person walking
# toward the drone and across its path; fly 15 m with the full pipeline.
name: system-demo
seed: 3
duration_s: 60
real_time_factor: 1.0
perception: pipeline
vehicle: {start: [0, 0, 1.2], yaw_deg: 0, radius: 0.25}
mission:
  waypoints: [[15, 0, 1.2]]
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
  - {shape: box, size: [1.0, 1.0, 2.0], center: [4.0, 1.3, 1.0], color: [180, 140, 90]}
  - {shape: box, size: [1.0, 1.5, 2.0], center: [5.5, -1.6, 1.0], color: [160, 120, 80]}
  - {shape: box, size: [1.2, 1.0, 2.2], center: [8.0, 2.6, 1.1], color: [170, 130, 100], yaw_deg: 20}
  # the person walks toward the drone and across the path, and back
  - {shape: human, height: 1.75, width: 0.5, center: [13, 4, 0.875], color: [50, 90, 200],
     motion: {type: reciprocate, to: [8, -3.5, 0.875], speed: 1.3}}
