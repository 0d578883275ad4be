"""The peer of `magnav analyze` in scripts/bench.sh: pandas + numpy (Debian's) reading the same
log and computing three numbers from its error column (RMSE, max |e|, mean |e|). No
projection onto the track, no regions, no laps, nothing written: a lower bound on what the
analysis costs in a pandas script."""
import sys

import numpy as np
import pandas as pd

log = pd.read_csv(sys.argv[1])
e = log["e_true_mm"].to_numpy()
print(f"pandas: {len(e)} rows, rmse {np.sqrt(np.mean(e * e)):.4f} mm, max {np.max(np.abs(e)):.4f} mm, mean {np.mean(np.abs(e)):.4f} mm")
