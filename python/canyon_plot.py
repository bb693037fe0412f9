#!/usr/bin/python3
"""Plots a Canyon run: PNG files next to its logs.

Usage: canyon_plot.py OUT_DIR [--vehicle NAME ...]

Single-vehicle layout (logs directly in OUT_DIR). Reads every *.csv log in OUT_DIR (columns
are registry variable paths, `time` first) and writes, per vehicle found in the columns (a
`<name>.truth.position_enu_m.x` column, any name):
  <log>_<vehicle>_track.png     plan view (east/north) and altitude versus time
  <log>_<vehicle>_attitude.png  roll, pitch, yaw and body rates
  <log>_<vehicle>_rotors.png    rotor speeds, motor currents, motor commands
  <log>_<vehicle>_battery.png   battery voltage, current, state of charge
and, for every flight control system in a log (`<fcs>.status.*` columns):
  <log>_<fcs>_loops.png         commanded versus actual for each loop
  <log>_<fcs>_modes.png         mode timeline of the four channels (and FMS state)
and, for every state estimator (`<nav>.error.*` columns):
  <log>_<nav>_errors.png        position, velocity, attitude error with +-3 sigma bounds
Each vehicle is plotted once, from the log with most of its columns. `--vehicle NAME` plots
only the named vehicles.

Fleet layout (OUT_DIR/fleet_tracks.csv present: `time_s,vehicle,x_m,y_m,z_m,speed_mps`, one
row per vehicle per sample; per-vehicle logs in OUT_DIR/<vehicle>/*.csv):
  fleet_tracks.png              plan view of every track over the city's buildings, with the
                                separation events of summary.json marked
  fleet_altitude.png            altitude of every vehicle versus time
and the single-vehicle plots above from OUT_DIR/NAME/*.csv, written into OUT_DIR/NAME/,
for the vehicles named with `--vehicle NAME` (repeatable), or for the one vehicle with logs
when there is only one (the default scenario's uav1).

Separation events are read from summary.json `separation.events` (or
`fleet.separation_events`): a list of {"kind": "lowc"|"nmac", "vehicles": [a, b] (names, or
"vehicle_a"/"vehicle_b"), "start_s": t, "position_enu_m": [x, y, z] (optional: else the
midpoint of the two tracks at start_s)}. Entries that cannot be placed are skipped.

Exit status: 0 plots written, 2 bad input (missing directory or file, malformed log,
unknown vehicle). Uses Debian's python3-matplotlib and python3-numpy (no PyPI).
"""
import argparse
import bisect
import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402


class PlotInputError(Exception):
    """Bad input (missing or malformed file, unknown vehicle): exit status 2."""


def read_csv(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if not header:
            raise PlotInputError(f"{path}: empty log (no header)")
        cols = {h: [] for h in header}
        for line, row in enumerate(reader, start=2):
            try:
                for h, v in zip(header, row):
                    cols[h].append(float(v))
            except ValueError as e:
                raise PlotInputError(f"{path}:{line}: {e}") from None
    return header, cols


def vehicles(header):
    out = []
    for h in header:
        m = re.match(r"^(.*)\.truth\.position_enu_m\.x$", h)
        if m:
            out.append(m.group(1))
    return out


def matching(header, pattern):
    rx = re.compile(pattern)
    return [h for h in header if rx.match(h)]


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"canyon_plot: wrote {path}")


def read_footprints(out_dir):
    """Building outlines in local ENU from world_footprints.json (written by a run with a
    `world:` section), or [] when the run had no world."""
    path = os.path.join(out_dir, "world_footprints.json")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return json.load(f).get("buildings", [])


def draw_footprints(ax, footprints, xs, ys, margin_m=60.0):
    """Grey outlines of the buildings near the track (within margin_m of its extent)."""
    if not footprints or not xs:
        return
    x0, x1 = min(xs) - margin_m, max(xs) + margin_m
    y0, y1 = min(ys) - margin_m, max(ys) + margin_m
    for b in footprints:
        for ring in b["outlines"]:
            bx = [q[0] for q in ring]
            by = [q[1] for q in ring]
            if max(bx) < x0 or min(bx) > x1 or max(by) < y0 or min(by) > y1:
                continue
            ax.fill(bx, by, facecolor="0.85", edgecolor="0.55", linewidth=0.5, zorder=0)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)


