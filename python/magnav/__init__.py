"""MagNav from Python: the analysis and the simulator of the `magnav` CLI, for notebooks and scripts.

    import magnav
    track = magnav.Track.load("scenarios/tracks/paper.json")
    result = magnav.analyze("run.csv", track, lost_threshold_mm=30, rename={"x_m": "odom_x"})
    result.metrics["overall"]["rmse_mm"]        # the same dict as metrics.json
    result.to_pandas()                          # the deviation rows (t, lap, s, e, heading error, region)

Every call is the C++ library the CLI runs (no second implementation); the options are
the CLI's under Python names (--lost-threshold-mm -> lost_threshold_mm). Bad input raises
ValueError carrying the CLI's one-line message; a missing file raises FileNotFoundError.
"""
import errno
import json
import os

import numpy as np

from . import _magnav

__all__ = ["Track", "Analysis", "Simulation", "analyze", "read_log", "simulate", "check"]

# The keywords as the C++ tables declare them (docs/options.md), never copied here.
_SEGMENT_OPTIONS = tuple(_magnav.option_names()["segment"])
_COURSE_OPTIONS = tuple(_magnav.option_names()["course"])


def _existing(path, what):
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(errno.ENOENT, f"{path}: no such {what}", path)
    return path


def _json_of(value, what):
    """A path to a JSON file, a JSON text already read, or a dict: the JSON text."""
    if isinstance(value, dict):
        return json.dumps(value)
    if isinstance(value, (str, os.PathLike)):
        with open(_existing(value, what), encoding="utf-8") as f:
            return f.read()
    raise TypeError(f"{what}: expected a path or a dict, got {type(value).__name__}")


class Track:
    """A track: loaded from a track JSON file or a CSV of points, or made from points."""

    def __init__(self, native):
        self._t = native
        self._info = None

    @classmethod
    def load(cls, path, closed=False, line_width_mm=None, **segment_options):
        """A track JSON file or a CSV of points (x_mm, y_mm); segment_* as `magnav analyze`'s --segment-*.

        closed: a CSV course is a loop, though its last point is not its first (as --closed);
        line_width_mm: the line's width, as a JSON track's line_width_mm (as --line-width-mm).
        """
        options = _course(closed, line_width_mm, _only_segments(segment_options))
        return cls(_magnav.Track.load(_existing(path, "track file"), json.dumps(options)))

    @classmethod
    def from_points(cls, xy, closed=False, name="points", line_width_mm=None, **segment_options):
        """A course through points in driving order, an (N, 2) array of x, y in mm; closed: a loop back to the first."""
        options = _course(False, line_width_mm, _only_segments(segment_options))
        return cls(_magnav.Track.from_xy(np.asarray(xy, dtype=np.float64), name, closed, json.dumps(options)))

    @property
    def name(self):
        return self._t.name

    @property
    def length_mm(self):
        return self._t.length_mm

    @property
    def closed(self):
        return self._t.closed

    def info(self):
        """What `magnav track info` prints, as a dict."""
        if self._info is None:
            self._info = json.loads(self._t.info_json())
        return self._info

    @property
    def segments(self):
        """The line's pieces (straights, arcs, vertices, polylines) with their s ranges."""
        return self.info()["pieces"]

    @property
    def regions(self):
        """The regions a run is scored by (declared, laid out by a rule, or found from the curvature)."""
        return self.info()["regions"]

    def project(self, xy):
        """Closest points of many (N, 2) points at once: (s_mm, e_mm, heading_rad) arrays; e is left positive."""
        return self._t.project(np.asarray(xy, dtype=np.float64))

    def __repr__(self):
        return f"Track({self.name!r}, {self.length_mm:.1f} mm{', closed' if self.closed else ''})"


def _course(closed, line_width_mm, options):
    if closed:
        options["closed"] = True
    if line_width_mm is not None:
        options["line_width_mm"] = line_width_mm
    return options


