"""Quick look at a recording: falls per bin, pitch RMS late, weight summary over time."""
import sys, numpy as np
from bibikit.report.series import load_series
p = sys.argv[1]; binsz = float(sys.argv[2]) if len(sys.argv) > 2 else 20.0
s = load_series(p)
T = s.duration_s
edges = np.arange(0, T + binsz, binsz)
h, _ = np.histogram(s.fall_times_s, edges)
print("falls per %gs:" % binsz, " ".join(str(int(x)) for x in h))
for late in (60, 1800):
    if T > late:
        m = s.imu_times_s >= T - late
        print("last %ds: falls %d, pitch rms %.2f deg" % (late, np.sum(s.fall_times_s >= T - late), np.degrees(np.sqrt(np.mean(s.pitch[m] ** 2)))))
if "motor" in s.spikes:
    st = s.spikes["motor"]; m = st.times_s >= T - 60
    print("motor Hz last 60s:", [round(np.sum(st.neurons[m] == i) / 60.0) for i in (0, 1)])
for name, w in s.weights.items():
    n = w.weights.shape[1] // 2
    idx = np.linspace(0, len(w.times_s) - 1, 7).astype(int)
    for i in idx:
        row = w.weights[i]
        # all_to_all: source-major? print forward-backward difference both layouts guessed
        print(name, "t=%.0f" % w.times_s[i], "sum=%.0f" % row.sum(), "diff:", np.round(row[:n] - row[n:]).astype(int).tolist())