def plot_vehicle(out_dir, log, header, c, v, footprints=None):
    t = c["time"]
    base = os.path.join(out_dir, f"{log}_{v}")
    p = f"{v}.truth.position_enu_m."
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    if footprints is None:
        footprints = read_footprints(out_dir)
    draw_footprints(ax[0], footprints, c[p + "x"], c[p + "y"])
    ax[0].plot(c[p + "x"], c[p + "y"])
    ax[0].plot(c[p + "x"][0], c[p + "y"][0], "go", label="start")
    ax[0].plot(c[p + "x"][-1], c[p + "y"][-1], "rs", label="end")
    ax[0].set_xlabel("east [m]")
    ax[0].set_ylabel("north [m]")
    ax[0].set_title(f"{v}: plan view")
    ax[0].set_aspect("equal", adjustable="datalim")
    ax[0].grid(True)
    ax[0].legend(fontsize=8)
    ax[1].plot(t, c[p + "z"])
    ax[1].set_xlabel("time [s]")
    ax[1].set_ylabel("up [m]")
    ax[1].set_title("altitude above origin")
    ax[1].grid(True)
    save(fig, base + "_track.png")

    fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for name in ("roll", "pitch", "yaw"):
        key = f"{v}.truth.{name}_rad"
        if key in c:
            ax[0].plot(t, [math.degrees(a) for a in c[key]], label=name)
    ax[0].set_ylabel("Euler angle [deg]")
    ax[0].legend()
    ax[0].grid(True)
    for axis in ("x", "y", "z"):
        key = f"{v}.truth.body_rate_flu_radps.{axis}"
        if key in c:
            ax[1].plot(t, [math.degrees(a) for a in c[key]], label=f"w_{axis} (FLU)")
    ax[1].set_ylabel("body rate [deg/s]")
    ax[1].set_xlabel("time [s]")
    ax[1].legend()
    ax[1].grid(True)
    save(fig, base + "_attitude.png")

    speeds = matching(header, rf"^{re.escape(v)}\.rotor\d+\.speed_radps$")
    currents = matching(header, rf"^{re.escape(v)}\.rotor\d+\.current_A$")
    commands = matching(header, rf"^{re.escape(v)}\.rotor\d+\.throttle$")
    if speeds or currents or commands:
        fig, ax = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
        for k in speeds:
            ax[0].plot(t, c[k], label=k.split(".")[1])
        ax[0].set_ylabel("rotor speed [rad/s]")
        for k in currents:
            ax[1].plot(t, c[k])
        ax[1].set_ylabel("motor current [A]")
        for k in commands:
            ax[2].plot(t, c[k])
        ax[2].set_ylabel("throttle command [0..1]")
        ax[2].set_xlabel("time [s]")
        for a in ax:
            a.grid(True)
        if speeds:
            ax[0].legend(ncol=4, fontsize=8)
        save(fig, base + "_rotors.png")

    vkey, ikey, skey = (f"{v}.truth.battery_voltage_V", f"{v}.truth.battery_current_A",
                        f"{v}.truth.battery_soc")
    if vkey in c:
        fig, ax = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
        ax[0].plot(t, c[vkey])
        ax[0].set_ylabel("bus voltage [V]")
        if ikey in c:
            ax[1].plot(t, c[ikey])
        ax[1].set_ylabel("battery current [A]")
        if skey in c:
            ax[2].plot(t, [100 * s for s in c[skey]])
        ax[2].set_ylabel("state of charge [%]")
        ax[2].set_xlabel("time [s]")
        for a in ax:
            a.grid(True)
        save(fig, base + "_battery.png")


