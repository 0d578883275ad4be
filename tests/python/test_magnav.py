"""The Python package against the CLI it wraps and against geometry written here.

Run by CTest (Python.Package) with PYTHONPATH=build/python, MAGNAV_BINARY (build/magnav),
MAGNAV_SOURCE_DIR and MAGNAV_BUILD_DIR in the environment.
"""
import json
import math
import os
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import magnav

SRC = os.environ["MAGNAV_SOURCE_DIR"]
BIN = os.environ["MAGNAV_BINARY"]
PAPER = os.path.join(SRC, "scenarios", "tracks", "paper.json")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A simulated paper run's folder, written by the CLI."""
    d = tmp_path_factory.mktemp("sim") / "magnetic"
    subprocess.run([BIN, "simulate", os.path.join(SRC, "scenarios", "paper-magnetic.json"), "--out", str(d)], check=True,
                   capture_output=True)
    return d


def test_a_track_projects_points_onto_its_own_geometry():
    # An L of two straights, 1000 mm along x then 500 mm along y: the closest point of a
    # point beside either leg is its foot, offset left positive.
    track = magnav.Track.from_points([[0, 0], [1000, 0], [1000, 500]])
    assert track.length_mm == pytest.approx(1500, abs=1e-6)
    assert not track.closed
    rng = np.random.default_rng(5)
    along = rng.uniform(50, 950, 200)
    side = rng.uniform(-40, 40, 200)
    first = np.column_stack([along, side])                     # beside the first leg
    second = np.column_stack([1000 - side, along / 2 + 10])     # beside the second (heading +y: left is -x)
    s, e, h = track.project(np.vstack([first, second]))
    np.testing.assert_allclose(s[:200], along, atol=1e-6)
    np.testing.assert_allclose(e[:200], side, atol=1e-6)
    np.testing.assert_allclose(h[:200], 0, atol=1e-9)
    np.testing.assert_allclose(s[200:], 1000 + along / 2 + 10, atol=1e-6)
    np.testing.assert_allclose(e[200:], side, atol=1e-6)
    np.testing.assert_allclose(h[200:], math.pi / 2, atol=1e-9)


def test_a_loaded_track_has_its_segments_and_regions():
    track = magnav.Track.load(PAPER)
    assert track.length_mm == pytest.approx(2742, abs=0.5)
    assert [r["name"] for r in track.regions][:2] == ["straight A", "turn 1"]
    assert sum(p["s_end_mm"] - p["s_start_mm"] for p in track.segments) == pytest.approx(track.length_mm)
    square = magnav.Track.from_points([[0, 0], [800, 0], [800, 800], [0, 800]], closed=True)
    assert square.closed
    assert any(r["kind"] == "corner" for r in square.regions)  # segmented from its curvature, as the CLI does
    # info() is what `magnav track info` prints, the figure-eight's crossings included.
    eight = os.path.join(SRC, "scenarios", "tracks", "figure-eight.json")
    cli = json.loads(subprocess.run([BIN, "track", "info", eight], check=True, capture_output=True, text=True).stdout)
    assert magnav.Track.load(eight).info() == cli
    assert len(cli["crossings"]) == 2


def test_the_module_writes_the_clis_metrics_json_byte_for_byte(run_dir, tmp_path):
    log = str(run_dir / "telemetry.csv")
    out = tmp_path / "cli"
    subprocess.run([BIN, "analyze", log, "--track", PAPER, "--lost-threshold-mm", "30", "--out", str(out)], check=True,
                   capture_output=True)
    result = magnav.analyze(log, PAPER, lost_threshold_mm=30)
    assert result.metrics_json == (out / "metrics.json").read_text()
    assert result.table1("csv") == (out / "table1.csv").read_text()
    with pytest.raises(ValueError, match=r"table1: fmt is one of markdown, csv, latex \(got 'html'\)"):
        result.table1("html")
    cli_rows = pd.read_csv(out / "deviation.csv", keep_default_na=False)
    mine = result.to_pandas()
    assert len(mine) == len(cli_rows)
    np.testing.assert_allclose(mine["e_mm"], cli_rows["e_mm"], atol=1e-4)  # the CSV rounds to 0.1 um
    assert list(mine["region"].astype(str)) == list(cli_rows["region"].astype(str))


