#!/usr/bin/env python3
"""Cross-simulator check: the same small networks in spinal's kernel and in Brian2, spike times
compared with a tolerance of one time step.

Each network is written once, as a `spinal_kernel::NetworkSpec` in its serde JSON form. spinal
runs that file (crates/kernel/examples/peer_spec.rs); Brian2 is built from the same file by
`brian_from_spec` below, so both sides read one description.

Brian2 integrates the same equations with the same scheme: exponential Euler, which for
`C dv/dt = J − G v` with the synaptic conductances held over the step is exactly the kernel's
`v ← v∞ + (v − v∞) e^(−G dt/C)`, and gives `g ← g e^(−dt/τ)` for the synapses. The conventions
that differ are mapped, not tolerated (see peernet.py): Brian2 stamps a spike at the start of its
step, spinal at the end, so Brian2's times are compared as t + dt; Brian2's refractory period is
counted from that earlier stamp, so it is given t_ref + dt. The one-step tolerance is then only
for a threshold crossing that rounding (≤ a few ulp) could move by a step; none is expected.

Exit status: 0 when every network passes, 1 otherwise.
"""

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import peernet  # noqa: E402

DT = 1e-4


def lif(c=250e-12, g_leak=12.5e-9, e_rest=-65e-3, v_reset=-65e-3, v_th=-50e-3, t_ref=2e-3,
        i_tonic=0.0, v_init=None):
    return {"c": c, "g_leak": g_leak, "e_rest": e_rest, "v_reset": v_reset, "v_th": v_th,
            "t_ref": t_ref, "i_tonic": i_tonic, "v_init": e_rest if v_init is None else v_init,
            "noise": "None", "spiking": True, "reset": True, "v_peak": 0.0,
            "accommodation": None, "ahp": None, "ca": None}


def cond_class(e_syn, tau):
    return {"kind": {"Conductance": {"e_syn": e_syn}}, "tau": tau, "stp": None,
            "volt_dep": None}


def current_class(tau):
    return {"kind": "Current", "tau": tau, "stp": None, "volt_dep": None}


def syn(pre, post, cls, g_max, delay_steps):
    return {"pre": pre, "post": post, "class": cls, "g_max": g_max, "delay_steps": delay_steps}


def spec(neurons, classes=(), spiking=(), seed=1):
    return {"dt": DT, "seed": seed, "neurons": list(neurons), "classes": list(classes),
            "spiking": list(spiking), "graded": [], "electrical": [], "inputs": [],
            "outputs": []}


def networks():
    nets = {}
    # 1. One LIF under constant current (alone: ~33 Hz), and a second one started elsewhere.
    nets["lif_constant_current"] = (spec([lif(i_tonic=250e-12),
                                          lif(i_tonic=400e-12, v_init=-52e-3)]), 1.0)
    # 2. A driven neuron exciting a subthreshold one through one conductance synapse (E 0 mV,
    #    τ 5 ms, 6 nS) with a 2 ms delay.
    nets["pair_exc_conductance_delay"] = (spec(
        [lif(i_tonic=250e-12), lif(i_tonic=150e-12)],
        [cond_class(0.0, 5e-3)], [syn(0, 1, 0, 6e-9, 20)]), 1.0)
    # 2b. The same pair with a current synapse (300 pA, τ 5 ms), delay 3.7 ms.
    nets["pair_exc_current_delay"] = (spec(
        [lif(i_tonic=250e-12), lif(i_tonic=150e-12)],
        [current_class(5e-3)], [syn(0, 1, 0, 300e-12, 37)]), 1.0)
    # 3. A half-centre without plasticity: the measured HCO neuron (10 nF, 1 µS, −60/−50 mV,
    #    2 ms, 15 nA), reciprocal inhibition (−80 mV, 1 µS, τ 10 ms, no delay), one neuron
    #    started 5 mV above the other. Without depression one wins for good.
    hco = dict(c=10e-9, g_leak=1e-6, e_rest=-60e-3, v_reset=-60e-3, v_th=-50e-3, t_ref=2e-3,
               i_tonic=15e-9)
    nets["half_centre_inhibitory"] = (spec(
        [lif(**hco, v_init=-55e-3), lif(**hco)], [cond_class(-80e-3, 10e-3)],
        [syn(0, 1, 0, 1e-6, 0), syn(1, 0, 0, 1e-6, 0)]), 2.0)
    # 3b. Weaker inhibition (0.1 µS) with a 1 ms delay: both neurons keep firing, interleaved.
    nets["half_centre_weak_delayed"] = (spec(
        [lif(**hco, v_init=-55e-3), lif(**hco)], [cond_class(-80e-3, 10e-3)],
        [syn(0, 1, 0, 0.1e-6, 10), syn(1, 0, 0, 0.1e-6, 10)]), 2.0)
    # 4. A 20-neuron random network: in-degree 5, 80 % excitatory (E 0 mV, 2 nS) and inhibitory
    #    (E −80 mV, 8 nS), τ 5 ms, delays 1–5 ms, drive 200–300 pA, random initial potentials.
    rng = np.random.default_rng(7)
    n, k = 20, 5
    neurons = [lif(i_tonic=float(rng.uniform(200e-12, 300e-12)),
                   v_init=float(rng.uniform(-65e-3, -50e-3))) for _ in range(n)]
    syns = []
    for post in range(n):
        for _ in range(k):
            pre = int(rng.integers(n - 1))
            pre += pre >= post
            exc = pre < int(0.8 * n)
            syns.append(syn(pre, post, 0 if exc else 1, 2e-9 if exc else 8e-9,
                            int(rng.integers(10, 51))))
    nets["random_20"] = (spec(neurons, [cond_class(0.0, 5e-3), cond_class(-80e-3, 5e-3)],
                              syns), 1.0)
    return nets


