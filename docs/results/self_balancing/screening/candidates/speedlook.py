"""Speed command, x position and dopamine rate per minute of a recording."""
import sys, numpy as np
from bibikit.record.reader import read_messages
p = sys.argv[1]
rows = {}
for topic, t, d in read_messages(p, ["/robot/cmd_vel", "/robot/pose", "/brain/dopamine/spikes"]):
    m = int(t // 60e9)
    r = rows.setdefault(m, {"v": [], "x": [], "dop": 0})
    if topic == "/robot/cmd_vel": r["v"].append(d["linear"]["x"])
    elif topic == "/robot/pose": r["x"].append(d["pose"]["position"]["x"])
    else: r["dop"] += len(d["neurons"])
for m in sorted(rows):
    r = rows[m]
    print(m, "v mean %.2f min %.2f max %.2f" % (np.mean(r["v"]), np.min(r["v"]), np.max(r["v"])), "x end %.0f" % r["x"][-1], "dopamine %.1f Hz/neuron" % (r["dop"] / 120.0))