def unwrap_deg(values):
    """Removes 360 deg jumps so a heading near north plots as one line."""
    out = []
    for v in values:
        if out:
            while v - out[-1] > 180.0:
                v -= 360.0
            while v - out[-1] < -180.0:
                v += 360.0
        out.append(v)
    return out


def fcs_names(header):
    # Any module path, with or without a vehicle prefix (`fcs`, `uav1.fcs`).
    return sorted({m.group(1) for h in header for m in [re.match(r"^(.*)\.status\.lat_mode$", h)] if m})


def plot_fcs(out_dir, log, header, c, f):
    t = c["time"]
    base = os.path.join(out_dir, f"{log}_{f.split('.')[-1]}")  # uav1.fcs -> fcs (in uav1/)
    s = f"{f}.status."
    pairs = [("roll", "roll_cmd_rad", None, True), ("pitch", "pitch_cmd_rad", None, True),
             ("heading", "heading_cmd_rad", None, True), ("altitude [m]", "altitude_cmd_m", "altitude_m", False),
             ("forward speed [m/s]", "forward_speed_cmd_mps", "forward_speed_mps", False),
             ("lateral speed [m/s]", "lateral_speed_cmd_mps", "lateral_speed_mps", False)]
    vehicle = next((v for v in vehicles(header)), None)
    fig, ax = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
    for a, (label, cmd, actual, angle) in zip(ax.flat, pairs):
        if s + cmd not in c:
            continue
        scale = (lambda x: math.degrees(x)) if angle else (lambda x: x)
        wrap = unwrap_deg if label == "heading" else (lambda v: v)
        a.plot(t, wrap([scale(x) for x in c[s + cmd]]), "--", label="commanded")
        act_key = s + actual if actual else (f"{vehicle}.truth.{label}_rad" if vehicle else None)
        if label == "heading" and vehicle:
            act_key = f"{vehicle}.truth.heading_rad"
        if act_key and act_key in c:
            a.plot(t, wrap([scale(x) for x in c[act_key]]), label="actual")
        a.set_ylabel(label + (" [deg]" if angle else ""))
        a.grid(True)
        a.legend(fontsize=8)
    for a in ax[-1]:
        a.set_xlabel("time [s]")
    fig.suptitle(f"{f}: commanded vs actual")
    save(fig, base + "_loops.png")

    fig, ax = plt.subplots(figsize=(11, 4))
    offsets = {"lat_mode": 0.0, "lon_mode": 0.15, "hdg_mode": 0.3, "thr_mode": 0.45}
    for k, off in offsets.items():
        if s + k in c:
            ax.step(t, [x + off for x in c[s + k]], where="post", label=k)
    fms_state = next((h for h in header if h.endswith(".status.state")), None)
    if fms_state:
        ax.step(t, c[fms_state], where="post", label=fms_state.replace(".status.state", " state"))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("mode index (offset per channel)")
    ax.set_title(f"{f}: mode timeline (indices: docs/fcs.md)")
    ax.grid(True)
    ax.legend(fontsize=8)
    save(fig, base + "_modes.png")


def estimator_names(header):
    """Estimator modules in a log: those with <nav>.error.position_enu_m.x columns."""
    return sorted({m.group(1) for h in header for m in [re.match(r"^(.*)\.error\.position_enu_m\.x$", h)] if m})


