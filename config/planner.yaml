# dynavoid planner core parameters (components/planner/README.md). Every key is optional;
# unknown keys are an error. Units SI. Values from the paper's Table 2 where it has them.
mode: dynamic               # "dynamic" (paper) | "static": every obstacle static (baseline)
v_max: 4.0                  # m/s, speed limit and |v'_des|. Faster, a crosser on a collision course stands nearer the nose (bearing atan(u / v)), in the view. scripts/compare.py flights, paired against 3.5: crossing-20 pipeline seeds 501-620 0.433 -> 0.400 collisions a world (-0.03 +- 0.08), held out 141-260 0.508 -> 0.458 (-0.05 +- 0.09), unsafe steps 4.1 -> 2.2 / 3.8 -> 2.0, v_mean 1.77 -> 1.83; oracle (--oracle, seeds 101-160) 0.117 -> 0.033 (-0.08 +- 0.04), v_mean 2.17 -> 2.32; 4.5: pipeline +0.01 +- 0.08 (501-620), oracle 0.100. The paper's crossing test averages 2.24
a_max: 6.0                  # m/s^2, acceleration limit of eq. 20 (Table 2)
j_max: 14.0                 # m/s^3, jerk limit of eq. 16/20 (a_max in 0.43 s): the tilt rate ~j/g stays under egomotion's 1.5 rad/s gate (omega_max, Table 2); crossing-20 with the yaw at <= 1.2 rad/s: 3 % of the states over the gate, 13 % with 20
eta1: 10.0                  # eq. 20 weight of t_v (Table 2)
eta2: 6.0                   # eq. 20 weight of d_trj (Table 2)
K: 3.0                      # eq. 20 horizon factor of p_end (Table 2)
epsilon: 0.05               # m, eq. 19 tolerance, r_safe = r_uav + epsilon (Table 2)
r_uav: 0.25                 # m, vehicle radius
t_ct: 0.01                  # s, controller delay of eq. 9 (Table 2)
t_pl_fixed_s: -1.0          # s, t_pl of eq. 9; < 0: the planner's measured previous step time
max_lag_iterations: 5       # Algorithm 2 lines 13-16, lag compensation iterations
collision_horizon_s: 3.0    # s, a pyramid counts only if the relative ray reaches the box within this
                            # (4 flew 0.412 collisions a world against 0.321, seeds 2001-2240, pipeline)
obstacle_range_m: 8.0       # m, obstacles whose box is farther than this are ignored
obstacles_timeout_s: 0.5    # s, now - obstacles stamp beyond this: stale, brake to hover
state_timeout_s: 0.2        # s, now - vehicle state stamp beyond this: stale, brake to hover
goal_tolerance: 0.3         # m, goal reached (hover) within this distance
approach_decel: 3.0         # m/s^2, |v'_des| <= sqrt(2 approach_decel d_goal) near the goal; 0 disables
escape_speed: 1.0           # m/s, relative speed out of an inflated box the vehicle is inside (1.5: 0.362 collisions a world against 0.321, +0.042 +- 0.045, seeds 2001-2240; at vertical_cost_weight 0.5: 0.246 against 0.225, +0.021 +- 0.038)
escape_faces: 4              # an escape may leave by any of the 4 nearest faces no deeper than 2x the least + 0.1 m (1: least penetration only); 4 halved the unfinished crossing-20 runs (16 -> 8 of 40)
z_min: 0.6                  # m, altitude band: proposals whose transition (eq. 16-17) or horizon goes below are rejected
z_max: 1.0e9                # m, ... above (extension; no ceiling by default: 3.0 gave more collisions in crossing-20)
band_desired_velocity: true   # v'_des too is lifted (same speed) until its transition stays in the band (extension): crossing-20 oracle, 60 worlds, ground counted: 6.8 collisions a world and 0 unfinished, against 11.0 and 14
                              # it also limits the descent to about (z - z_min) / (3 s - t_v), which keeps the vehicle above crossers it climbed over;
                              # ending the drift at the waypoint instead: crossing-20 pipeline (seeds 501-620) 0.925 -> 1.450 collisions a world, v_mean 1.98 -> 2.34
proposals_from_current: true  # also project the current relative velocity v̂_n - v_obs (the paper's v_rel)
current_velocity_weight: 1.0  # candidate cost w |v - v̂_n| + (1 - w) |v - v'_des| (eq. 14 from the current velocity)
previous_choice_weight: 2.0   # candidate cost + this |v - v_des of the previous step|, which is also projected onto the violated pyramids (extension); 0: off (the paper).
                              # the choice no longer jumps between ways round as the estimates move: crossing-20 pipeline (scripts/compare.py flights, paired)
                              # seeds 501-620 0.717 -> 0.550 collisions a world (-0.17 +- 0.12), held out 141-260 0.708 -> 0.583 (-0.13 +- 0.09), v_mean -0.04 m/s (with escape_hold_yaw)
