#!/usr/bin/env python3
"""Plots a cfswarm CSV log.

One vehicle: position and attitude against time, with the set-point, like Fig. 13 of the CrazyS
paper (plus the estimate when an estimator ran, and the rotor speeds).
Several vehicles: a top view of every track and z against time for all of them.

Usage: plot_log.py LOG.csv -o OUT.png [--title TEXT]
Needs Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_log(path):
    tracks = {}
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if reader.fieldnames is None or "id" not in reader.fieldnames:
            raise SystemExit(f"{path}: not a cfswarm log (no 'id' column)")
        for row in reader:
            track = tracks.setdefault(row["id"], {})
            for key, value in row.items():
                if key in ("id", "status"):
                    continue
                track.setdefault(key, []).append(float(value) if value != "" else math.nan)
    if not tracks:
        raise SystemExit(f"{path}: the log has no rows")
    return tracks


def plot_single(vid, track, out, title):
    t = track["t"]
    has_est = "roll_est" in track
    fig, axes = plt.subplots(3, 3, figsize=(14, 9), sharex=True)
    for row, (key, ref) in enumerate((("x", "x_ref"), ("y", "y_ref"), ("z", "z_ref"))):
        ax = axes[row][0]
        ax.plot(t, track[key], label=key)
        ax.plot(t, track[ref], "--", label="set-point")
        ax.set_ylabel(f"{key} [m]")
        ax.grid(True)
        ax.legend(loc="best", fontsize=8)
    for row, key in enumerate(("roll", "pitch", "yaw")):
        ax = axes[row][1]
        ax.plot(t, [math.degrees(v) for v in track[key]], label=f"{key} (true)")
        if has_est:
            ax.plot(t, [math.degrees(v) for v in track[key + "_est"]], label=f"{key} (estimate)", alpha=0.8)
        if key == "yaw":
            ax.plot(t, [math.degrees(v) for v in track["yaw_ref"]], "--", label="set-point")
        ax.set_ylabel(f"{key} [deg]")
        ax.grid(True)
        ax.legend(loc="best", fontsize=8)
    ax = axes[0][2]
    for k in range(4):
        ax.plot(t, track[f"w{k}"], label=f"rotor {k}")
    ax.set_ylabel("rotor speed [rad/s]")
    ax.grid(True)
    ax.legend(loc="best", fontsize=8)
    ax = axes[1][2]
    for key in ("vx", "vy", "vz"):
        ax.plot(t, track[key], label=key)
    ax.set_ylabel("velocity [m/s]")
    ax.grid(True)
    ax.legend(loc="best", fontsize=8)
    ax = axes[2][2]
    for key in ("p", "q", "r"):
        ax.plot(t, track[key], label=key)
    ax.set_ylabel("body rate [rad/s]")
    ax.grid(True)
    ax.legend(loc="best", fontsize=8)
    for ax in axes[2]:
        ax.set_xlabel("t [s]")
    fig.suptitle(title or f"cfswarm: {vid}")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def plot_swarm(tracks, out, title):
    fig, (top, side) = plt.subplots(1, 2, figsize=(15, 7), gridspec_kw={"width_ratios": [1, 1.3]})
    cmap = plt.get_cmap("viridis", max(len(tracks), 2))
    for i, (vid, track) in enumerate(tracks.items()):
        color = cmap(i)
        top.plot(track["x"], track["y"], color=color, linewidth=0.8)
        top.plot(track["x"][0], track["y"][0], "o", color=color, markersize=3)
        side.plot(track["t"], track["z"], color=color, linewidth=0.8)
    top.set_aspect("equal", adjustable="datalim")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title("top view (dots: spawn points)")
    top.grid(True)
    side.set_xlabel("t [s]")
    side.set_ylabel("z [m]")
    side.set_title("altitude of every vehicle")
    side.grid(True)
    fig.suptitle(title or f"cfswarm: {len(tracks)} vehicles")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("log")
    parser.add_argument("-o", "--output", required=True)
    parser.add_argument("--title", default="")
    args = parser.parse_args()
    try:
        tracks = read_log(args.log)
    except OSError as e:
        raise SystemExit(f"{args.log}: {e.strerror}")
    if len(tracks) == 1:
        vid, track = next(iter(tracks.items()))
        plot_single(vid, track, args.output, args.title)
    else:
        plot_swarm(tracks, args.output, args.title)
    return 0


if __name__ == "__main__":
    sys.exit(main())
