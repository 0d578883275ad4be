"""magnav.analyze on a DataFrame beside the pandas + scipy peer (bench/pandas_peer.py) doing
the same work on the same DataFrame: the projection of every sensor position onto the track
and each region's max |e|, RMSE and IAE. Both start from the log already in memory (read
once, by pandas, before either is timed) and write nothing; they run by turns in one
process, and the medians and the median of the ratios are printed.

With --once magnav|peer, one whole process as a user runs it: the log's three columns read by
pandas, then one analysis by that side; it prints its peak resident memory (bench.sh times
such processes by turns).

usage: PYTHONPATH=build/python python3 bench/python_analyze.py LOG.csv TRACK.json TRACK_INFO.json [RUNS]
       PYTHONPATH=build/python python3 bench/python_analyze.py --once magnav|peer LOG.csv TRACK.json TRACK_INFO.json"""
import json
import os
import resource
import statistics
import sys
import time

import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # for the peer's own code, pandas_peer


def once(side, log_path, track_path, info_path):
    """Each side imports only what it uses (magnav; the peer's scipy), as its user's script would."""
    frame = pd.read_csv(log_path, usecols=["t_s", "sx_mm", "sy_mm"])
    if side == "magnav":
        import magnav

        magnav.analyze(frame, magnav.Track.load(track_path))
    else:
        from pandas_peer import project_and_score

        project_and_score(frame, json.load(open(info_path)))
    print(f"{side}: peak {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB")


def main():
    if sys.argv[1] == "--once":
        return once(*sys.argv[2:6])
    import magnav
    from pandas_peer import project_and_score

    log_path, track_path, info_path = sys.argv[1:4]
    runs = int(sys.argv[4]) if len(sys.argv) > 4 else 7
    frame = pd.read_csv(log_path, usecols=["t_s", "sx_mm", "sy_mm"])
    info = json.load(open(info_path))
    track = magnav.Track.load(track_path)
    mine, peer, ratio = [], [], []
    result = None
    for _ in range(runs):
        result = None  # the last run's memory freed before the clock starts, not inside it
        t0 = time.perf_counter()
        result = magnav.analyze(frame, track)
        t1 = time.perf_counter()
        _, _, _, stats = project_and_score(frame, info)
        t2 = time.perf_counter()
        mine.append((t1 - t0) * 1000), peer.append((t2 - t1) * 1000), ratio.append((t2 - t1) / (t1 - t0))
    segments = {g["name"]: g for g in result.metrics["segments"]}
    worst = max(abs(stats[n][k] - segments[n][k]) / max(abs(segments[n][k]), 1e-9) for n in stats for k in ("max_abs_mm", "rmse_mm"))
    print(f"magnav.analyze on a {len(frame)}-row DataFrame {statistics.median(mine):.1f} ms, the peer's same work on it "
          f"{statistics.median(peer):.1f} ms (per region within {100 * worst:.3f} % of magnav's): "
          f"{statistics.median(ratio):.2f}x (median of {runs} by turns)")


if __name__ == "__main__":
    main()
