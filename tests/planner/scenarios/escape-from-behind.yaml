# planner_sim_loop --trace's escape check (tests/planner/CMakeLists.txt): a ball at
# 7 m/s overtakes the vehicle from behind, out of the forward camera's view, 1.8 s
# after the start. The collision is one the crosser was never in view for.
name: escape-from-behind
seed: 1
duration_s: 20
perception: oracle
vehicle: {start: [0, 0, 1.2], yaw_deg: 0, radius: 0.25}
mission: {waypoints: [[30, 0, 1.2]], repeat: 1, tolerance: 0.3}
obstacles:
  - {shape: sphere, radius: 0.4, center: [-12, 0, 1.2], color: [200, 50, 50], motion: {type: line, velocity: [7, 0, 0]}}
