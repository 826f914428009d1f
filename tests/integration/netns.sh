#!/usr/bin/env bash
# Two hosts on one machine: network namespaces dvA<D> and dvB<D> joined by a veth
# pair (10.200.<D>.1 and .2, nothing else but lo). Host A runs dynavoid-run and the
# sim (the perception side: oracle obstacles), host B the planner and the bridge,
# started by dynavoid-run through `--wrap COMPONENT='ip netns exec dvB<D>'`. All
# over UDP, no shared memory; the oracle run of smoke.yaml must still complete.
#
#   netns.sh udp       SOURCE_DIR BIN_DIR DOMAIN   profile `udp`, multicast discovery
#   netns.sh discovery SOURCE_DIR BIN_DIR DOMAIN   profile `discovery_client` against
#                      fast-discovery-server on host A; multicast off on both links
#
# Without network namespaces (not root, or `ip netns add` refused), the udp mode
# exits 77 (ctest SKIP_RETURN_CODE) with the reason, and the discovery mode still
# flies through the discovery server, on one host over 127.0.0.1.
set -uo pipefail
mode=$1 src=$2 bin=$3 domain=$4
a=dvA$domain b=dvB$domain
net=10.200.$domain
tmp=$(mktemp -d)
run_pid= server_pid=
cleanup() {
  [ -n "$run_pid" ] && kill "$run_pid" 2>/dev/null && wait "$run_pid" 2>/dev/null
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null && wait "$server_pid" 2>/dev/null
  ip netns del $a 2>/dev/null
  ip netns del $b 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
check_report() {  # what the network decides, from report.json
python3 - "$tmp/run/report.json" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
# What the network decides: trajectories reached the bridge and the vehicle flew
# (collisions and the mission's outcome are the planner's: IntegrationRun tests them).
ok = r["timing_ms"]["planner_p50"] is not None and r["v_mean"] is not None and r["v_mean"] > 0.3 \
    and all(p in r["processes"] for p in ("dynavoid-sim", "dynavoid-planner", "dynavoid-bridge"))
print(f"report: completed {r['completed']}, collisions {r['collisions']}, waypoints {r['waypoints_reached']}, "
      f"v_mean {r['v_mean']} m/s, min clearance {r['min_clearance_m']}, planner p50 {r['timing_ms']['planner_p50']} ms")
sys.exit(0 if ok else 1)
EOF
}

no_netns=
if [ "$(id -u)" -ne 0 ]; then
  no_netns="network namespaces need root (ip netns add)"
elif ! command -v ip >/dev/null; then
  no_netns="ip (iproute2) missing; scripts/setup.sh installs it"
else
  ip netns del $a 2>/dev/null; ip netns del $b 2>/dev/null  # left over from a killed run
  err=$(ip netns add $a 2>&1) || no_netns="'ip netns add' failed here: $err"
fi
if [ -n "$no_netns" ]; then
  [ "$mode" = udp ] && { echo "SKIP: $no_netns"; exit 77; }
  echo "no network namespaces ($no_netns): discovery server on 127.0.0.1, one host"
  port=$((11800 + domain))  # not 11811: a server of the host's own may be there
  sed "s#<port>11811</port>#<port>$port</port>#" "$src/config/dds/profiles.xml" > "$tmp/profiles.xml"
  export FASTRTPS_DEFAULT_PROFILES_FILE=$tmp/profiles.xml
  fast-discovery-server -i 0 -l 127.0.0.1 -p $port > "$tmp/server.log" 2>&1 &
  server_pid=$!
  "$bin/dynavoid-run" "$src/config/scenarios/smoke.yaml" --out "$tmp/run" --domain $domain \
    --dds-profile discovery_client --set scenario.perception=oracle > "$tmp/run.log" 2>&1
  rc=$?
  tail -3 "$tmp/run.log"
  [ $rc -eq 0 ] || { echo "FAIL: dynavoid-run exited $rc"; tail -5 "$tmp/server.log"; exit 1; }
  check_report || exit 1
  echo "discovery server on one host: run reached its end"
  exit 0
fi
ip netns add $b
set -e
ip link add va$domain type veth peer name vb$domain
ip link set va$domain netns $a
ip link set vb$domain netns $b
ip -n $a addr add $net.1/24 dev va$domain
ip -n $b addr add $net.2/24 dev vb$domain
for ns in $a $b; do ip -n $ns link set lo up; done
ip -n $a link set va$domain up
ip -n $b link set vb$domain up
profile=udp
if [ "$mode" = udp ]; then
  # A LAN with multicast: SPDP discovery goes to 239.255.0.1 over the veth.
  ip -n $a route add 224.0.0.0/4 dev va$domain
  ip -n $b route add 224.0.0.0/4 dev vb$domain
else
  # No multicast at all: only the discovery server can introduce the participants.
  ip -n $a link set va$domain multicast off
  ip -n $b link set vb$domain multicast off
  profile=discovery_client
  sed "s#<address>127.0.0.1</address>#<address>$net.1</address>#" "$src/config/dds/profiles.xml" > "$tmp/profiles.xml"
  grep -q "<address>$net.1</address>" "$tmp/profiles.xml"
  export FASTRTPS_DEFAULT_PROFILES_FILE=$tmp/profiles.xml
  ip netns exec $a fast-discovery-server -i 0 -l $net.1 -p 11811 > "$tmp/server.log" 2>&1 &
  server_pid=$!
fi
set +e
echo "hosts: $a ($net.1: dynavoid-run, sim) and $b ($net.2: planner, bridge), profile $profile"

ip netns exec $a "$bin/dynavoid-run" "$src/config/scenarios/smoke.yaml" --out "$tmp/run" \
  --domain $domain --dds-profile $profile --set scenario.perception=oracle \
  --wrap "planner=ip netns exec $b" --wrap "bridge=ip netns exec $b" > "$tmp/run.log" 2>&1 &
run_pid=$!

# While it flies: the planner and the bridge really are on host B, the sim on A
# (/proc/PID/comm holds 15 characters: dynavoid-planne).
in_b=
for _ in $(seq 1 60); do
  in_b=$(ip netns pids $b | xargs -r -n1 -I{} cat /proc/{}/comm 2>/dev/null | sort | tr '\n' ' ')
  case "$in_b" in *dynavoid-bridge*dynavoid-planne*) break ;; esac
  sleep 0.5