def brian_from_spec(sp, duration):
    """Runs the NetworkSpec dict `sp` in Brian2 (runtime, numpy target); spike times per
    neuron, converted to spinal's end-of-step stamp."""
    import brian2 as b2

    b2.start_scope()
    b2.prefs.codegen.target = "numpy"
    b2.defaultclock.dt = sp["dt"] * b2.second
    for nr in sp["neurons"]:
        if not (nr["spiking"] and nr["reset"] and nr["noise"] == "None" and
                nr["accommodation"] is None and nr["ahp"] is None and nr["ca"] is None):
            raise ValueError("only plain LIF neurons with reset are mapped to Brian2")
    for c in sp["classes"]:
        if c["stp"] is not None or c["volt_dep"] is not None:
            raise ValueError("plasticity and voltage dependence are not mapped to Brian2")
    terms, syn_eqs = [], []
    for c, cl in enumerate(sp["classes"]):
        if cl["kind"] == "Current":
            terms.append(f"g{c}")
            syn_eqs.append(f"dg{c}/dt = -g{c}/tau{c} : amp")
        else:
            terms.append(f"g{c}*(E{c} - v)")
            syn_eqs.append(f"dg{c}/dt = -g{c}/tau{c} : siemens")
    drive = " + ".join(["gL*(EL - v)", "Ie"] + terms)
    eqs = "\n".join([f"dv/dt = ({drive})/C : volt (unless refractory)",
                     "C : farad (constant)", "gL : siemens (constant)",
                     "EL : volt (constant)", "Ie : amp (constant)",
                     "vth : volt (constant)", "vreset : volt (constant)",
                     "tref : second (constant)"] + syn_eqs)
    ns = {}
    for c, cl in enumerate(sp["classes"]):
        ns[f"tau{c}"] = cl["tau"] * b2.second
        if cl["kind"] != "Current":
            ns[f"E{c}"] = cl["kind"]["Conductance"]["e_syn"] * b2.volt
    neurons = sp["neurons"]
    g = b2.NeuronGroup(len(neurons), eqs, threshold="v >= vth", reset="v = vreset",
                       refractory="tref", method="exponential_euler", namespace=ns)
    col = lambda key: np.array([nr[key] for nr in neurons])  # noqa: E731
    g.C = col("c") * b2.farad
    g.gL = col("g_leak") * b2.siemens
    g.EL = col("e_rest") * b2.volt
    g.Ie = col("i_tonic") * b2.amp
    g.vth = col("v_th") * b2.volt
    g.vreset = col("v_reset") * b2.volt
    # Refractory: spinal holds v for round(t_ref/dt) steps after the spike step; Brian2 counts
    # from its spike stamp one step earlier (see the module docs).
    g.tref = (np.round(col("t_ref") / sp["dt"]) + 1) * sp["dt"] * b2.second
    g.v = col("v_init") * b2.volt
    objs = [g]
    for c, cl in enumerate(sp["classes"]):
        ss = [s for s in sp["spiking"] if s["class"] == c]
        if not ss:
            continue
        unit = b2.amp if cl["kind"] == "Current" else b2.siemens
        s = b2.Synapses(g, g, "w : 1", on_pre=f"g{c}_post += w*u", namespace={"u": unit})
        s.connect(i=np.array([x["pre"] for x in ss]), j=np.array([x["post"] for x in ss]))
        s.w = np.array([x["g_max"] for x in ss])
        s.delay = np.array([x["delay_steps"] for x in ss]) * sp["dt"] * b2.second
        objs.append(s)
    mon = b2.SpikeMonitor(g)
    objs.append(mon)
    b2.Network(objs).run(duration * b2.second)
    steps = np.round(np.asarray(mon.t / b2.second) / sp["dt"]).astype(np.int64) + 1
    return trains(np.asarray(mon.i), steps, len(neurons))


