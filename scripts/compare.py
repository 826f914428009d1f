#!/usr/bin/env python3
"""Measure a change against the defaults, the way the READMEs' figures were measured.

  scripts/compare.py replay  [--set C.K=V ...] [--base-set C.K=V ...] [--jobs N]
                             [--moving-seeds 7,101-105/106-111] [--build DIR]
  scripts/compare.py flights [--set C.K=V ...] [--base-set C.K=V ...] [--jobs N]
                             [--seeds 141-260] [--oracle] [--scenario FILE] [--build DIR]
                             [--escape] [--truth velocity|box|class|state]

replay: bench_perception_scene (sim, camera, egomotion, perception and the CLEAR MOT
in one process, deterministic) on perception-hover and its held-out copies B and C
(hovering), and on crossing-20 cut to 8 s with the camera flown at 2.5 m/s along x
with the planner's yaw scan (--velocity 2.5,0,0 --yaw-scan 20,1.2), averaged over
each '/'-separated group of seeds. Prints MOTA, MOTP and vel_err, baseline and variant.

flights: planner_sim_loop (sim, bridge, planner and, unless --oracle, camera,
egomotion and perception cores in one process) on crossing-20 in its repeatable form
(planner.t_pl_fixed_s=0.0001, planner.solver.max_time_s=10), one world per seed,
paired per seed: the mean difference, variant - baseline, with its standard error.
Flights are chaotic: the pairing is of worlds, not of outcomes, and one run of the
defaults is one draw (a null change, --set scenario.camera.depth_noise=0.00101, moved
seeds 1001-1120 by -0.242 +- 0.099). Set a variant against a null run on the same
seeds, and confirm on a second set (components/planner/README.md).

--escape (flights) runs planner_sim_loop with --trace (the same flights) and adds its
escape check's split of the collisions (tests/planner/escape.hpp): the crosser never in
the view; no escape within the planner's limits even from the state at first sight;
an escape until after the sight but not a frame past the planner's first report of it
(the oracle reports at sight); an escape still open then.

--truth velocity|box|position|extent|height|width|class|state|height-unknown|height-alone|
unknown (flights) makes the variant the same code with planner_sim_loop's diagnostic --truth-X:
each reported obstacle given the true velocity of the nearest mover (box: and its position
and box; position: its box moved horizontally with its position onto the true centroid;
extent: the true box's horizontal extent about the reported position and the true bottom
and top; height / width: one half of extent; height-unknown: the true bottom and top of
the unknown-class reports only; height-alone: the true bottom and top, the velocity as
estimated; unknown: the true velocity, bottom and top of the unknown-class reports
only; class: and its class; state: velocity, box and class),
which splits the pipeline's collisions over the oracle's into velocity, position and
box, class and detection (components/planner/README.md).

--set applies to the variant only, --base-set to both (COMPONENT.key=value, as
dynavoid-run --set). Without --set only the baseline is run and printed.
--baseline FILE (flights) takes the baseline's lines from a kept base.txt or variant.txt
instead of flying it again (halves the time; the file must come from the same code).
--keep DIR writes every run's output line there; progress goes to stderr. Exit status: 0, 1 when a run failed
(its error is printed), 2 on bad usage.
"""
import argparse
import concurrent.futures
import math
import os
import re
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPEATABLE = ["--set", "planner.t_pl_fixed_s=0.0001", "--set", "planner.solver.max_time_s=10"]
MOVING = ["--set", "scenario.duration_s=8", "--set", "scenario.perception=pipeline",
          "--velocity", "2.5,0,0", "--yaw-scan", "20,1.2"]


