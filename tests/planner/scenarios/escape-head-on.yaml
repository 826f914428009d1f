# planner_sim_loop --trace's escape check (tests/planner/CMakeLists.txt): a ball at
# 20 m/s head-on. It comes into view about 7.3 m ahead, 0.3 s before contact, when
# the vehicle (at 3-4 m/s) can move aside by j t^3 / 6 = 0.06 m of the 0.65 m needed:
# no escape within the planner's limits even from the state at first sight.
name: escape-head-on
seed: 1
duration_s: 20
perception: oracle
vehicle: {start: [0, 0, 1.2], yaw_deg: 0, radius: 0.25}
mission: {waypoints: [[30, 0, 1.2]], repeat: 1, tolerance: 0.3}
obstacles:
  - {shape: sphere, radius: 0.4, center: [40, 0, 1.2], color: [200, 50, 50], motion: {type: line, velocity: [-20, 0, 0]}}
