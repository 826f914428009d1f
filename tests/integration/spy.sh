#!/usr/bin/env bash
# dynavoid-spy against a real run: dynavoid-run flies smoke.yaml with the sim's
# oracle perception (sim + planner + bridge) on domain 61, there and back for longer
# than the checks take, and the spy's list, echo, hz and latency must show what that
# run publishes; then the run is stopped.   spy.sh SOURCE_DIR BIN_DIR
set -uo pipefail
src=$1 bin=$2
domain=61
tmp=$(mktemp -d)
run_pid=
cleanup() {
  [ -n "$run_pid" ] && kill "$run_pid" 2>/dev/null && wait "$run_pid" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
spy() { "$bin/dynavoid-spy" "$@" --domain $domain --dds-profile loopback; }

"$bin/dynavoid-run" "$src/config/scenarios/smoke.yaml" --out "$tmp/run" --domain $domain \
  --set scenario.perception=oracle --set scenario.duration_s=90 \
  --set 'scenario.mission.waypoints=[[7,0,1.2],[0,0,1.2]]' --set scenario.mission.repeat=20 \
  > "$tmp/run.log" 2>&1 &
run_pid=$!
# The obstacles are echoed from the start, while the vehicle still hovers at the
# origin looking along +x with both of smoke.yaml's obstacles in view.
spy echo dynavoid/obstacles --count 30 --wait 30 > "$tmp/obstacles.txt" 2>&1 &
echo_pid=$!
for _ in $(seq 1 120); do
  grep -q "processes up" "$tmp/run.log" && break
  kill -0 $run_pid 2>/dev/null || break
  sleep 0.5
done
grep -q "processes up" "$tmp/run.log" || { cat "$tmp/run.log"; echo "FAIL: the run did not come up"; exit 1; }

# --- echo: fields by name, plausible values --------------------------------------
wait $echo_pid || fail "echo obstacles exited $?"
head -24 "$tmp/obstacles.txt"
[ "$(grep -c '^--- dynavoid/obstacles #' "$tmp/obstacles.txt")" -eq 30 ] || fail "echo obstacles: not 30 samples"
grep -q '^count: 2$' "$tmp/obstacles.txt" || fail "echo obstacles: count 2 (both obstacles in view at the start) never seen"
# smoke.yaml's static box: centre (3.5, 1.8, 1), box (3, 1.3, 0)-(4, 2.3, 2); the
# ellipsoid moves along y at x = 5, z = 0.9.
grep -Eq '^position: \[(.*, )?3\.5, 1\.8, 1(, |\])' "$tmp/obstacles.txt" || fail "echo obstacles: box centre (3.5, 1.8, 1) not printed"
grep -Eq '^aabb_min: \[(.*, )?3, 1\.3, 0(, |\])' "$tmp/obstacles.txt" || fail "echo obstacles: box aabb_min (3, 1.3, 0) not printed"
grep -Eq '^position: \[(.*, )?5, -?[0-9.e-]+, 0\.9(, |\])' "$tmp/obstacles.txt" || fail "echo obstacles: ellipsoid at x=5, z=0.9 not printed"
grep -Eq '^t_gap: nan$' "$tmp/obstacles.txt" || fail "echo obstacles: oracle t_gap should print nan"

# --- list: participants, topics, types, writer counts ---------------------------
spy list --wait 4 > "$tmp/list.txt"
cat "$tmp/list.txt"
for p in dynavoid-sim dynavoid-planner dynavoid-bridge dynavoid-run; do
  grep -qx "  $p" "$tmp/list.txt" || fail "list: participant $p missing"
done
# topic type writers (first writer's name)
while read -r topic type writers who; do
  grep -Eq "^$topic +$type +$writers +[0-9]+ +$who" "$tmp/list.txt" ||
    fail "list: expected '$topic $type $writers writer(s) by $who'"
done <<EOF
dynavoid/vehicle_state dynavoid::msg::VehicleState 1 dynavoid-bridge
dynavoid/obstacles dynavoid::msg::ObstacleArray 1 dynavoid-sim
dynavoid/trajectory dynavoid::msg::MotionPrimitive 1 dynavoid-planner
dynavoid/goal dynavoid::msg::Goal 1 dynavoid-run
clock dynavoid::msg::Clock 1 dynavoid-sim
sim/ground_truth dynavoid::msg::GroundTruth 1 dynavoid-sim
rt/fmu/out/vehicle_odometry px4_msgs::msg::dds_::VehicleOdometry_ 1 dynavoid-sim
rt/fmu/in/trajectory_setpoint px4_msgs::msg::dds_::TrajectorySetpoint_ 1 dynavoid-bridge
EOF
grep -Eq "^dynavoid/diagnostics +dynavoid::msg::Diagnostics +3 " "$tmp/list.txt" ||
  fail "list: dynavoid/diagnostics should have 3 writers (sim, planner, bridge)"

# Decoded with the TypeObject the bridge sent in discovery (not the compiled-in one).
spy echo dynavoid/vehicle_state --count 3 --wait 5 --types discovery > "$tmp/state.txt" 2> "$tmp/state.err"
head -40 "$tmp/state.txt"
grep -q "type from discovery" "$tmp/state.err" || { cat "$tmp/state.err"; fail "echo vehicle_state: not decoded with the type from discovery"; }
[ "$(grep -c '^--- dynavoid/vehicle_state #' "$tmp/state.txt")" -eq 3 ] || fail "echo vehicle_state: not 3 samples"
grep -q '^  frame_id: "E"$' "$tmp/state.txt" || fail "echo vehicle_state: header.frame_id \"E\" missing"
grep -Eq '^armed: (true|false)$' "$tmp/state.txt" || fail "echo vehicle_state: armed missing"
# position inside the smoke world (hovering at its waypoint the vehicle may be
# escaping the crosser: once, under load, at 2.6 m/s and climbing), orientation a
# unit quaternion
awk -F'[][,]' '
  /^position: / { n++; if (!($2 > -3 && $2 < 10 && $3 > -4 && $3 < 4 && $4 > 0.1 && $4 < 4)) bad++ }
  /^orientation: / { q = $2*$2 + $3*$3 + $4*$4 + $5*$5; if (q < 0.999999 || q > 1.000001) bad++ }
  END { exit !(n == 3 && bad == 0) }' "$tmp/state.txt" ||
  fail "echo vehicle_state: position outside the flight volume or orientation not unit"

# The compiled-in fallback (for writers that send no type, such as PX4's agent),
# forced: the planner's MotionPrimitive with its publish_stamp.
spy echo dynavoid/trajectory --count 2 --wait 5 --types builtin > "$tmp/traj.txt" 2> "$tmp/traj.err"
grep -q "type from compiled-in" "$tmp/traj.err" || { cat "$tmp/traj.err"; fail "echo trajectory: not decoded with the compiled-in type"; }
[ "$(grep -c '^--- dynavoid/trajectory #' "$tmp/traj.txt")" -eq 2 ] || fail "echo trajectory: not 2 samples"
grep -q '^publish_stamp: *$' "$tmp/traj.txt" || fail "echo trajectory: publish_stamp missing"

# --- hz: the sim's odometry is configured at 100 Hz (config/sim.yaml odometry_hz) --
spy hz rt/fmu/out/vehicle_odometry --duration 8 > "$tmp/hz.txt"
cat "$tmp/hz.txt"
# One line a second from the first sample on (matching may take seconds under load).
awk '/ Hz / { print $2 }' "$tmp/hz.txt" | sort -g | awk '{ r[n++] = $1 } END {
    if (n < 2) { print "fewer than 2 windows"; exit 1 }
    m = r[int(n / 2)]; print "median " m " Hz"; exit !(m > 70 && m < 130) }' ||
  fail "hz: vehicle_odometry median rate not within 70-130 Hz of the configured 100 Hz"

# --- latency: header.stamp against the sim clock ----------------------------------
spy latency dynavoid/vehicle_state --use-sim-time --duration 6 > "$tmp/latency.txt"
cat "$tmp/latency.txt"
awk '/latency p50/ { n++; p50 = $4; p99 = $7; k = $10
       if (!(p50 > -50 && p50 < 100 && p99 >= p50 && p99 < 500 && k > 10)) bad++ }
     END { exit !(n >= 2 && bad == 0) }' "$tmp/latency.txt" ||
  fail "latency: expected at least 2 lines of 'latency p50 X ms p99 Y ms over N samples' with -50 < X < 100, N > 10"

# The run was up for every check above (else they measured its shutdown).
kill -0 $run_pid 2>/dev/null || { tail -5 "$tmp/run.log"; fail "dynavoid-run ended during the checks"; }
if [ $fails -gt 0 ]; then
  echo "$fails check(s) failed"
  exit 1
fi
echo "spy: list, echo, hz, latency all as expected"
