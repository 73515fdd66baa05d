"""Phase of the dopamine neurons' spikes within the 1 ms update slice (spike time mod 1 ms), in
windows of a recording: where a regular train sits in the slice. usage: dopaphase.py REC [T0 T1 ...]"""
import sys, collections
import numpy as np
from bibikit.record.reader import read_messages
path = sys.argv[1]
wins = [float(x) for x in sys.argv[2:]] or [0, 1e9]
counts = collections.defaultdict(collections.Counter)
n = collections.Counter()
for topic, t, d in read_messages(path, ["/brain/dopamine/spikes"]):
    ts = t / 1e9
    w = next((i for i in range(0, len(wins) - 1) if wins[i] <= ts < wins[i + 1]), None)
    if w is None:
        continue
    for tm in d["times_ms"]:
        counts[w][round(tm * 10) % 10] += 1
    n[w] += len(d["times_ms"])
for w in sorted(counts):
    tot = n[w]; dur = wins[w + 1] - wins[w]
    print(f"{wins[w]:.0f}-{wins[w+1]:.0f} s: {tot / dur / 2:.1f} Hz/neuron; spike time mod 1 ms (0.0..0.9):",
          " ".join(f"{counts[w][k] / tot:.2f}" for k in range(10)))