def test_a_dataframe_a_dict_and_the_csv_give_the_same_metrics(run_dir):
    log = run_dir / "telemetry.csv"
    frame = pd.read_csv(log)
    from_file = magnav.analyze(str(log), PAPER).metrics
    for source in (frame, {c: frame[c].to_numpy() for c in frame.columns}):
        m = magnav.analyze(source, PAPER, name="telemetry").metrics
        assert m["inputs"]["telemetry"] == "(in memory)"
        m["inputs"] = from_file["inputs"]
        assert m == from_file


def test_read_log_gives_what_analyze_reads_in_any_dialect_and_as_tum(run_dir, tmp_path):
    frame = pd.read_csv(run_dir / "telemetry.csv")
    pose = frame[["t_s", "x_mm", "y_mm", "heading_rad"]]
    # The same run as numpy.savetxt writes it (a '#' header, spaces) and as a ';' CSV in metres.
    savetxt = tmp_path / "run-savetxt.txt"
    np.savetxt(savetxt, pose.to_numpy(), fmt="%.17g", header="t_s x_mm y_mm heading_rad")
    semicolon = tmp_path / "run-semicolon.csv"
    pose.assign(x_mm=pose.x_mm / 1000, y_mm=pose.y_mm / 1000).rename(columns={"x_mm": "x_m", "y_mm": "y_m"}).to_csv(
        semicolon, sep=";", index=False, float_format="%.17g")
    read = magnav.read_log(savetxt)
    assert list(read.columns) == ["t_s", "x_mm", "y_mm", "heading_rad"]
    assert np.array_equal(read.to_numpy(), pose.to_numpy())
    metres = magnav.read_log(semicolon)
    assert list(metres.columns) == ["t_s", "x_mm", "y_mm", "heading_rad"]
    assert np.allclose(metres.to_numpy(), pose.to_numpy(), rtol=1e-12, atol=1e-9)
    # A TUM file: analysed from its path as from the frame read_log gives.
    tum = tmp_path / "run.tum"
    yaw = pose.heading_rad.to_numpy()
    xyz = np.c_[pose.t_s, pose.x_mm / 1000, pose.y_mm / 1000, np.zeros(len(pose)), np.zeros(len(pose)),
                np.zeros(len(pose)), np.sin(yaw / 2), np.cos(yaw / 2)]
    np.savetxt(tum, xyz, fmt="%.17g", header="timestamp tx ty tz qx qy qz qw")
    from_path = magnav.analyze(str(tum), PAPER).metrics
    from_frame = magnav.analyze(magnav.read_log(tum), PAPER, name="run").metrics
    from_frame["inputs"] = from_path["inputs"]
    assert from_frame == from_path
    assert from_path["distance_mm"] > 1000  # scored along the track, not refused
    with pytest.raises(ValueError, match="bag"):
        magnav.read_log(tum, topic="/odom")


def test_a_ros2_bag_reads_and_analyses_as_its_csv_twin():
    # The bag @mcap/core wrote (tests/fixtures/bags/make_mcap.mjs) and the same run as a CSV.
    bags = os.path.join(SRC, "tests", "fixtures", "bags")
    course = magnav.Track.load(os.path.join(SRC, "tests", "fixtures", "competition-course.csv"))
    bag, csv = os.path.join(bags, "odom-run.mcap"), os.path.join(bags, "odom-run.csv")
    assert np.allclose(magnav.read_log(bag).to_numpy(), magnav.read_log(csv).to_numpy(), rtol=1e-12, atol=0)
    from_bag = magnav.analyze(bag, course, name="run").metrics
    from_csv = magnav.analyze(csv, course, name="run").metrics
    assert from_bag["overall"]["rmse_mm"] == pytest.approx(from_csv["overall"]["rmse_mm"], rel=1e-9)
    assert magnav.analyze(bag, course, topic="/odom").metrics["overall"] == from_bag["overall"]
    with pytest.raises(ValueError, match="no topic /scan; the bag has /odom"):
        magnav.read_log(bag, topic="/scan")
    with pytest.raises(ValueError, match="carries no pose"):
        magnav.analyze(bag, course, topic="/cmd_vel")
    # The transform tree of a robot with no odometry topic (make_tf.mjs): map -> base_link.
    tf = magnav.read_log(os.path.join(bags, "tf-run.mcap"), frame="map:base_link")
    assert np.allclose(tf.to_numpy(), magnav.read_log(os.path.join(bags, "tf-run.csv")).to_numpy(), rtol=1e-12, atol=1e-9)
    with pytest.raises(ValueError, match="expected PARENT:CHILD"):
        magnav.read_log(os.path.join(bags, "tf-run.mcap"), frame="map")
    # An IMU topic's pitch beside the poses (make_imu.mjs).
    imu = magnav.read_log(os.path.join(bags, "imu-run.mcap"), pitch_topic="/imu")
    assert 1.9 < np.nanmax(np.abs(imu["pitch_deg"].to_numpy())) <= 2.0
    # The ROS 1 bag python3-rosbag wrote of the same run (make_ros1.py).
    ros1 = os.path.join(bags, "odom-run.bag")
    assert np.allclose(magnav.read_log(ros1).to_numpy(), magnav.read_log(csv).to_numpy(), rtol=1e-12, atol=0)
    from_ros1 = magnav.analyze(ros1, course, name="run").metrics
    assert from_ros1["overall"]["rmse_mm"] == pytest.approx(from_csv["overall"]["rmse_mm"], rel=1e-9)


