"""The peer of `magnav analyze` in scripts/bench.sh, doing the same work as a Python user would
write it with Debian's pandas and scipy: read only the columns used (the clock and the sensor's
position), lay the track out from `magnav track info` (every 0.5 mm), project each position
onto it (the nearest point by scipy's cKDTree, the arc length there and the signed error from
the tangent), per region max |e|, RMSE and IAE (trapezoids in time), and write the per-sample
deviation CSV as magnav does.

usage: pandas_peer.py LOG.csv TRACK_INFO.json OUT_DEVIATION.csv [METRICS.json]
With magnav's metrics.json of the same log, it prints how far the two agree per region."""
import json
import sys
import time

import numpy as np
import pandas as pd
from scipy.spatial import cKDTree


def track_points(info, step_mm=0.5):
    """The centreline every step_mm: points and their arc length, straights and arcs."""
    xy, s = [], []
    for p in info["pieces"]:
        length = p["s_end_mm"] - p["s_start_mm"]
        if length <= 0:  # a vertex
            continue
        u = np.arange(int(np.ceil(length / step_mm))) * (length / np.ceil(length / step_mm))
        h = np.radians(p["heading_deg"])
        if p["kind"] == "straight":
            x, y = p["x_mm"] + u * np.cos(h), p["y_mm"] + u * np.sin(h)
        else:
            r, turn = p["radius_mm"], 1.0 if p["turn_deg"] > 0 else -1.0
            cx, cy = p["x_mm"] - turn * r * np.sin(h), p["y_mm"] + turn * r * np.cos(h)
            a = h + turn * u / r
            x, y = cx + turn * r * np.sin(a), cy - turn * r * np.cos(a)
        xy.append(np.column_stack([x, y]))
        s.append(p["s_start_mm"] + u)
    return np.concatenate(xy), np.concatenate(s)


def project_and_score(log, info):
    """The projection of a log's sensor positions onto the track and each region's numbers:
    (s, e, region names, {region: {max_abs_mm, rmse_mm, iae_mm_s}})."""
    pts, pts_s = track_points(info)
    P = log[["sx_mm", "sy_mm"]].to_numpy()
    _, i = cKDTree(pts).query(P)
    i = np.minimum(i, len(pts) - 2)
    tangent = pts[i + 1] - pts[i]
    tangent /= np.linalg.norm(tangent, axis=1)[:, None]
    d = P - pts[i]
    s = pts_s[i] + np.einsum("ij,ij->i", d, tangent)
    e = tangent[:, 0] * d[:, 1] - tangent[:, 1] * d[:, 0]
    t = log["t_s"].to_numpy()
    region = np.full(len(e), "", dtype=object)
    stats = {}
    for r in info["regions"]:
        inside = (s >= r["s_start_mm"]) & (s <= r["s_end_mm"])
        region[inside & (region == "")] = r["name"]
        a, tt = np.abs(e[inside]), t[inside]
        span = tt[-1] - tt[0]
        stats[r["name"]] = {"max_abs_mm": a.max(), "rmse_mm": np.sqrt(np.trapz(a * a, tt) / span), "iae_mm_s": np.trapz(a, tt)}
    return s, e, region, stats


def main():
    t0 = time.perf_counter()
    log = pd.read_csv(sys.argv[1], usecols=["t_s", "sx_mm", "sy_mm"])
    info = json.load(open(sys.argv[2]))
    s, e, region, stats = project_and_score(log, info)
    t = log["t_s"].to_numpy()
    numbers_ms = (time.perf_counter() - t0) * 1000.0
    pd.DataFrame({"t_s": t, "s_mm": s.round(4), "e_mm": e.round(4), "region": region}).to_csv(sys.argv[3], index=False)
    written_ms = (time.perf_counter() - t0) * 1000.0

    agree = ""
    if len(sys.argv) > 4:
        segments = {g["name"]: g for g in json.load(open(sys.argv[4]))["segments"]}
        worst = max(abs(stats[n][k] - segments[n][k]) / max(abs(segments[n][k]), 1e-9)
                    for n in stats for k in ("max_abs_mm", "rmse_mm"))
        agree = f", max and rmse per region within {100 * worst:.3f} % of magnav's"
    # The last field: the read, the projection and the numbers in this process (imports and the
    # CSV's writing not counted), which scripts/bench.sh pairs with magnav's in-process analysis
    # (read, align, metrics, nothing written). Whole processes write on both sides.
    print(f"pandas+scipy: {len(e)} rows, {len(stats)} regions{agree}, with the deviation CSV written {written_ms:.1f} ms, "
          f"work {numbers_ms:.3f} ms")


if __name__ == "__main__":
    main()
