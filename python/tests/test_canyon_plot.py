"""Tests of python/canyon_plot.py on synthetic run directories (Debian's python3-pytest):
a 3-vehicle fleet in the fleet layout, an old single-run layout, and bad input.

    python3 -m pytest -q python/tests
"""
import csv
import json
import math
import os
import subprocess
import sys

import pytest

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "canyon_plot.py")


def plot(out_dir, *args):
    return subprocess.run([sys.executable, SCRIPT, str(out_dir), *args], capture_output=True, text=True,
                          timeout=300)


def write_flight_csv(path, vehicle, n=30, phase=0.0):
    """A log with the columns of today's flight.csv for one vehicle named `vehicle`."""
    cols = ["time"]
    for q in ("position_enu_m", "velocity_enu_mps", "body_rate_flu_radps"):
        cols += [f"{vehicle}.truth.{q}.{a}" for a in "xyz"]
    cols += [f"{vehicle}.truth.{a}_rad" for a in ("roll", "pitch", "yaw", "heading")]
    cols += [f"{vehicle}.truth.battery_voltage_V", f"{vehicle}.truth.battery_current_A",
             f"{vehicle}.truth.battery_soc"]
    cols += [f"{vehicle}.rotor{k}.speed_radps" for k in range(1, 5)]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for k in range(n):
            t = 0.1 * k
            row = [t, 30 * math.cos(t + phase), 30 * math.sin(t + phase), 10 + t]
            row += [0.0] * 6 + [0.01, 0.02, t, t] + [25.0 - 0.1 * t, 20.0, 1.0 - 0.01 * t] + [500.0] * 4
            w.writerow(row)


def write_footprints(out_dir):
    ring = [[-10, -10], [10, -10], [10, 10], [-10, 10], [-10, -10]]
    with open(os.path.join(out_dir, "world_footprints.json"), "w") as f:
        json.dump({"buildings": [{"outlines": [ring]}]}, f)


