"""Falls in every minute of each recording, one CSV row a run (no simulation).
usage: python falls_per_minute.py LABEL=RECORDING.mcap ... > out.csv"""
import sys
import numpy as np
from bibikit.record import read_manifest
from bibikit.report.series import load_series

print("run,seed," + ",".join(f"min{m + 1}" for m in range(60)))
for arg in sys.argv[1:]:
    label, path = arg.split("=", 1)
    s = load_series(path)
    counts, _ = np.histogram(s.fall_times_s, np.arange(0, 3601, 60))
    print(f"{label},{read_manifest(path).get('seed', '')}," + ",".join(str(int(c)) for c in counts))