def _only_segments(options):
    unknown = sorted(set(options) - set(_SEGMENT_OPTIONS))
    if unknown:
        raise TypeError(f"unexpected option(s) {', '.join(unknown)}: a track takes {', '.join(_SEGMENT_OPTIONS)}")
    return options


class Analysis:
    """One analysed run: .metrics (metrics.json's dict), .segments (its regions, lap by lap), .deviation (arrays)."""

    def __init__(self, native):
        self._a = native
        self.name = native.name
        self.metrics_json = native.metrics_json  # the bytes `magnav analyze` writes as metrics.json
        self.metrics = json.loads(self.metrics_json)
        self.segments = self.metrics["segments"]  # each region's figures (lap by lap on a loop), as metrics.json has them
        self._deviation = None

    @property
    def deviation(self):
        """deviation.csv's rows as arrays: t_s, lap, s_mm, e_mm, heading_err_rad, region (codes into 'regions')."""
        if self._deviation is None:
            self._deviation = self._a.deviation()
        return self._deviation

    def to_pandas(self):
        """The deviation rows as a pandas DataFrame (region as a categorical of the regions' names)."""
        import pandas as pd

        d = self.deviation
        frame = {k: d[k] for k in ("t_s", "lap", "s_mm", "e_mm", "heading_err_rad")}
        frame["region"] = pd.Categorical.from_codes(d["region"], categories=d["regions"])
        return pd.DataFrame(frame)

    def table1(self, fmt="markdown"):
        """The paper's Table I for this run: markdown, csv or latex."""
        writers = {"markdown": self._a.table1_markdown, "csv": self._a.table1_csv, "latex": self._a.table1_latex}
        if fmt not in writers:
            raise ValueError(f"table1: fmt is one of {', '.join(writers)} (got {fmt!r})")
        return writers[fmt]()

    def __repr__(self):
        m = self.metrics
        return f"Analysis({self.name!r}: {m['status']}, {m['distance_mm']:.0f} mm)"


def _columns_of(log):
    """A DataFrame or a dict of arrays: (names, float64 arrays; a float64 column as it lies)."""
    if hasattr(log, "columns") and hasattr(log, "__getitem__") and not isinstance(log, dict):  # a pandas DataFrame
        items = [(str(c), log[c].to_numpy()) for c in log.columns]
    elif isinstance(log, dict):
        items = [(str(k), v) for k, v in log.items()]
    else:
        raise TypeError(f"log: expected a path, a pandas DataFrame or a dict of arrays, got {type(log).__name__}")
    arrays = []
    for name, values in items:
        try:
            arrays.append(np.asarray(values, dtype=np.float64))
        except (TypeError, ValueError) as e:
            raise ValueError(f"(in memory): column '{name}' is not numeric ({e})") from None
    return [n for n, _ in items], arrays


def read_log(path, topic=None, frame=None, pitch_topic=None):
    """A log file's columns as `magnav analyze` reads them, as a pandas DataFrame.

    Any format the reader tells apart by content: a telemetry CSV in any dialect (a '#'
    header, ';', tab or whitespace, a BOM), a TUM trajectory, a ROS 2 bag (MCAP, db3, a
    rosbag2 folder) or a ROS 1 bag (t_s, x_mm, y_mm, heading_rad from the pose's quaternion's yaw); units
    converted to the CSV contract's (x_m -> x_mm). topic= picks a bag's pose topic (default:
    the one that carries a pose); frame="PARENT:CHILD" reads instead the pose of CHILD in
    PARENT through the bag's transform tree (/tf, /tf_static), e.g. frame="map:base_link";
    pitch_topic= names an IMU topic (sensor_msgs/msg/Imu) whose pitch becomes pitch_deg.
    """
    import pandas as pd

    path = _existing(path, "log")
    return pd.DataFrame(_magnav.read_log(path, topic or "", frame or "", pitch_topic or ""))


