"""The peer of `magnav analyze` in scripts/bench.sh: pandas + numpy (Debian's) reading the same
log and computing three numbers from its error column (RMSE, max |e|, mean |e|). No
projection onto the track, no regions, no laps, nothing written: a lower bound on what the
analysis costs in a pandas script."""
import sys
import time

import numpy as np
import pandas as pd

t0 = time.perf_counter()
log = pd.read_csv(sys.argv[1])
e = log["e_true_mm"].to_numpy()
rmse, worst, mean = np.sqrt(np.mean(e * e)), np.max(np.abs(e)), np.mean(np.abs(e))
work_ms = (time.perf_counter() - t0) * 1000.0
# The last field: the read and the numbers alone, in this process (imports not counted),
# which scripts/bench.sh pairs with an in-process analysis.
print(f"pandas: {len(e)} rows, rmse {rmse:.4f} mm, max {worst:.4f} mm, mean {mean:.4f} mm, work {work_ms:.3f} ms")