def plot_estimator(out_dir, log, header, c, n):
    """Estimation error with the filter's own 1-sigma bounds, and truth vs estimate."""
    t = c["time"]
    base = os.path.join(out_dir, f"{log}_{n.split('.')[-1]}")  # uav1.nav -> nav (in uav1/)
    fig, ax = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    for row, (quantity, unit, sigma) in enumerate(
        (("position_enu_m", "m", "position_sigma_m"), ("velocity_enu_mps", "m/s", "velocity_sigma_mps"))
    ):
        for axis, colour in zip("xyz", ("C0", "C1", "C2")):
            key = f"{n}.error.{quantity}.{axis}"
            if key not in c:
                continue
            ax[row].plot(t, c[key], colour, label=f"error {axis}")
            skey = f"{n}.estimate.{sigma}.{axis}"
            if skey in c:
                ax[row].plot(t, [3 * v for v in c[skey]], colour, linestyle=":", linewidth=0.8)
                ax[row].plot(t, [-3 * v for v in c[skey]], colour, linestyle=":", linewidth=0.8)
        ax[row].set_ylabel(f"{quantity.split('_')[0]} error [{unit}]")
        ax[row].legend(fontsize=8, loc="upper right")
        ax[row].grid(True)
    ax[0].set_title(f"{n}: estimate minus truth (dotted: +-3 sigma of the filter)")
    for axis in "xyz":
        key = f"{n}.error.attitude_enu_rad.{axis}"
        if key in c:
            ax[2].plot(t, [math.degrees(a) for a in c[key]], label=f"attitude error {axis} (ENU)")
    ax[2].set_ylabel("attitude error [deg]")
    ax[2].set_xlabel("time [s]")
    ax[2].legend(fontsize=8, loc="upper right")
    ax[2].grid(True)
    save(fig, base + "_errors.png")


def plot_run_dir(out_dir, only=None, footprints=None, skip=()):
    """The single-vehicle plots of every *.csv log in out_dir (except `skip`); `only`
    restricts the vehicles to those names. Returns the number of plot sets written."""
    logs = sorted(f for f in os.listdir(out_dir) if f.endswith(".csv") and f not in skip)
    if not logs:
        return 0
    made = 0
    data = {log: read_csv(os.path.join(out_dir, log)) for log in logs}
    best = {}  # vehicle -> log with the most of its columns
    for log, (header, c) in data.items():
        if "time" not in c:
            raise PlotInputError(f"{os.path.join(out_dir, log)}: no 'time' column")
        for v in vehicles(header):
            if only is not None and v not in only:
                continue
            # The vehicle's own plant columns (truth, rotors), not its modules' (`uav1.fcs.*`).
            n = sum(1 for h in header if h.startswith(v + ".truth.") or h.startswith(v + ".rotor"))
            if v not in best or n > best[v][1]:
                best[v] = (log, n)
    if only is not None:
        missing = sorted(set(only) - set(best))
        if missing:
            found = sorted({v for header, _ in data.values() for v in vehicles(header)})
            raise PlotInputError(f"{out_dir}: no columns for vehicle(s) {', '.join(missing)} "
                                 f"(vehicles in the logs: {', '.join(found) or 'none'})")
    for v, (log, _) in best.items():
        header, c = data[log]
        plot_vehicle(out_dir, os.path.splitext(log)[0], header, c, v, footprints)
        made += 1
    for log, (header, c) in data.items():
        for f in fcs_names(header):
            plot_fcs(out_dir, os.path.splitext(log)[0], header, c, f)
            made += 1
        for n in estimator_names(header):
            plot_estimator(out_dir, os.path.splitext(log)[0], header, c, n)
            made += 1
    return made


FLEET_TRACKS = "fleet_tracks.csv"
# Vehicles with logs plotted without --vehicle (more: only those named): a run of one
# vehicle (the default scenario's uav1) is plotted whole.
MAX_VEHICLES_BY_DEFAULT = 1
FLEET_COLUMNS = ["time_s", "vehicle", "x_m", "y_m", "z_m", "speed_mps"]


