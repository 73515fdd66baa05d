"""Per-bin look at a recording's speed loop (no simulation): mean speed command, x at the end of
the bin, mean and RMS pitch (deg), falls, motor rates (Hz, forward/backward), dopamine rate per
neuron (Hz), sum of the 48 weights, and the forward-minus-backward preference of the two speed
synapses and of the 16 pitch bins' sum (pA).
usage: python creeplook.py RECORDING.mcap [BIN_S]"""
import sys
import numpy as np
from bibikit.record.reader import read_messages

path = sys.argv[1]
bin_s = float(sys.argv[2]) if len(sys.argv) > 2 else 60.0
rows = {}
weights = {}
def row(t):
    return rows.setdefault(int(t // (bin_s * 1e9)), {"v": [], "x": None, "p": [], "falls": 0,
                                                     "m": [0, 0], "dop": 0, "w": None})
for topic, t, d in read_messages(path, ["/robot/cmd_vel", "/robot/pose", "/robot/imu",
                                        "/brain/motor/spikes", "/brain/dopamine/spikes",
                                        "/experiment/events", "/brain/pitch_motor/weights",
                                        "/brain/rate_motor/weights", "/brain/speed_motor/weights"]):
    r = row(t)
    if topic == "/robot/cmd_vel":
        r["v"].append(d["linear"]["x"])
    elif topic == "/robot/pose":
        r["x"] = d["pose"]["position"]["x"]
    elif topic == "/robot/imu":
        q = d["orientation"]
        x, y, z, w = q["x"], q["y"], q["z"], q["w"]
        r["p"].append(np.arcsin(np.clip(2 * (w * y - z * x), -1, 1)))
    elif topic == "/brain/motor/spikes":
        n = np.asarray(d["neurons"])
        r["m"][0] += int(np.sum(n == 0)); r["m"][1] += int(np.sum(n == 1))
    elif topic == "/brain/dopamine/spikes":
        r["dop"] += len(d["neurons"])
    elif topic == "/experiment/events":
        if d.get("kind") == "fall":
            r["falls"] += 1
    else:
        weights[topic.split("/")[2]] = np.asarray(d["weight"])
        r["w"] = {k: v.copy() for k, v in weights.items()}
print("bin  v_mean  v_min  v_max   x_end  pitch_mean pitch_rms falls  motorF motorB  dopHz   wsum  speedpref(fwd,bwd)  pitchpref_sum")
for b in sorted(rows):
    r = rows[b]
    p = np.degrees(np.asarray(r["p"])) if r["p"] else np.array([np.nan])
    w = r["w"]
    if w and len(w) == 3:
        s = w["speed_motor"]; pm = w["pitch_motor"]
        wsum = sum(v.sum() for v in w.values())
        sp = (s[0] - s[2], s[1] - s[3]); pp = (pm[:16] - pm[16:]).sum()
    else:
        wsum, sp, pp = np.nan, (np.nan, np.nan), np.nan
    v = r["v"] or [np.nan]
    print(f"{b:3d} {np.mean(v):7.3f} {np.min(v):6.2f} {np.max(v):6.2f} {r['x'] if r['x'] is not None else np.nan:7.1f} "
          f"{np.mean(p):9.3f} {np.sqrt(np.mean(p**2)):8.2f} {r['falls']:5d} {r['m'][0]/bin_s:7.1f} {r['m'][1]/bin_s:6.1f} "
          f"{r['dop']/bin_s/2:6.1f} {wsum:7.1f}  {sp[0]:7.2f} {sp[1]:7.2f}  {pp:8.2f}")