def analyze(log, track, name=None, **options):
    """Deviation per track segment, Table I and metrics.json's figures for one run.

    log: a telemetry CSV path, a pandas DataFrame or a dict of numpy arrays, its columns named
    as the CSV's (t_s, x_mm, ... or any unit suffix the CLI reads: t_ms, x_m, ...).
    track: a Track or a path to one. options: `magnav analyze`'s, under Python names
    (docs/options.md lists them with units, ranges and defaults): channel, rename
    ({NEW: OLD}), route ([branches]), the numbers (lost_threshold_mm, t_start, ...), and with
    a track given as a path the segment_* options, closed and line_width_mm (as Track.load).
    """
    segment = {k: options.pop(k) for k in list(options) if k in _SEGMENT_OPTIONS + _COURSE_OPTIONS}
    if not isinstance(track, Track):
        track = Track.load(track, **segment)
    elif segment:
        raise TypeError("segment_*, closed and line_width_mm shape a track as it is loaded: give them to Track.load, "
                        "or give analyze the track's path")
    if "route" in options and isinstance(options["route"], str):
        options["route"] = [] if options["route"] == "none" else options["route"].split(",")
    opts = json.dumps(options)
    if isinstance(log, (str, os.PathLike)):
        path = _existing(log, "log")
        base = os.path.basename(path)
        stem = base[: base.rfind(".")] if base.rfind(".") > 0 else base  # as the CLI names a log's column
        return Analysis(_magnav.analyze_file(path, track._t, opts, name or stem))
    names, arrays = _columns_of(log)
    return Analysis(_magnav.analyze_columns(names, arrays, track._t, opts, name or "log", "(in memory)"))


class Simulation:
    """One simulated run: .telemetry (a dict of arrays, telemetry.csv's columns) and .metrics."""

    def __init__(self, telemetry, metrics_json):
        self.telemetry = telemetry
        self.metrics_json = metrics_json
        self.metrics = json.loads(metrics_json)

    def to_pandas(self):
        import pandas as pd

        return pd.DataFrame(self.telemetry)

    def __repr__(self):
        m = self.metrics
        return f"Simulation({m['status']}, {m['distance_mm']:.0f} mm)"


def simulate(scenario, seed=None, set=None, out=None):
    """One run of a scenario (a path, or a dict whose files are found from the current folder).

    set: edits of the scenario's fields, as `magnav simulate --set PATH=VALUE`: a dict {PATH: VALUE}
      (e.g. {"robot.firmware.steering.kp_mm_s_per_mm": 20}) or a list of "PATH=VALUE" texts.
    out: a folder to write telemetry.csv, metrics.json and trace.json into, as `magnav simulate --out`; nothing is written without it.
    """
    if isinstance(scenario, dict):
        text, source = json.dumps(scenario), os.path.join(os.getcwd(), "(scenario dict)")
    else:
        source = _existing(scenario, "scenario file")
        text = _json_of(source, "scenario file")
    if set is None:
        sets = []
    elif isinstance(set, dict):
        sets = [f"{k}={json.dumps(v)}" for k, v in set.items()]
    elif isinstance(set, (list, tuple)) and all(isinstance(e, str) for e in set):
        sets = list(set)
    else:
        raise ValueError("simulate: set= takes a dict {PATH: VALUE} or a list of \"PATH=VALUE\" texts")
    telemetry, metrics = _magnav.simulate(text, source, seed, sets, os.fspath(out) if out else "")
    return Simulation(telemetry, metrics)


def check(metrics, limits=None, baseline=None, max_regression_pct=5.0):
    """The checks of `magnav check`: a list of {path, limit, value, baseline, change_pct, ok, failure}; value and
    baseline as metrics.json has them (a number, a status, None), limit the bound as text ("<= 3") or None.

    metrics and baseline: a metrics.json path, its dict, or an Analysis or Simulation; limits: a limits file's path or dict.
    """
    def text(v, what):
        if isinstance(v, (Analysis, Simulation)):
            return v.metrics_json
        return _json_of(v, what)

    if limits is None and baseline is None:
        raise ValueError("check: give limits, a baseline or both")
    return _magnav.check(text(metrics, "metrics file"), "" if limits is None else _json_of(limits, "limits file"),
                         "" if baseline is None else text(baseline, "baseline file"), float(max_regression_pct))