def read_fleet_tracks(path):
    """{vehicle: {"t": [...], "x": [...], "y": [...], "z": [...]}} from the long-format
    fleet_tracks.csv, vehicles in order of first appearance, samples sorted by time."""
    tracks = {}
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None or [h.strip() for h in header[:len(FLEET_COLUMNS)]] != FLEET_COLUMNS:
            raise PlotInputError(f"{path}: expected header {','.join(FLEET_COLUMNS)}, got "
                                 f"{','.join(header) if header else 'an empty file'}")
        for line, row in enumerate(reader, start=2):
            if not row:
                continue
            try:
                t, v, x, y, z = float(row[0]), row[1], float(row[2]), float(row[3]), float(row[4])
            except (ValueError, IndexError):
                raise PlotInputError(f"{path}:{line}: malformed row {row}") from None
            tr = tracks.get(v)
            if tr is None:
                tr = tracks[v] = {"t": [], "x": [], "y": [], "z": []}
            tr["t"].append(t)
            tr["x"].append(x)
            tr["y"].append(y)
            tr["z"].append(z)
    for tr in tracks.values():
        if any(b < a for a, b in zip(tr["t"], tr["t"][1:])):
            order = sorted(range(len(tr["t"])), key=tr["t"].__getitem__)
            for k in ("t", "x", "y", "z"):
                tr[k] = [tr[k][i] for i in order]
    return tracks


def position_at(track, t):
    """Track position (x, y) at time t, linear between samples, clamped at the ends."""
    ts = track["t"]
    k = bisect.bisect_left(ts, t)
    if k <= 0:
        return track["x"][0], track["y"][0]
    if k >= len(ts):
        return track["x"][-1], track["y"][-1]
    a = (t - ts[k - 1]) / (ts[k] - ts[k - 1]) if ts[k] > ts[k - 1] else 0.0
    return (track["x"][k - 1] + a * (track["x"][k] - track["x"][k - 1]),
            track["y"][k - 1] + a * (track["y"][k] - track["y"][k - 1]))


def separation_events(out_dir, tracks):
    """[(kind, x, y)] of the separation events listed in summary.json, where placeable."""
    path = os.path.join(out_dir, "summary.json")
    if not os.path.exists(path):
        return []
    try:
        with open(path) as f:
            summary = json.load(f)
    except json.JSONDecodeError as e:
        print(f"canyon_plot: warning: {path}: {e}; events not drawn", file=sys.stderr)
        return []
    if not isinstance(summary, dict):
        return []
    # summary.json "separation": {"events": [...]} (sim/fleet_monitor.cpp); older layouts
    # kept them under "fleet".
    holder = summary.get("separation") if isinstance(summary.get("separation"), dict) else summary.get("fleet")
    if not isinstance(holder, dict):
        return []
    events = holder.get("events", holder.get("separation_events", []))
    out = []
    for e in events if isinstance(events, list) else []:
        if not isinstance(e, dict):
            continue
        kind = str(e.get("kind", "lowc")).lower()
        pos = e.get("position_enu_m")
        if isinstance(pos, (list, tuple)) and len(pos) >= 2:
            out.append((kind, float(pos[0]), float(pos[1])))
            continue
        names = e.get("vehicles") or [e.get("vehicle_a"), e.get("vehicle_b")]
        t = e.get("start_s")
        placed = [position_at(tracks[n], float(t)) for n in names if n in tracks] if t is not None else []
        if placed:
            out.append((kind, sum(p[0] for p in placed) / len(placed), sum(p[1] for p in placed) / len(placed)))
    return out


