#!/usr/bin/env bash
# Cyclone DDS reads dynavoid: cyclone_sub (built with idlc -t from idl/) subscribes
# to dynavoid/vehicle_state and dynavoid/obstacles while dynavoid-run flies
# smoke.yaml with oracle perception (Fast DDS sim + planner + bridge) on DOMAIN,
# and checks every sample against the scenario.
#   cyclone.sh SOURCE_DIR BIN_DIR CYCLONE_SUB DOMAIN
set -uo pipefail
src=$1 bin=$2 sub=$3 domain=$4
tmp=$(mktemp -d)
run_pid=
cleanup() {
  [ -n "$run_pid" ] && kill "$run_pid" 2>/dev/null && wait "$run_pid" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT

# dynavoid-run's processes use the `loopback` profile (UDP on 127.0.0.1 besides
# shared memory): Cyclone joins them there, multicast discovery on lo.
export CYCLONEDDS_URI='<CycloneDDS><Domain Id="any"><General><Interfaces>
  <NetworkInterface address="127.0.0.1" multicast="true"/></Interfaces></General></Domain></CycloneDDS>'

"$sub" "$domain" 60 200 20 3.0 > "$tmp/sub.log" 2>&1 &
sub_pid=$!
"$bin/dynavoid-run" "$src/config/scenarios/smoke.yaml" --out "$tmp/run" --domain "$domain" \
  --set scenario.perception=oracle > "$tmp/run.log" 2>&1 &
run_pid=$!
# The subscriber ends on its own (enough samples, or its 60 s); a run that dies
# first ends the test at once.
while kill -0 $sub_pid 2>/dev/null && kill -0 $run_pid 2>/dev/null; do sleep 0.2; done
if ! kill -0 $sub_pid 2>/dev/null; then
  wait $sub_pid
  sub_rc=$?
else
  wait $run_pid
  echo "dynavoid-run ended (exit $?) before the subscriber had its samples"
  kill -TERM $sub_pid
  wait $sub_pid
  sub_rc=1
fi
cat "$tmp/sub.log"
kill -TERM $run_pid 2>/dev/null  # SIGINT is ignored by background jobs
wait $run_pid 2>/dev/null
run_pid=
if [ $sub_rc -ne 0 ]; then
  tail -5 "$tmp/run.log"
  for f in "$tmp"/run/logs/*.log; do [ -f "$f" ] && { echo "== $f"; tail -3 "$f"; }; done
  echo "FAIL: the Cyclone subscriber exited $sub_rc"
  exit 1
fi
echo "cyclone: vehicle_state and obstacles from Fast DDS read intact"