@pytest.fixture
def fleet_run(tmp_path):
    """uav1, uav2, uav17 in fleet_tracks.csv; per-vehicle logs for uav2 and uav17 only."""
    out = tmp_path / "fleet"
    out.mkdir()
    names = ["uav1", "uav2", "uav17"]
    with open(out / "fleet_tracks.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "vehicle", "x_m", "y_m", "z_m", "speed_mps"])
        for t in range(60):
            for k, name in enumerate(names):
                w.writerow([float(t), name, -300 + 10 * t, 40.0 * k - 40, 30 + k, 10.0])
    for name, phase in (("uav2", 0.5), ("uav17", 1.0)):
        (out / name).mkdir()
        write_flight_csv(out / name / "flight.csv", name, phase=phase)
    write_footprints(out)
    with open(out / "summary.json", "w") as f:
        json.dump({"status": "completed",
                   "vehicles": {n: {"status": "completed"} for n in names},
                   "fleet": {"vehicles": 3,
                             "separation_events": [
                                 {"kind": "lowc", "vehicles": ["uav1", "uav2"], "start_s": 12.5},
                                 {"kind": "nmac", "vehicle_a": "uav2", "vehicle_b": "uav17", "start_s": 20.0,
                                  "position_enu_m": [-100.0, 20.0, 31.0]}]}}, f)
    return out


def pngs(d):
    return sorted(f for f in os.listdir(d) if f.endswith(".png"))


def test_fleet_layout_draws_combined_plan_view_only(fleet_run):
    r = plot(fleet_run)
    assert r.returncode == 0, r.stderr
    assert pngs(fleet_run) == ["fleet_altitude.png", "fleet_tracks.png"]
    assert os.path.getsize(fleet_run / "fleet_tracks.png") > 10000
    # No per-vehicle plots unless asked for.
    assert pngs(fleet_run / "uav2") == [] and pngs(fleet_run / "uav17") == []


def test_fleet_vehicle_option_plots_that_vehicle_into_its_directory(fleet_run):
    r = plot(fleet_run, "--vehicle", "uav17")
    assert r.returncode == 0, r.stderr
    made = pngs(fleet_run / "uav17")
    assert "flight_uav17_track.png" in made
    assert "flight_uav17_attitude.png" in made
    assert "flight_uav17_battery.png" in made
    assert "flight_uav17_rotors.png" in made
    assert pngs(fleet_run / "uav2") == []
    r = plot(fleet_run, "--vehicle", "uav2", "--vehicle", "uav17")
    assert r.returncode == 0, r.stderr
    assert "flight_uav2_track.png" in pngs(fleet_run / "uav2")


def test_fleet_vehicle_without_logs_is_a_clear_error(fleet_run):
    r = plot(fleet_run, "--vehicle", "uav1")  # in the tracks, but it did not log
    assert r.returncode == 2
    assert "no logs for vehicle 'uav1'" in r.stderr
    assert "uav17, uav2" in r.stderr  # the vehicles that did log


def test_thousands_of_tracks(tmp_path):
    out = tmp_path / "big"
    out.mkdir()
    with open(out / "fleet_tracks.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "vehicle", "x_m", "y_m", "z_m", "speed_mps"])
        for t in range(0, 20, 2):
            for k in range(2000):
                a = 2 * math.pi * k / 2000
                w.writerow([t, f"uav{k + 1}", 5 * t * math.cos(a) + k % 50, 5 * t * math.sin(a), 30, 5])
    r = plot(out)
    assert r.returncode == 0, r.stderr
    assert "fleet_tracks.png" in pngs(out)


def test_old_single_run_layout_still_works_with_any_vehicle_name(tmp_path):
    out = tmp_path / "old"
    out.mkdir()
    write_flight_csv(out / "flight.csv", "uav1")
    write_flight_csv(out / "quad7_log.csv", "quad7")
    write_footprints(out)
    r = plot(out)
    assert r.returncode == 0, r.stderr
    made = pngs(out)
    assert "flight_uav1_track.png" in made
    assert "quad7_log_quad7_track.png" in made
    assert not any(p.startswith("fleet_") for p in made)


def test_old_layout_vehicle_option_filters(tmp_path):
    out = tmp_path / "old"
    out.mkdir()
    write_flight_csv(out / "flight.csv", "uav1")
    write_flight_csv(out / "other.csv", "hexa3")
    r = plot(out, "--vehicle", "hexa3")
    assert r.returncode == 0, r.stderr
    assert pngs(out) == sorted(["other_hexa3_track.png", "other_hexa3_attitude.png", "other_hexa3_battery.png",
                                "other_hexa3_rotors.png"])
    r = plot(out, "--vehicle", "nosuch")
    assert r.returncode == 2
    assert "nosuch" in r.stderr and "hexa3, uav1" in r.stderr


# --- Negative controls ------------------------------------------------------------------

def test_missing_directory_is_an_error(tmp_path):
    r = plot(tmp_path / "does_not_exist")
    assert r.returncode == 2
    assert "not a run output directory" in r.stderr
    assert "Traceback" not in r.stderr


def test_empty_directory_is_an_error(tmp_path):
    r = plot(tmp_path)
    assert r.returncode == 2
    assert "no completed *.csv logs" in r.stderr
    assert pngs(tmp_path) == []


def test_malformed_fleet_tracks_is_an_error(tmp_path):
    with open(tmp_path / "fleet_tracks.csv", "w") as f:
        f.write("t,name,x,y\n0,uav1,1,2\n")
    r = plot(tmp_path)
    assert r.returncode == 2
    assert "expected header time_s,vehicle,x_m,y_m,z_m,speed_mps" in r.stderr
    assert pngs(tmp_path) == []


def test_log_without_vehicle_columns_is_an_error(tmp_path):
    with open(tmp_path / "flight.csv", "w") as f:
        f.write("time,x\n0,1\n")
    r = plot(tmp_path)
    assert r.returncode == 2
    assert "no vehicle columns" in r.stderr