def plot_fleet(out_dir, tracks, footprints):
    """fleet_tracks.png (plan view) and fleet_altitude.png; returns the number written."""
    names = list(tracks)
    many = len(names) > 20
    colours = [("C0" if many else f"C{k % 10}") for k in range(len(names))]
    width = 0.3 if len(names) > 200 else (0.6 if many else 1.2)
    alpha = 0.35 if many else 0.9
    xs = [x for tr in tracks.values() for x in tr["x"]]
    ys = [y for tr in tracks.values() for y in tr["y"]]

    fig, ax = plt.subplots(figsize=(10, 10))
    draw_footprints(ax, footprints, xs, ys)
    plan = [list(zip(tr["x"], tr["y"])) for tr in tracks.values()]
    ax.add_collection(LineCollection(plan, colors=colours, linewidths=width, alpha=alpha, zorder=2))
    ax.scatter([tr["x"][0] for tr in tracks.values()], [tr["y"][0] for tr in tracks.values()], s=4,
               c="green", zorder=3, label="start")
    events = separation_events(out_dir, tracks)
    for kind, marker, colour, label in (("lowc", "o", "orange", "loss of well clear"),
                                        ("nmac", "x", "red", "NMAC")):
        pts = [(x, y) for k, x, y in events if k == kind]
        if pts:
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], marker=marker, s=30, c=colour, zorder=4,
                       label=f"{label} ({len(pts)})")
    if not footprints:
        ax.autoscale_view()
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_title(f"fleet: {len(names)} vehicles, plan view")
    ax.grid(True, linewidth=0.3)
    if not many:
        for name, tr, colour in zip(names, tracks.values(), colours):
            ax.annotate(name, (tr["x"][-1], tr["y"][-1]), fontsize=7, color=colour)
    ax.legend(fontsize=8, loc="upper right")
    save(fig, os.path.join(out_dir, "fleet_tracks.png"))

    fig, ax = plt.subplots(figsize=(11, 4.5))
    ax.add_collection(LineCollection([list(zip(tr["t"], tr["z"])) for tr in tracks.values()], colors=colours,
                                     linewidths=width, alpha=alpha))
    ax.autoscale_view()
    ax.set_xlabel("time [s]")
    ax.set_ylabel("up [m]")
    ax.set_title(f"fleet: altitude above origin, {len(names)} vehicles")
    ax.grid(True)
    save(fig, os.path.join(out_dir, "fleet_altitude.png"))
    return 2


def vehicle_dirs(out_dir):
    return sorted(d for d in os.listdir(out_dir)
                  if os.path.isdir(os.path.join(out_dir, d))
                  and any(f.endswith(".csv") for f in os.listdir(os.path.join(out_dir, d))))


def run(out_dir, selected):
    if not os.path.isdir(out_dir):
        raise PlotInputError(f"{out_dir}: not a run output directory")
    fleet_path = os.path.join(out_dir, FLEET_TRACKS)
    if not os.path.exists(fleet_path):
        # Single-vehicle layout: logs directly in out_dir.
        if not any(f.endswith(".csv") for f in os.listdir(out_dir)):
            raise PlotInputError(f"no completed *.csv logs in {out_dir}")
        if plot_run_dir(out_dir, only=set(selected) if selected else None) == 0:
            raise PlotInputError(f"no vehicle columns (<name>.truth.position_enu_m.x) in the logs of {out_dir}")
        return
    tracks = read_fleet_tracks(fleet_path)
    if not tracks:
        raise PlotInputError(f"{fleet_path}: no samples")
    footprints = read_footprints(out_dir)
    plot_fleet(out_dir, tracks, footprints)
    # Logs other than the tracks directly in out_dir (fleet-level logs) keep their plots.
    plot_run_dir(out_dir, footprints=footprints, skip=(FLEET_TRACKS,))
    # A run with one logging vehicle (the default scenario) plots it without being asked;
    # a fleet only the vehicles named.
    if not selected and len(vehicle_dirs(out_dir)) <= MAX_VEHICLES_BY_DEFAULT:
        selected = vehicle_dirs(out_dir)
    for name in selected:
        vdir = os.path.join(out_dir, name)
        if not os.path.isdir(vdir):
            logged = vehicle_dirs(out_dir)
            raise PlotInputError(f"{vdir}: no logs for vehicle '{name}' (vehicles with logs: "
                                 f"{', '.join(logged) or 'none'}; in the tracks: {len(tracks)} vehicles)")
        if plot_run_dir(vdir, footprints=footprints) == 0:
            raise PlotInputError(f"{vdir}: no vehicle columns (<name>.truth.position_enu_m.x) in its logs")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="canyon_plot.py", description=__doc__.split("\n")[1],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out_dir", help="output directory of a run")
    parser.add_argument("--vehicle", action="append", default=[], metavar="NAME",
                        help="plot this vehicle's logs (fleet: OUT_DIR/NAME/*.csv); repeatable")
    args = parser.parse_args(argv)
    try:
        run(args.out_dir, args.vehicle)
    except PlotInputError as e:
        print(f"canyon_plot: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
