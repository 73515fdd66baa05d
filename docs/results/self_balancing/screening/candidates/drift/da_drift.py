"""Why frozen weights drift under a regular dopamine train at b: NEST's stdp_dopamine_synapse
alone (NEST 3.10, which bibikit's numpy engine matches to 1e-9), no robot, no reward.

Sixteen parrot neurons (Poisson, PRE_HZ each) project onto two iaf_psc_alpha neurons (the motor
neurons' parameters, plus a weak independent static Poisson input) through
stdp_dopamine_synapse with the spec's parameters, weight W0; two parrot dopamine neurons fire
a regular train at 500 Hz each (2 ms, in phase), so the mean dopamine trace n is b = 1.0
exactly; PHASE is where in NEST's 1 ms update slice (the min delay) the train arrives at the
volume transmitter (0.9: 0.1 ms before the slice ends, as in the diag2 run). dw/dt = c (n - b) then has zero mean for any eligibility c uncorrelated with the
dopamine phase; what the weights do instead is printed, per variant:
  - delays 1 ms, deliver_interval 1 (the spec's set-up), phase 0.1, 0.5, 0.9 ms;
  - deliver_interval 10 and 20 (dopamine handed to the synapses every 10 / 20 ms, not 1 ms);
  - all delays 0.1 ms (min delay, hence the update slice, 0.1 ms);
  - A_minus = 0; A_plus = 0 (which half of the eligibility carries the drift);
  - no dopamine spikes with b = 0 (n = b = 0: the weights must not move).
The change is taken from 10 s in (past the start-up, where n and c rise from 0) to 10 s + SIM_S.
usage: python da_drift.py [SIM_S]   (prints one CSV row per variant)"""
import sys

import nest
import numpy as np

SIM_S = float(sys.argv[1]) if len(sys.argv) > 1 else 200.0
WARM_S = 10.0  # s before the weights are taken as the start
PRE_HZ = 600.0
W0 = 5.0
SYN = {"A_plus": 0.001, "A_minus": 0.0005, "tau_plus": 20.0, "tau_c": 60.0, "tau_n": 20.0,
       "b": 1.0, "Wmin": 0.0, "Wmax": 300.0}
MOTOR = {"C_m": 250.0, "tau_m": 10.0, "V_th": -55.0, "t_ref": 2.0, "I_e": 250.0}


def run(delay=1.0, deliver_interval=1, syn=None, dopamine=True, phase=0.9, seed=1):
    nest.ResetKernel()
    nest.verbosity = nest.VerbosityLevel.ERROR
    nest.SetKernelStatus({"resolution": 0.1, "rng_seed": seed})
    syn = dict(SYN, **(syn or {}))
    pre = nest.Create("parrot_neuron", 16)
    nest.Connect(nest.Create("poisson_generator", params={"rate": PRE_HZ}), pre,
                 syn_spec={"delay": delay})
    post = nest.Create("iaf_psc_alpha", 2, params=MOTOR)
    nest.Connect(nest.Create("poisson_generator", params={"rate": 2000.0}), post,
                 syn_spec={"weight": 5.0, "delay": delay})
    vt = nest.Create("volume_transmitter", params={"deliver_interval": deliver_interval})
    if dopamine:
        da = nest.Create("parrot_neuron", 2)
        times = np.round(np.arange(2.0 + phase, (WARM_S + SIM_S) * 1000.0, 2.0), 1)  # + 2 delays
        gen = nest.Create("spike_generator", params={"spike_times": times})
        nest.Connect(gen, da, syn_spec={"delay": delay})
        nest.Connect(da, vt, syn_spec={"delay": delay})
    nest.CopyModel("stdp_dopamine_synapse", "da", dict(syn, volume_transmitter=vt))
    nest.Connect(pre, post, "all_to_all", syn_spec={"synapse_model": "da", "weight": W0,
                                                    "delay": delay})
    rec = nest.Create("spike_recorder")
    nest.Connect(post, rec)
    nest.Simulate(WARM_S * 1000.0)  # past the start, where n and c rise from 0
    conns = nest.GetConnections(pre, post)
    w0 = np.asarray(conns.get("weight"))
    nest.Simulate(SIM_S * 1000.0)
    dw = np.asarray(conns.get("weight")) - w0
    post_hz = rec.get("n_events") / 2.0 / (WARM_S + SIM_S)
    return float(np.mean(dw)), float(np.std(dw)), post_hz


print("variant,sim_s,mean_dw_pA,sd_dw_pA,mean_dw_pA_per_hour,post_hz")
variants = [
    ("phase 0.9 ms, delay 1 ms, deliver_interval 1 (the spec)", {}),
    ("phase 0.5 ms", {"phase": 0.5}),
    ("phase 0.1 ms", {"phase": 0.1}),
    ("phase 0.9 ms, deliver_interval 10", {"deliver_interval": 10}),
    ("phase 0.9 ms, deliver_interval 20", {"deliver_interval": 20}),
    ("phase 0.9 ms, delays 0.1 ms", {"delay": 0.1}),
    ("phase 0.9 ms, A_minus 0", {"syn": {"A_minus": 0.0}}),
    ("phase 0.9 ms, A_plus 0", {"syn": {"A_plus": 0.0}}),
    ("no dopamine, b 0", {"dopamine": False, "syn": {"b": 0.0}}),
]
for name, kw in variants:
    dw, sd, hz = run(**kw)
    print(f"{name},{SIM_S:g},{dw:.4f},{sd:.4f},{dw * 3600.0 / SIM_S:.2f},{hz:.1f}")
    sys.stdout.flush()
