"""One CSV row per recording (no simulation): seed, digest, falls in the first 20 s, in the last
60 s and 1800 s, pitch RMS (rad) over the last 60 s and 1800 s, total falls, last fall (s).
usage: python summarize.py LABEL=RECORDING.mcap ... > out.csv"""
import sys
import numpy as np
from bibikit.record import read_digest, read_manifest
from bibikit.report.series import load_series

print("run,seed,digest,duration_s,falls_first_20s,falls_last_60s,pitch_rms_last_60s,"
      "falls_last_1800s,pitch_rms_last_1800s,total_falls,last_fall_s")
for arg in sys.argv[1:]:
    label, path = arg.split("=", 1)
    s = load_series(path)
    seed = read_manifest(path).get("seed", "")
    T = s.duration_s
    def late(w):
        if T < w:
            return "", ""
        m = s.imu_times_s >= T - w
        return int(np.sum(s.fall_times_s >= T - w)), float(np.sqrt(np.mean(s.pitch[m] ** 2)))
    f60, r60 = late(60)
    f1800, r1800 = late(1800)
    last = float(s.fall_times_s[-1]) if len(s.fall_times_s) else ""
    print(f"{label},{seed},{read_digest(path)},{T:.1f},{int(np.sum(s.fall_times_s < 20))},"
          f"{f60},{r60},{f1800},{r1800},{len(s.fall_times_s)},{last}")
