#!/usr/bin/env python3
"""Pictures for a dynavoid-run report folder (Debian's python3-matplotlib).

usage: plot_report.py RUN_DIR

Reads the CSV series the evaluator writes (vehicle_path.csv, obstacles_true.csv,
perception_error.csv, collisions.csv, report.json) and writes top_view.png, speed_accel.png and,
for pipeline runs, perception_error.png; then appends the pictures to report.md.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def col(rows, key):
    out = []
    for r in rows:
        try:
            out.append(float(r[key]))
        except (KeyError, ValueError):
            out.append(float("nan"))
    return out


def main(run_dir):
    path = read_csv(os.path.join(run_dir, "vehicle_path.csv"))
    obst = read_csv(os.path.join(run_dir, "obstacles_true.csv"))
    perr = read_csv(os.path.join(run_dir, "perception_error.csv"))
    hits = read_csv(os.path.join(run_dir, "collisions.csv"))
    report = {}
    rp = os.path.join(run_dir, "report.json")
    if os.path.exists(rp):
        with open(rp) as f:
            report = json.load(f)
    pictures = []

    fig, ax = plt.subplots(figsize=(10, 5))
    by_id = {}
    for r in obst:
        by_id.setdefault(r["id"], []).append(r)
    for oid, rows in by_id.items():
        dyn = rows[0].get("dynamic") in ("1", "true", "True")
        ax.plot(col(rows, "x"), col(rows, "y"), "-" if dyn else "s",
                color="tab:red" if dyn else "tab:gray", lw=0.8, ms=4, alpha=0.5)
    if path:
        ax.plot(col(path, "x"), col(path, "y"), color="tab:blue", lw=1.5, label="vehicle")
    if hits:
        ground = [h for h in hits if h.get("nearest_id") == "0"]
        other = [h for h in hits if h.get("nearest_id") != "0"]
        if other:
            ax.plot(col(other, "x"), col(other, "y"), "x", color="black", ms=8, mew=2,
                    label="collision")
        if ground:
            ax.plot(col(ground, "x"), col(ground, "y"), "v", color="black", ms=7,
                    label="ground strike")
        ax.legend(loc="upper right", fontsize=8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m, E)")
    ax.set_ylabel("y (m, E)")
    ax.set_title("%s: top view (blue: vehicle, red: moving obstacles, grey: static, "
                 "x: collision); collisions %s" % (report.get("scenario", ""), report.get("collisions", "?")),
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "top_view.png"), dpi=110)
    plt.close(fig)
    pictures.append(("Top view", "top_view.png"))

    if path:
        t = col(path, "t")
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 5), sharex=True)
        a1.plot(t, col(path, "speed"), lw=0.8)
        a1.set_ylabel("speed (m/s)")
        a2.plot(t, col(path, "acc"), lw=0.8, color="tab:orange")
        a2.set_ylabel("|a| (m/s²)")
        a2.set_xlabel("sim time (s)")
        fig.tight_layout()
        fig.savefig(os.path.join(run_dir, "speed_accel.png"), dpi=110)
        plt.close(fig)
        pictures.append(("Speed and acceleration", "speed_accel.png"))

    if perr:
        t = col(perr, "t")
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 5), sharex=True)
        a1.plot(t, col(perr, "mean_dist_m"), ".", ms=2, label="position error (m)")
        a1.plot(t, col(perr, "mean_vel_err_mps"), ".", ms=2, label="velocity error (m/s)")
        a1.legend(fontsize=8)
        a2.plot(t, col(perr, "targets"), lw=0.8, label="targets")
        a2.plot(t, col(perr, "fn"), lw=0.8, label="FN")
        a2.plot(t, col(perr, "fp"), lw=0.8, label="FP")
        a2.legend(fontsize=8)
        a2.set_xlabel("sim time (s)")
        fig.tight_layout()
        fig.savefig(os.path.join(run_dir, "perception_error.png"), dpi=110)
        plt.close(fig)
        pictures.append(("Perception error", "perception_error.png"))

    md = os.path.join(run_dir, "report.md")
    if os.path.exists(md):
        with open(md, "a") as f:
            f.write("\n## Pictures\n\n")
            for title, name in pictures:
                f.write("![%s](%s)\n\n" % (title, name))
    for _, name in pictures:
        print(os.path.join(run_dir, name))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_report.py RUN_DIR")
    main(sys.argv[1])