done
in_a=$(ip netns pids $a | xargs -r -n1 -I{} cat /proc/{}/comm 2>/dev/null | sort | tr '\n' ' ')
echo "host A runs: $in_a"
echo "host B runs: $in_b"
fails=0
case "$in_b" in *dynavoid-bridge*dynavoid-planne*) ;; *) echo "FAIL: planner and bridge not in $b"; fails=1 ;; esac
case "$in_a" in *dynavoid-run*dynavoid-sim*) ;; *) echo "FAIL: run and sim not in $a"; fails=1 ;; esac
case "$in_a" in *dynavoid-planne*|*dynavoid-bridge*) echo "FAIL: planner or bridge in $a"; fails=1 ;; esac

wait $run_pid
rc=$?
run_pid=
tail -4 "$tmp/run.log"
if [ $rc -ne 0 ]; then
  echo "FAIL: dynavoid-run exited $rc"
  for f in "$tmp"/run/logs/*.log; do echo "== $f"; tail -5 "$f"; done
  [ -n "$server_pid" ] && { echo "== server"; tail -5 "$tmp/server.log"; }
  exit 1
fi
# The DDS traffic crossed the link both ways (a planner that reached nothing would
# not have flown the mission, but count it too).
tx=$(ip netns exec $a cat /sys/class/net/va$domain/statistics/tx_bytes)
rx=$(ip netns exec $a cat /sys/class/net/va$domain/statistics/rx_bytes)
echo "link A->B $tx bytes, B->A $rx bytes"
[ "$tx" -gt 100000 ] && [ "$rx" -gt 100000 ] || { echo "FAIL: less than 100 kB crossed the link one way"; fails=1; }
check_report || fails=1
[ $fails -eq 0 ] || { echo "FAIL"; exit 1; }
echo "two hosts ($mode): run completed"