vertical_cost_weight: 0.5    # the vertical part of those distances (candidate cost) counts this many times (extension): ways over a mover before ways round it; 1: isotropic (the paper).
                              # crossing-20 pipeline (scripts/compare.py flights, paired against 1): seeds 2001-2240 0.321 -> 0.225 collisions a world (-0.096 +- 0.047),
                              # held out 2241-2360 0.325 -> 0.267 (-0.058 +- 0.062), v_mean -0.03 m/s; 3 (ways round first): 0.963 (+0.642 +- 0.068, 2001-2240); 0.25: 0.279 against 0.5's 0.225 (+0.054 +- 0.045, 2001-2240)
escape_hold_yaw: true         # while escaping static boxes only, the heading is held, not turned toward v_des (extension): system-demo (pipeline, seeds 1-10) v_mean 1.74 -> 2.04 with previous_choice_weight 2
second_level_proposals: true  # also project a proposal onto the first other pyramid it violates
transition_check: true      # also check the transition (eq. 16-17, the way while the velocity changes) against the kept boxes moved on at their velocities; a candidate cutting through one is passed over for one that does not, else the one whose contact comes latest (extension). crossing-20 oracle (planner_sim_loop, seeds 101-220 / 221-340): 0.23 / 0.26 collisions a world against 0.38 / 0.38 without
transition_check_dt: 0.04   # s, sampling step of that check
transition_check_max: 24    # candidates passed over at most (then the latest contact among them): bounds the step time with many obstacles
evasive_check: false        # while escaping (inside an inflated box), the chosen way (transition, then v_des) flown for evasive_horizon_s against the kept
                            # inflated boxes moved on at their velocities; when it comes closer than evasive_clearance_m (or deeper into the box it is in), the
                            # cheapest candidate whose way keeps that clearance instead (the proposals, 26 directions at v_max and v_max / 2, hovering), else the
                            # one with the most (extension). Off: crossing-20 pipeline flights 0.583 -> 0.550 collisions a world on seeds 2001-2240
                            # (-0.033 +- 0.054), 0.675 -> 0.517 on 1001-1120 (a high draw), oracle +0.002 +- 0.005 over 1,200 worlds: not shown to help;
                            # at vertical_cost_weight 0.5 on: 0.242 against 0.225 (+0.017 +- 0.017, 2001-2240)
evasive_when_avoiding: true # the same check of the chosen way on avoiding steps (outside every inflated box; and escaping ones while evasive_check is off), against every kept box and the dropped
                            # ones, with no clearance asked beyond the box: a way that enters one is replaced by the cheapest that does not (extension).
                            # crossing-20: oracle 0.090 -> 0.054 collisions a world (seeds 1001-2200, -0.036 +- 0.009), pipeline 0.583 -> 0.358 (2001-2240,
                            # -0.225 +- 0.063), v_mean -0.03 m/s; false: off
evasive_when_no_safe: true  # the same check of the brake when no velocity is safe (toward the nearest obstacle's velocity): a way into a box is
                            # replaced by the cheapest that is not, as the brake's target (extension). crossing-20: oracle 0.054 -> 0.050 collisions
                            # a world (seeds 1001-2200, -0.004 +- 0.002), pipeline 0.358 -> 0.333 (2001-2240, -0.025 +- 0.018); false: the paper's brake
evasive_horizon_s: 1.5      # s (1.0: 0.312 collisions a world against 0.225, +0.087 +- 0.046, seeds 2001-2240; 2.0: 0.421 against 0.358 at earlier defaults)
evasive_clearance_m: 0.1    # m, to the inflated boxes (r_safe, and the dynamic margin for perceived movers)
evasive_dt: 0.05            # s, sampling step of the way
yaw_min_speed: 0.5          # m/s, below this horizontal |v_des| the heading is held
view_half_angle_deg: 42.6   # deg, half the camera hfov: heading farther than this from w_p is "blind"
blind_speed: 0.15           # m/s, |v'_des| cap while blind (turning after a waypoint) (extension); 0: off. Turning nearly in place keeps the vehicle out of the crossers' band until its camera faces the way. crossing-20 oracle at v_max 3.5 (planner_sim_loop, seeds 101-220): 0.32 collisions a world; 0.25: 0.28; 0.1: 0.23 but v_mean 2.24; at v_max 3.0: 0.5 gave 0.73 (v_mean 2.25), 0.25 0.42 (2.20), 0.1 0.33 (2.06)
look_deg: 30.0              # deg, after a blind turn (a turnaround) the heading goes on past the way by this, on in the turn's commanded direction, and back, at the blind speed (extension); 0: off.
                            # crossing-20 pipeline (scripts/compare.py flights, paired): seeds 501-620 0.925 -> 0.717 collisions a world (-0.21 +- 0.12),
                            # held out 141-260 0.958 -> 0.708 (-0.25 +- 0.12), v_mean -0.16 m/s; oracle (seeds 101-220) 0.325 -> 0.117, v_mean 2.31 -> 2.13; 45 at vertical_cost_weight 0.5: 0.267 against 0.225 (+0.042 +- 0.046, seeds 2001-2240)