def parse_seeds(text):
    """Seeds from '141-143,150'.

    >>> parse_seeds("141-143,150")
    [141, 142, 143, 150]
    >>> parse_seeds("7")
    [7]
    """
    out = []
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        if "-" in part:
            a, b = part.split("-", 1)
            if int(b) < int(a):
                raise ValueError(f"seed range {part}: end before start")
            out.extend(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    if not out:
        raise ValueError(f"no seeds in '{text}'")
    return out


def parse_fields(line):
    """key=value fields of a planner_sim_loop line, numbers as floats.

    >>> parse_fields("scenario=crossing-20 collisions=2 v_mean=2.021")["collisions"]
    2.0
    """
    out = {}
    for tok in line.split():
        if "=" not in tok:
            continue
        k, v = tok.split("=", 1)
        try:
            out[k] = float(v)
        except ValueError:
            out[k] = v
    return out


REPLAY_RE = re.compile(r"MOTA (\S+), MOTP (\S+) m, vel_err (\S+) m/s")


def parse_replay(line):
    """MOTA, MOTP and vel_err of a bench_perception_scene line ('nan' reads as nan).

    >>> parse_replay("hover: frames 9, MOTA 0.927, MOTP 0.083 m, vel_err 0.215 m/s, f_n 0")
    (0.927, 0.083, 0.215)
    """
    m = REPLAY_RE.search(line)
    if not m:
        raise ValueError(f"not a bench_perception_scene line: {line!r}")
    return tuple(float(x) for x in m.groups())


def paired(base, variant):
    """Mean of variant - base over pairs, with its standard error (0 for one pair).

    >>> d, se = paired([1, 2, 0, 1], [1, 1, 0, 0]); (d, round(se, 6))
    (-0.5, 0.288675)
    >>> paired([3], [1])
    (-2.0, 0.0)
    """
    d = [v - b for b, v in zip(base, variant)]
    n = len(d)
    mean = sum(d) / n
    if n < 2:
        return mean, 0.0
    var = sum((x - mean) ** 2 for x in d) / (n - 1)
    return mean, math.sqrt(var / n)


def correlation(xs, ys):
    """Pearson correlation of two equal-length sequences; None when either is constant.

    (The first case by hand: sxy 11.5, sxx 5, syy 26.75, 11.5 / sqrt(133.75).)

    >>> round(correlation([0, 1, 2, 3], [0, 2, 4, 7]), 6)
    0.994377
    >>> correlation([0, 0, 0], [1, 0, 2]) is None
    True
    """
    try:
        return statistics.correlation(xs, ys)
    except statistics.StatisticsError:  # fewer than two points, or no spread
        return None


def mean(xs):
    xs = [x for x in xs if not math.isnan(x)]
    return sum(xs) / len(xs) if xs else float("nan")


def sets_args(sets):
    out = []
    for s in sets:
        if "." not in s.split("=", 1)[0] or "=" not in s:
            raise ValueError(f"--set {s}: expected COMPONENT.key=value")
        out += ["--set", s]
    return out


def run(cmd):
    """The last stdout line of cmd; raises RuntimeError with its stderr when it fails.
    planner_sim_loop exits 1 for a world flown with a collision: that is a result."""
    p = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lines = [l for l in p.stdout.splitlines() if l.strip()]
    flown = p.returncode == 1 and lines and lines[-1].startswith("scenario=")
    if (p.returncode != 0 and not flown) or not lines:
        raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()[-400:]}")
    return lines[-1]


