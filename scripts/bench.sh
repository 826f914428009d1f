#!/usr/bin/env bash
# Benchmarks, outside ctest. Writes bench/results.md and bench/results.json with the
# machine and the commit.
#   scripts/bench.sh            every Google Benchmark (median and p99 over 5 repetitions)
#   scripts/bench.sh --paper    also the paper's tables: crossing-20 (oracle: dynamic and
#                               static planner; full pipeline) and perception-hover with
#                               each ablation, through dynavoid-run (tens of minutes)
#   scripts/bench.sh --report  only rewrite bench/results.* from what bench/raw holds
set -euo pipefail
cd "$(dirname "$0")/.."
PAPER=0 REPORT_ONLY=0
[ "${1:-}" = "--paper" ] && PAPER=1
[ "${1:-}" = "--report" ] && REPORT_ONLY=1
mkdir -p bench/raw
PY=/usr/bin/python3
if [ "$REPORT_ONLY" = 0 ]; then
  scripts/setup.sh
  scripts/build.sh >/dev/null
  COMMIT=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
  MACHINE="$(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo), $(uname -m), load $(cut -d' ' -f1-3 /proc/loadavg)"
  printf '%s\n%s\n' "$COMMIT" "$MACHINE" > bench/raw/meta.txt  # what was measured, where
else
  COMMIT=$(sed -n 1p bench/raw/meta.txt 2>/dev/null || echo unknown)
  MACHINE=$(sed -n 2p bench/raw/meta.txt 2>/dev/null || echo unknown)
fi

if [ "$REPORT_ONLY" = 0 ]; then
for b in build/bin/bench_*; do
  [ -x "$b" ] || continue
  # Google Benchmarks only (bench_perception_scene is a scene replay that takes a
  # scenario: it is not timed here)
  "$b" --benchmark_list_tests >/dev/null 2>&1 || continue
  name=$(basename "$b")
  echo "bench: $name"
  "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
       --benchmark_out="bench/raw/$name.json" --benchmark_out_format=json >/dev/null
done

# The paper's planner test in one process (planner_sim_loop: sim + bridge + planner
# cores, oracle obstacles), 20 seeded worlds per planner mode; seconds, not minutes.
if [ -x build/bin/planner_sim_loop ]; then
  for mode in dynamic static; do
    echo "loop: crossing-20, planner.mode=$mode, 20 worlds"
    for s in $(seq 101 120); do
      build/bin/planner_sim_loop config/scenarios/crossing-20.yaml --set scenario.seed=$s \
        --set planner.mode=$mode || true
    done > "bench/raw/loop-$mode.txt"
  done
fi

if [ "$PAPER" = 1 ]; then
  run() {  # tag scenario args...
    local tag=$1 scen=$2; shift 2
    echo "paper: $tag"
    build/bin/dynavoid-run "$scen" --out "bench/raw/run-$tag" "$@" > "bench/raw/run-$tag.log" 2>&1 || true
  }
  run crossing-oracle-dynamic config/scenarios/crossing-20.yaml
  run crossing-oracle-static config/scenarios/crossing-20.yaml --set planner.mode=static
  # The nodes' clock advances between clock samples: e2e is resolved below a
  # millisecond at the default 10 ms clock, which the CPU figures include.
  run crossing-pipeline config/scenarios/crossing-20.yaml --set scenario.perception=pipeline
  run hover-full config/scenarios/perception-hover.yaml
  run hover-no-feature config/scenarios/perception-hover.yaml --set perception.use_feature_vector=false
  run hover-no-trackpoint config/scenarios/perception-hover.yaml --set perception.use_track_point=false
  run hover-no-overlap config/scenarios/perception-hover.yaml --set egomotion.overlap=false
fi
fi  # REPORT_ONLY

"$PY" - "$COMMIT" "$MACHINE" <<'PYEOF'
import glob, json, os, sys
commit, machine = sys.argv[1], sys.argv[2]
out = {"commit": commit, "machine": machine, "benchmarks": {}, "runs": {}}
md = ["# dynavoid benchmarks", "", f"commit {commit}; machine: {machine}", "",
      "## Google Benchmarks (5 repetitions)", "",
      "| benchmark | median real | median cpu | p99 real |", "|---|---|---|---|"]
for f in sorted(glob.glob("bench/raw/bench_*.json")):
    data = json.load(open(f))
    rows = {}
    for b in data.get("benchmarks", []):
        agg = b.get("aggregate_name")
        if not agg:
            continue
        rows.setdefault(b["run_name"], {})[agg] = b
    for name, aggs in rows.items():
        med = aggs.get("median", {})
        p99 = aggs.get("p99", {})
        unit = med.get("time_unit", "ns")
        entry = {"median_real": med.get("real_time"), "median_cpu": med.get("cpu_time"),
                 "p99_real": p99.get("real_time"), "unit": unit}
        out["benchmarks"][name] = entry
        fmt = lambda v: "n/a" if v is None else f"{v:.3g} {unit}"
        md.append(f"| {name} | {fmt(entry['median_real'])} | {fmt(entry['median_cpu'])} | {fmt(entry['p99_real'])} |")