look_rate: 1.0              # rad/s, of that look (under the bridge's max_yaw_rate, 1.2)
look_min_blind_s: 1.0       # s, blind turns shorter than this are no turnaround
yaw_scan_deg: 20            # deg, heading sweep about v_des while moving (extension); 0: camera along v_des. crossing-20 oracle (planner_sim_loop, seeds 221-340): 0.54 collisions a world against 1.39 without
yaw_scan_period_s: 1.2      # s, one sweep left, right and back (4 x 20 deg / 1.2 s = 1.16 rad/s: the bridge limits the yaw rate to 1.2 rad/s)
unknown_with_velocity_dynamic: true  # an unknown obstacle with a velocity (a mover perception has not confirmed yet) is dynamic (extension); false: static
dynamic_margin_m: 0.15       # m, boxes of dynamic obstacles with a covariance (perceived, not the oracle's) widened horizontally by this on top of r_safe (extension); 0: off. crossing-20 pipeline loop (planner_sim_loop --pipeline), seeds 181-220: 1.77 -> 1.27 collisions a world (-0.50 +- 0.31);
                             # seeds 2001-2240 (scripts/compare.py flights): 0.05 0.425, 0.3 0.438, against 0.321
velocity_margin_sigmas: 2.0  # (3: 0.317 collisions a world against 0.321, -0.004 +- 0.050, v_mean -0.07 m/s, seeds 2001-2240) a perceived mover's velocity is taken as known to within a horizontal disc of this many s.d. of its filter's
                            # horizontal velocity; its forbidden pyramid is widened by that disc (each side plane moved out by the radius)
                            # (extension); 0: off (the paper). crossing-20 pipeline (scripts/compare.py flights), paired: seeds 501-620
                            # 1.175 -> 0.925 collisions a world (-0.25 +- 0.15), held out 141-260 1.192 -> 0.958 (-0.23 +- 0.15), v_mean
                            # -0.05 m/s; 4: -0.45 +- 0.12 (501-620) at v_mean -0.16 and one world unfinished in 400 s
velocity_margin_max: 1.0    # m/s, bound on that radius (a new track's filter has s.d. up to 1 m/s)
unknown_velocity_margin: false  # the same disc for an unknown obstacle reported without a velocity (a track not yet measured), outside the
                            # static map: a thing first seen is not known to stand still (extension); off: such an obstacle is static, no margin
                            # (on: 0.342 against 0.358, seeds 2001-2240; at vertical_cost_weight 0.5 0.250 against 0.225, +0.025 +- 0.044, unsafe steps +3 a world)
obstacle_memory_s: 2.0      # s, dynamic obstacles that drop out of the input stay this long, moved on at their velocity (extension, planner::Session; 0: off): 60 seeds 5.8 collisions a run against 6.4
waypoint_margin_m: 0.0      # m, a waypoint is reached (next one taken, or the hover at the last) once the estimate is this much inside the mission tolerance, which the sim and the evaluator judge on the true position (at most half of it); 0: at the tolerance.
                            # 0.05: crossing-20 pipeline (scripts/compare.py flights, seeds 501-620) 0.433 -> 0.600 collisions a world (+0.17 +- 0.09), v_mean -0.06 m/s
solver:                     # eq. 20 solver (NLopt LN_COBYLA, 1-D in t_v)
  max_evaluations: 60       # objective evaluations per solve
  max_time_s: 0.0005        # s, wall-time limit per solve
  xtol_rel: 0.001           # relative tolerance on t_v
  t_v_min: 0.02             # s, lower bound of t_v
  t_v_max: 5.0              # s, upper bound of t_v
  speed_margin: 0.05        # speed along the jerk phase <= v_max (1 + margin) (extension)
  settle_dv: 0.2            # m/s, |a_end| <= sqrt(2 j_max settle_dv) = 2.83 m/s^2: overshoot bound of v_des (extension); 0: off
  settle_adaptive: true     # the part of a_end that only undoes an acceleration opposing dv is not counted against that bound (extension): crossing-20 oracle, 60 seeds (planner_sim_loop): 6.4 collisions a run against 8.3, 8 unfinished against 17
  settle_segment: true      # a settle segment ramps a_end to zero at j_max, ending exactly at v_des, |a_end| <= a_max as in the paper (extension; settle_dv, settle_adaptive unused); false: the paper's single segment
frontend:                   # waypoint front-end: angular search over static obstacles
  enabled: true             # false: w_p is always the mission goal
  lookahead_m: 6.0          # m, tested segment length / distance of w_p
  yaw_step_deg: 10.0        # deg, yaw search step
  max_yaw_deg: 90.0         # deg, largest yaw deviation from the goal direction
  pitch_step_deg: 15.0      # deg, pitch search step
  max_pitch_deg: 30.0       # deg, largest pitch deviation (0: horizontal only)
  margin_m: 0.2             # m, extra inflation of static boxes on top of r_safe
  w_goal: 1.0               # cost weight of the angle to the goal direction
  w_prev: 0.5               # cost weight of the angle to the previous direction