def run_all(jobs, cmds):
    """Every command's last line, in order; progress on stderr (one updating line on a
    terminal, a line each tenth otherwise)."""
    tty = sys.stderr.isatty()
    done, step = 0, max(1, len(cmds) // 10)
    out = [None] * len(cmds)
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as ex:
        futures = {ex.submit(run, c): i for i, c in enumerate(cmds)}
        try:
            for f in concurrent.futures.as_completed(futures):
                out[futures[f]] = f.result()
                done += 1
                if tty:
                    print(f"\rcompare.py: {done}/{len(cmds)} runs", end="", file=sys.stderr, flush=True)
                elif done % step == 0 or done == len(cmds):
                    print(f"compare.py: {done}/{len(cmds)} runs", file=sys.stderr, flush=True)
        except BaseException:
            for f in futures:
                f.cancel()
            raise
        finally:
            if tty:
                print(file=sys.stderr)
    return out


def keep(args, name, lines):
    if not args.keep:
        return
    os.makedirs(args.keep, exist_ok=True)
    with open(os.path.join(args.keep, name), "w") as f:
        f.write("\n".join(lines) + "\n")


def fmt(x, digits=3):
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def cmp_cell(b, v, digits=3):
    return fmt(b, digits) if v is None else f"{fmt(b, digits)} → {fmt(v, digits)}"


def replay(args, variants):
    exe = os.path.join(args.build, "bin", "bench_perception_scene")
    scenes = [("perception-hover", "config/scenarios/perception-hover.yaml"),
              ("held out B", "config/scenarios/perception-hover-b.yaml"),
              ("held out C", "config/scenarios/perception-hover-c.yaml")]
    groups = [parse_seeds(g) for g in args.moving_seeds.split("/")]
    cmds, index = [], []
    for vi, extra in enumerate(variants):
        for name, path in scenes:
            cmds.append([exe, path] + extra)
            index.append((vi, name, None))
        for gi, group in enumerate(groups):
            for s in group:
                cmds.append([exe, "config/scenarios/crossing-20.yaml", "--set",
                             f"scenario.seed={s}"] + MOVING + extra)
                index.append((vi, gi, s))
    lines = run_all(args.jobs, cmds)
    for vi in range(len(variants)):
        keep(args, ["base.txt", "variant.txt"][vi],
             [f"{n} {s or ''} {l}" for (i, n, s), l in zip(index, lines) if i == vi])
    res = {}
    for (vi, key, _), line in zip(index, lines):
        res.setdefault((vi, key), []).append(parse_replay(line))
    two = len(variants) == 2
    print("| replay | MOTA | MOTP (m) | vel_err (m/s) |")
    print("|---|---|---|---|")
    rows = [(name, name) for name, _ in scenes]
    rows += [(gi, "crossing-20 cut to 8 s, moving camera, seeds " + g + ", mean")
             for gi, g in enumerate(args.moving_seeds.split("/"))]
    for key, label in rows:
        b = [mean([r[k] for r in res[(0, key)]]) for k in range(3)]
        v = [mean([r[k] for r in res[(1, key)]]) for k in range(3)] if two else [None] * 3
        print(f"| {label} | " + " | ".join(cmp_cell(b[k], v[k]) for k in range(3)) + " |")


def read_baseline(path, seeds):
    """The lines of the given seeds from a kept base.txt / variant.txt ('seed=N ...').

    Raises ValueError naming the first seed the file lacks."""
    by_seed = {}
    with open(path) as f:
        for line in f:
            head, _, rest = line.strip().partition(" ")
            if head.startswith("seed="):
                by_seed[int(head[5:])] = rest
    missing = [s for s in seeds if s not in by_seed]
    if missing:
        raise ValueError(f"--baseline {path}: no line for seed {missing[0]}")
    return [by_seed[s] for s in seeds]


def flights(args, variants):
    exe = os.path.join(args.build, "bin", "planner_sim_loop")
    seeds = parse_seeds(args.seeds)
    mode = ([] if args.oracle else ["--pipeline"]) + (["--trace"] if args.escape else [])
    kept = [args.kept] if args.kept else []  # the baseline, read from --baseline
    names = ["base.txt", "variant.txt"][len(kept):len(variants)]
    cmds = [[exe, args.scenario] + mode + REPEATABLE + ["--set", f"scenario.seed={s}"] + extra
            for extra in variants[len(kept):] for s in seeds]
    lines = run_all(args.jobs, cmds)
    n = len(seeds)
    ran = [lines[i * n:(i + 1) * n] for i in range(len(names))]
    for name, ls in zip(names, ran):
        keep(args, name, [f"seed={s} {l}" for s, l in zip(seeds, ls)])
    per = kept + ran
    fields = [[parse_fields(l) for l in ls] for ls in per]
    two = len(variants) == 2
    print(f"{n} worlds of {os.path.basename(args.scenario)}, seeds {args.seeds}, "
          f"{'oracle obstacles' if args.oracle else 'full pipeline'}"
          + (f"; {sum(a == b for a, b in zip(per[0], per[1]))} flown alike" if two else ""))
    print("| measure | baseline | variant | paired difference |" if two else "| measure | value |")
    print("|---|---|---|---|" if two else "|---|---|")
    counts = [("worlds without a collision", lambda f: f.get("collisions", 1) == 0),
              ("completed", lambda f: f.get("completed", 0) == 1)]
    for label, test in counts:
        tot = [sum(1 for f in fs if test(f)) for fs in fields]
        print(f"| {label} | {tot[0]} of {n} |" + (f" {tot[1]} of {n} | |" if two else ""))
    measures = [("collisions a world", "collisions", 3), ("min clearance (m), mean", "min_clearance", 3),
                ("unsafe steps a world", "unsafe", 1), ("v_mean (m/s)", "v_mean", 3),
                ("a_mean (m/s²)", "a_mean", 3), ("l_traj (m)", "l_traj", 2)]
    if not args.oracle:
        measures += [("perception vel_err (m/s)", "vel_err", 3),
                     ("detection delay p50 (s)", "detect_delay_p50", 3)]
    if args.escape:
        measures += [("collisions a world: crosser never in view", "escape_never_seen", 3),
                     ("... no escape from first sight", "escape_none", 3),
                     ("... escape lost before the first report", "escape_lost_before_report", 3),
                     ("... escape open at the first report", "escape_open_at_report", 3)]
    for label, key, digits in measures:
        vals = [[float(f.get(key, float("nan"))) for f in fs] for fs in fields]
        b = mean(vals[0])
        if not two:
            print(f"| {label} | {fmt(b, digits)} |")
            continue
        pairs = [(x, y) for x, y in zip(vals[0], vals[1]) if not (math.isnan(x) or math.isnan(y))]
        d, se = paired([p[0] for p in pairs], [p[1] for p in pairs]) if pairs else (float("nan"), 0.0)
        print(f"| {label} | {fmt(b, digits)} | {fmt(mean(vals[1]), digits)} | "
              f"{d:+.{max(digits, 3)}f} ± {se:.{max(digits, 3)}f} |")
    if two:
        # What the pairing buys: with equal spreads the paired s.e. is sqrt(1 - r) of an
        # unpaired one. Flights are chaotic: r near 0 means one run is one draw.
        c = [[float(f.get("collisions", float("nan"))) for f in fs] for fs in fields]
        r = correlation(c[0], c[1])
        print("per-world correlation of collisions, baseline and variant: "
              + (f"r = {r:.2f} (paired s.e. about {math.sqrt(max(0.0, 1 - r)):.2f} of an unpaired one)"
                 if r is not None else "none (no spread)"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["replay", "flights"])
    ap.add_argument("--set", action="append", default=[], dest="sets", metavar="C.K=V",
                    help="an override of the variant (repeatable)")
    ap.add_argument("--base-set", action="append", default=[], dest="base_sets", metavar="C.K=V",
                    help="an override of both (repeatable)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--seeds", default="141-260", help="flights: seeds, e.g. 141-260,501-740")
    ap.add_argument("--scenario", default="config/scenarios/crossing-20.yaml", help="flights: the scenario")
    ap.add_argument("--oracle", action="store_true", help="flights: the sim's oracle obstacles")
    ap.add_argument("--moving-seeds", default="7,101-105/106-111",
                    help="replay: crossing-20 seed groups of the moving camera, '/'-separated")
    ap.add_argument("--escape", action="store_true",
                    help="flights: --trace, and the collisions split by the escape check")
    ap.add_argument("--truth",
                    choices=["velocity", "box", "position", "extent", "height", "width", "class", "state",
                             "height-unknown", "height-alone", "unknown"],
                    help="flights: the variant is the baseline with planner_sim_loop's "
                         "diagnostic --truth-X (reported obstacles given their true velocity, "
                         "+ position and box, or a part of them, + class, or all three)")
    ap.add_argument("--keep", metavar="DIR", help="write every run's output line to DIR")
    ap.add_argument("--baseline", metavar="FILE",
                    help="flights: the baseline's lines from a kept base.txt / variant.txt (same "
                         "seeds, same code and --base-set), instead of flying it again")
    args = ap.parse_args()
    try:
        if args.jobs < 1:
            raise ValueError("--jobs must be at least 1")
        parse_seeds(args.seeds)
        for g in args.moving_seeds.split("/"):
            parse_seeds(g)
        base = sets_args(args.base_sets)
        if args.truth and (args.what != "flights" or args.oracle):
            raise ValueError("--truth needs flights with the pipeline (not --oracle)")
        truth = [f"--truth-{args.truth}"] if args.truth else []
        variant = sets_args(args.sets) + truth
        variants = [base] + ([base + variant] if variant else [])
        if args.baseline and (args.what != "flights" or not variant):
            raise ValueError("--baseline needs flights and a --set or --truth")
        args.kept = read_baseline(args.baseline, parse_seeds(args.seeds)) if args.baseline else None
    except (ValueError, OSError) as e:
        print(f"compare.py: {e}", file=sys.stderr)
        return 2
    exe = "bench_perception_scene" if args.what == "replay" else "planner_sim_loop"
    if not os.access(os.path.join(args.build, "bin", exe), os.X_OK):
        print(f"compare.py: {args.build}/bin/{exe} not built (scripts/build.sh)", file=sys.stderr)
        return 2
    try:
        (replay if args.what == "replay" else flights)(args, variants)
    except RuntimeError as e:
        print(f"compare.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