def spinal_run(sp, duration, tmp, name):
    f = tmp / f"{name}.json"
    f.write_text(json.dumps(sp))
    out = tmp / f"{name}.spikes.csv"
    subprocess.run([str(peernet.example_bin("peer_spec")), str(f), "--duration", str(duration),
                    "--out", str(out)], check=True)
    a = np.loadtxt(out, delimiter=",", skiprows=1, ndmin=2)
    if a.size == 0:
        return trains(np.array([], int), np.array([], np.int64), len(sp["neurons"]))
    steps = np.round(a[:, 0] / sp["dt"]).astype(np.int64)
    return trains(a[:, 1].astype(int), steps, len(sp["neurons"]))


def trains(idx, steps, n):
    return [np.sort(steps[idx == i]) for i in range(n)]


def compare(a, b, tol_steps=1):
    """Per network: spike counts equal per neuron and every paired spike within tol_steps."""
    worst, mism, total = 0, [], 0
    for i, (x, y) in enumerate(zip(a, b)):
        total += len(x)
        if len(x) != len(y):
            mism.append(f"neuron {i}: {len(x)} vs {len(y)} spikes")
            m = min(len(x), len(y))
            x, y = x[:m], y[:m]
        if len(x):
            d = int(np.max(np.abs(x - y)))
            worst = max(worst, d)
            if d > tol_steps:
                first = int(np.argmax(np.abs(x - y) > tol_steps))
                mism.append(f"neuron {i}: spike {first} at step {x[first]} vs {y[first]}")
    return {"ok": not mism, "spikes": total, "max_diff_steps": worst, "problems": mism}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", help="run only the networks whose name contains this")
    ap.add_argument("--json", type=Path,
                    help="where the results go as JSON (default, for a full run: "
                         "benches/peers/crosscheck.json, and RESULTS.md is regenerated)")
    a = ap.parse_args()
    import brian2
    results = {}
    with tempfile.TemporaryDirectory(prefix="spinal-crosscheck-") as tmp:
        tmp = Path(tmp)
        for name, (sp, dur) in networks().items():
            if a.only and a.only not in name:
                continue
            s = spinal_run(sp, dur, tmp, name)
            b = brian_from_spec(sp, dur)
            r = compare(s, b)
            r.update(duration_s=dur, neurons=len(sp["neurons"]),
                     synapses=len(sp["spiking"]),
                     spikes_brian2=int(sum(len(x) for x in b)))
            results[name] = r
    w = max(len(k) for k in results)
    print(f"spinal kernel vs Brian2 {brian2.__version__} (exponential Euler, numpy target), "
          f"dt = {DT * 1e3} ms, tolerance 1 step")
    print(f"{'network':<{w}}  neurons  synapses  dur s  spikes spinal/Brian2  max |Δt| steps  "
          "result")
    for k, r in results.items():
        print(f"{k:<{w}}  {r['neurons']:>7}  {r['synapses']:>8}  {r['duration_s']:>5}  "
              f"{r['spikes']:>6} / {r['spikes_brian2']:<6}      {r['max_diff_steps']:>14}  "
              f"{'PASS' if r['ok'] else 'FAIL'}")
        for p in r["problems"][:5]:
            print(f"    {p}")
    out = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
           "brian2": brian2.__version__, "dt_ms": DT * 1e3, "networks": results}
    default = a.json is None and not a.only
    if a.json is not None or default:
        path = a.json or HERE / "crosscheck.json"
        path.write_text(json.dumps(out, indent=1) + "\n")
    rj = HERE / "results.json"
    if default and rj.exists():
        import compare as comparison
        (HERE / "RESULTS.md").write_text(comparison.markdown(json.loads(rj.read_text())) + "\n")
    return 0 if all(r["ok"] for r in results.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