def test_columns_in_other_names_and_units_are_read_as_the_cli_reads_them(run_dir):
    frame = pd.read_csv(run_dir / "telemetry.csv")
    plain = magnav.analyze(frame, PAPER).metrics
    other = frame.rename(columns={"sx_mm": "odom_x", "sy_mm": "odom_y", "t_s": "t_ms"})
    other["t_ms"] = other["t_ms"] * 1000
    other["odom_x"] = other["odom_x"] / 1000
    other["odom_y"] = other["odom_y"] / 1000
    renamed = magnav.analyze(other, PAPER, rename={"sx_m": "odom_x", "sy_m": "odom_y"}).metrics
    assert renamed["overall"]["rmse_mm"] == pytest.approx(plain["overall"]["rmse_mm"], rel=1e-9)
    assert renamed["distance_mm"] == pytest.approx(plain["distance_mm"], rel=1e-9)


def test_bad_input_raises_with_the_clis_message(run_dir):
    frame = pd.read_csv(run_dir / "telemetry.csv")
    with pytest.raises(ValueError, match=r"/lost_threshold_mm: must be > 0"):
        magnav.analyze(frame, PAPER, lost_threshold_mm=-1)
    with pytest.raises(ValueError, match=r"lost_treshold_mm"):
        magnav.analyze(frame, PAPER, lost_treshold_mm=30)  # a typo is refused, not ignored
    with pytest.raises(ValueError, match=r"no position: need x_mm/y_mm"):
        magnav.analyze(frame[["t_s", "e_est_mm"]], PAPER)
    with pytest.raises(ValueError, match=r"column 'label' is not numeric"):
        magnav.analyze(frame.assign(label="lap"), PAPER)
    with pytest.raises(ValueError, match=r"column 's_odom_mm' has 2 values, 't_s' 3"):
        magnav.analyze({"t_s": [0, 1, 2], "s_odom_mm": [0, 1]}, PAPER)
    with pytest.raises(ValueError, match=r"rename= x_m=odom: no column 'odom'"):
        magnav.analyze(frame, PAPER, rename={"x_m": "odom"})
    # Options named as Python passes them, never as the CLI's flags.
    clockless = frame.drop(columns=["t_s"])
    with pytest.raises(ValueError, match=r"t_start=/t_end= need a clock") as refused:
        magnav.analyze(clockless, PAPER, t_start=1.0)
    assert "--" not in str(refused.value)
    with pytest.raises(FileNotFoundError):
        magnav.analyze(str(run_dir / "missing.csv"), PAPER)
    with pytest.raises(FileNotFoundError):
        magnav.Track.load(str(run_dir / "missing.json"))
    with pytest.raises(ValueError, match=r"bad-track.json"):
        bad = run_dir / "bad-track.json"
        bad.write_text('{"name": "x", "pieces": [{"kind": "straight", "length_mm": -3}]}')
        magnav.Track.load(str(bad))