paper = {"a_mean": 2.96, "v_mean": 2.24, "l_traj_m": 25.21, "mota": 0.843, "motp_m": 0.15, "vel_err_mps": 0.21}
loops = sorted(glob.glob("bench/raw/loop-*.txt"))
if loops:
    md += ["", "## crossing-20 in one process (planner_sim_loop, oracle, seeds 101-120)", "",
           "| planner | worlds | collisions | per world | worlds without collision | unfinished | a_mean | v_mean | l_traj |",
           "|---|---|---|---|---|---|---|---|---|",
           "| paper (Ours) | | 0 | 0 | | | 2.96 | 2.24 | 25.21 |"]
    for f in loops:
        rows = []
        for line in open(f):
            kv = dict(t.split("=", 1) for t in line.split() if "=" in t)
            if "collisions" in kv:
                rows.append(kv)
        if not rows:
            continue
        mode = os.path.basename(f)[5:-4]
        num = lambda k: [float(r[k]) for r in rows if r.get(k) not in (None, "nan")]
        mean = lambda k: (sum(num(k)) / len(num(k))) if num(k) else None
        coll = sum(int(r["collisions"]) for r in rows)
        clean = sum(1 for r in rows if r["collisions"] == "0" and r["completed"] == "1")
        unfinished = sum(1 for r in rows if r["completed"] != "1")
        entry = {"worlds": len(rows), "collisions": coll, "clean": clean, "unfinished": unfinished,
                 "a_mean": mean("a_mean"), "v_mean": mean("v_mean"), "l_traj": mean("l_traj")}
        out["runs"]["loop-" + mode] = entry
        g = lambda v: "null" if v is None else f"{v:.3g}"
        md.append(f"| {mode} | {len(rows)} | {coll} | {coll / len(rows):.2f} | {clean} | {unfinished} | "
                  f"{g(entry['a_mean'])} | {g(entry['v_mean'])} | {g(entry['l_traj'])} |")
runs = sorted(glob.glob("bench/raw/run-*/report.json"))
if runs:
    md += ["", "## The paper's tables (dynavoid-run)", "",
           "| run | completed | collisions | a_mean | v_mean | l_traj | MOTA | MOTP | vel_err | step p50 ms | t_opt p50 ms | e2e p50 / p99 ms | onboard CPU (cores) |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
           "| paper | | 0 | 2.96 | 2.24 | 25.21 | 0.843 | 0.15 | 0.21 | | 3.15 | | |",
           "| targets (issues 5, 6, 8) | | 0 | <= 2.96 | >= 2.24 | <= 25.21 | >= 0.90 | <= 0.10 | <= 0.15 | <= 0.3 | <= 0.1 | 5 / 10 | < 0.25 |"]
    for f in runs:
        r = json.load(open(f))
        tag = os.path.basename(os.path.dirname(f))[4:]
        out["runs"][tag] = r
        p = r.get("perception") or {}
        t = r.get("timing_ms") or {}
        g = lambda v: "" if v is None else (f"{v:.3g}" if isinstance(v, float) else str(v))
        procs = r.get("processes") or {}
        onboard = [v.get("cpu_s") for k, v in procs.items() if k != "dynavoid-sim" and v.get("cpu_s") is not None]
        sim_t = r.get("sim_time_s") or 0
        cpu = sum(onboard) / sim_t if onboard and sim_t > 0 else None  # real_time_factor 1: sim s = wall s
        r["onboard_cpu_cores"] = cpu
        e2e = "" if t.get("e2e_p50") is None else f"{g(t.get('e2e_p50'))} / {g(t.get('e2e_p99'))}"
        flew = r.get("l_traj_m") is not None  # hover runs have no flight figures
        md.append(f"| {tag} | {r.get('completed')} | {r.get('collisions')} | {g(r.get('a_mean') if flew else None)} | {g(r.get('v_mean') if flew else None)} | "
                  f"{g(r.get('l_traj_m'))} | {g(p.get('mota'))} | {g(p.get('motp_m'))} | {g(p.get('vel_err_mps'))} | "
                  f"{g(t.get('planner_p50'))} | {g(t.get('t_opt_p50'))} | {e2e} | {g(cpu)} |")
os.makedirs("bench", exist_ok=True)
json.dump(out, open("bench/results.json", "w"), indent=2)
open("bench/results.md", "w").write("\n".join(md) + "\n")
print("bench/results.md bench/results.json")
PYEOF