def test_every_analyze_option_of_the_cli_has_its_python_name():
    help_text = subprocess.run([BIN, "analyze", "--help"], check=True, capture_output=True, text=True).stdout
    options = set(re.findall(r"^\s+--([a-z][a-z-]*)", help_text, re.M))
    not_options = {"help", "track", "name", "out", "figures", "figure", "report"}  # the call's own arguments and files
    defaults = {"channel": "auto", "rename": {}, "route": "none", "route_end_tag": 1, "t_start": 0.0, "t_end": 1e9}
    track = magnav.Track.load(PAPER)
    rng = np.random.default_rng(2)
    log = {"t_s": np.arange(40) * 0.01, "s_odom_mm": np.arange(40) * 1.4 + 100, "e_est_mm": rng.normal(0, 1, 40)}
    for opt in sorted(options - not_options):
        py = opt.replace("-", "_")
        if py.startswith("segment_") or py in ("closed", "line_width_mm"):  # they shape the track as it is loaded
            value = True if py == "closed" else 45 if "deg" in py else 100
            if py == "closed":  # for a course of points: a JSON track says so itself
                with pytest.raises(ValueError, match="closed"):
                    magnav.analyze(log, PAPER, closed=True)
            else:
                magnav.analyze(log, PAPER, **{py: value})
        elif py in ("topic", "frame", "pitch_topic"):  # understood, and refused for a log that is no bag
            with pytest.raises(ValueError, match="bag"):
                magnav.analyze(log, track, **{py: "map:base_link" if py == "frame" else "/odom"})
        elif py in ("route", "route_end_tag"):  # understood, and refused on a track without junctions
            with pytest.raises(ValueError, match="junctions"):
                magnav.analyze(log, track, **{py: defaults[py]})
        else:
            value = defaults.get(py, 10.0)
            recorded = magnav.analyze(log, track, **{py: value}).metrics["options"]
            if py not in ("channel", "rename"):  # a number reaches its own field: recorded under its name (t_start as t_start_s)
                assert recorded[py + "_s" if py in ("t_start", "t_end") else py] == value, py


def test_simulate_returns_the_run_and_writes_only_when_asked(tmp_path):
    scenario = os.path.join(SRC, "scenarios", "paper-ir.json")
    before = set(os.listdir(tmp_path))
    run = magnav.simulate(scenario, seed=4)
    assert set(os.listdir(tmp_path)) == before
    assert run.metrics["simulation"]["seed"] == 4
    assert len(run.telemetry["t_s"]) == len(run.telemetry["e_true_mm"]) > 100
    out = tmp_path / "py"
    written = magnav.simulate(scenario, seed=4, out=out)
    assert written.metrics_json == (out / "metrics.json").read_text()
    cli = subprocess.run([BIN, "simulate", scenario, "--seed", "4", "--out", str(out)], check=True, capture_output=True)
    assert cli.returncode == 0 and written.metrics_json == (out / "metrics.json").read_text()
    # An edit as --set makes: a different kp, a different run.
    faster = magnav.simulate(scenario, seed=4, set={"robot.firmware.steering.kp_mm_s_per_mm": 5})
    assert faster.metrics["overall"] != run.metrics["overall"]
    with pytest.raises(ValueError, match=r"robot.firmware.steering.no_such_gain"):
        magnav.simulate(scenario, set={"robot.firmware.steering.no_such_gain": 1})
    # The same edit as a list of PATH=VALUE texts, and as the CLI's --set: the same run, the
    # same metrics.json, which records the edit.
    listed = magnav.simulate(scenario, seed=4, set=["robot.firmware.steering.kp_mm_s_per_mm=5"], out=tmp_path / "listed")
    assert listed.metrics["overall"] == faster.metrics["overall"]
    assert listed.metrics["simulation"]["set"] == ["robot.firmware.steering.kp_mm_s_per_mm=5"]
    subprocess.run([BIN, "simulate", scenario, "--seed", "4", "--set", "robot.firmware.steering.kp_mm_s_per_mm=5",
                    "--out", str(tmp_path / "cli-set")], check=True, capture_output=True)
    assert (tmp_path / "cli-set" / "metrics.json").read_text() == listed.metrics_json.replace(str(tmp_path / "listed"), str(tmp_path / "cli-set"))
    with pytest.raises(ValueError, match=r"set= takes a dict"):
        magnav.simulate(scenario, set=[("robot.firmware.steering.kp_mm_s_per_mm", 5)])


def test_check_returns_each_check_as_a_record(run_dir):
    result = magnav.analyze(str(run_dir / "telemetry.csv"), PAPER)
    rmse = result.metrics["overall"]["rmse_mm"]
    rows = magnav.check(result, limits={"limits": [{"path": "overall.rmse_mm", "max": rmse / 2},
                                                   {"path": "status", "equals": "completed"}]})
    assert [(r["path"], r["ok"]) for r in rows] == [("overall.rmse_mm", False), ("status", True)]
    assert "> max" in rows[0]["failure"]
    # The values as metrics.json has them, not as text.
    assert rows[0]["value"] == rmse and rows[0]["limit"] == f"<= {rmse / 2:g}" and rows[1]["value"] == "completed"
    assert rows[0]["baseline"] is None and rows[0]["change_pct"] is None
    same = magnav.check(str(run_dir / "metrics.json"), baseline=str(run_dir / "metrics.json"))
    assert all(r["change_pct"] in (0.0, None) for r in same)
    assert any(r["baseline"] == r["value"] and isinstance(r["value"], float) for r in same)
    assert same and all(r["ok"] for r in same)


def test_the_package_installs_into_a_prefix_and_imports_from_there(tmp_path):
    build = os.environ["MAGNAV_BUILD_DIR"]
    subprocess.run(["cmake", "--install", build, "--component", "python", "--prefix", str(tmp_path)], check=True, capture_output=True)
    site = next(tmp_path.glob("lib/python3*/site-packages"))
    probe = "import magnav, sys; print(magnav.__file__); print(magnav.Track.load(sys.argv[1]).length_mm)"
    out = subprocess.run([sys.executable, "-c", probe, PAPER], check=True, capture_output=True, text=True,
                         env={**os.environ, "PYTHONPATH": str(site)}).stdout.split()
    assert out[0].startswith(str(site))
    assert float(out[1]) == pytest.approx(2742, abs=0.5)


def test_a_million_row_dataframe_is_analysed_where_it_lies():
    # Run in a fresh process, its peak resident memory reset (Linux: clear_refs 5) once the
    # frame is built: the peak may rise by what the aligned run holds (and a little), not by
    # another copy of the columns.
    probe = r"""
import json, numpy as np, pandas as pd, magnav

def kib(field):
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith(field + ":"))

n = 1_000_000
rng = np.random.default_rng(1)
i = np.arange(n, dtype=np.float64)
frame = pd.DataFrame({"t_s": i * 0.005, "sx_mm": i * 0.7, "sy_mm": rng.normal(0, 2, n), "heading_rad": rng.normal(0, 0.01, n),
                      "e_est_mm": rng.normal(0, 2, n), "pitch_deg": rng.normal(0, 1, n), "pitch_true_deg": rng.normal(0, 1, n),
                      "s_odom_mm": i * 0.7, "line_lost": np.zeros(n), "e_true_mm": rng.normal(0, 2, n)})
track = magnav.Track.from_points([[0, 0], [(n - 1) * 0.7, 0]])
before = kib("VmRSS") * 1024
with open("/proc/self/clear_refs", "w") as f:
    f.write("5")
r = magnav.analyze(frame, track)
rise = kib("VmHWM") * 1024 - before
print(json.dumps({"rise": rise, "held": r._a.aligned_bytes, "columns": int(frame.memory_usage(index=False).sum()),
                  "status": r.metrics["status"], "samples": r.metrics["samples"]["scored"]}))
"""
    out = json.loads(subprocess.run([sys.executable, "-c", probe], check=True, capture_output=True, text=True).stdout)
    assert out["status"] == "completed" and out["samples"] == 1_000_000
    beyond = out["rise"] - out["held"]
    assert beyond < 0.5 * out["columns"], f"the peak rose {out['rise'] / 1e6:.0f} MB, {beyond / 1e6:.0f} MB beyond the run's own " \
                                          f"{out['held'] / 1e6:.0f} MB: a copy of the {out['columns'] / 1e6:.0f} MB of columns?"
