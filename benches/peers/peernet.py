"""Shared pieces of the peer comparison: loading the exported network, building it in NEST and
Brian2, timing helpers.

The network is generated once, by the kernel's own generator
(`spinal_kernel::bench_networks::random_network[_conductance]`), and written by
`peer_net export` as raw columns (see crates/kernel/examples/peer_net.rs). Every simulator here
loads those columns, so all of them simulate the same neurons, sources, weights, delays and
initial potentials.

Semantics that differ between the simulators, and how they are mapped:

- Spike time. spinal and NEST stamp a spike at the end of the step in which the threshold was
  reached, (s+1)·dt; Brian2 stamps it at the start, s·dt.
- Refractory period. spinal holds v at reset for round(t_ref/dt) whole steps after the spike
  step. Brian2's `refractory` counts from its own spike stamp (one step earlier), so
  `refractory = t_ref + dt` gives the same 20 held steps.
- Synaptic events. In all three, a spike fired in step s with delay d steps changes the
  postsynaptic conductance/current that the membrane update of step s + d + 1 uses.
- Threshold: spinal fires at v >= theta; Brian2 is given `v >= v_th`; NEST uses `V_m >= V_th`.
"""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent


def target_dir():
    return Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))


def example_bin(name):
    p = target_dir() / "release" / "examples" / name
    if not p.exists():
        sys.exit(f"{p} not found: build it with "
                 f"`cargo build --release -p spinal-kernel --example {name}` (run.sh does)")
    return p


def load_net(d):
    """The network written by `peer_net export` in directory d, as numpy arrays (SI units)."""
    d = Path(d)
    h = json.loads((d / "net.json").read_text())
    net = dict(h)
    net["v_init"] = np.fromfile(d / "v_init.f64", dtype="<f8")
    net["pre"] = np.fromfile(d / "pre.u32", dtype="<u4")
    net["post"] = np.fromfile(d / "post.u32", dtype="<u4")
    net["cls"] = np.fromfile(d / "class.u8", dtype="u1")
    net["weight"] = np.fromfile(d / "weight.f64", dtype="<f8")
    net["delay"] = np.fromfile(d / "delay.u16", dtype="<u2")
    m = h["synapses"]
    for k in ("pre", "post", "cls", "weight", "delay"):
        if len(net[k]) != m:
            raise ValueError(f"{d}: column {k} has {len(net[k])} rows, net.json says {m}")
    if len(net["v_init"]) != h["n"]:
        raise ValueError(f"{d}: v_init has {len(net['v_init'])} rows, net.json says {h['n']}")
    return net


def export_net(n, k, seed, d, conductance):
    args = [str(example_bin("peer_net")), "export", str(n), str(k), str(seed), str(d)]
    if conductance:
        args.append("--conductance")
    subprocess.run(args, check=True)


# ---------------------------------------------------------------------------------------------
# NEST


def nest_build(net, record=True):
    """Builds `net` in a fresh NEST kernel (one thread, dt from the net). Returns (nodes, sr)."""
    os.environ.setdefault("PYNEST_QUIET", "1")
    import nest

    nest.set_verbosity("M_ERROR")
    nest.ResetKernel()
    nest.SetKernelStatus({"resolution": net["dt"] * 1e3, "local_num_threads": 1,
                          "print_time": False})
    p = net["neuron"]
    cond = net["classes"][0]["kind"] == "conductance"
    common = {
        "C_m": p["c"] * 1e12, "E_L": p["e_rest"] * 1e3, "V_th": p["v_th"] * 1e3,
        "V_reset": p["v_reset"] * 1e3, "t_ref": p["t_ref"] * 1e3, "I_e": p["i_tonic"] * 1e12,
    }
    if cond:
        # iaf_cond_exp: C dV/dt = g_L (E_L − V) + g_ex (E_ex − V) + g_in (E_in − V) + I_e.
        exc = [c for c in net["classes"] if c["e_syn"] > -30e-3]
        inh = [c for c in net["classes"] if c["e_syn"] <= -30e-3]
        if len(exc) != 1 or len(inh) != 1 or len(net["classes"]) != 2:
            raise ValueError("NEST mapping expects one excitatory and one inhibitory class")
        nodes = nest.Create("iaf_cond_exp", net["n"], params=dict(
            common, g_L=p["g_leak"] * 1e9, E_ex=exc[0]["e_syn"] * 1e3,
            E_in=inh[0]["e_syn"] * 1e3, tau_syn_ex=exc[0]["tau"] * 1e3,
            tau_syn_in=inh[0]["tau"] * 1e3))
        is_inh = np.array([c["kind"] == "conductance" and c["e_syn"] <= -30e-3
                           for c in net["classes"]])[net["cls"]]
        # NEST: the sign of the weight picks the receptor (negative: inhibitory), in nS.
        w = np.where(is_inh, -net["weight"], net["weight"]) * 1e9
    else:
        if len(net["classes"]) != 1:
            raise ValueError("NEST mapping expects one current class")
        tau = net["classes"][0]["tau"] * 1e3
        nodes = nest.Create("iaf_psc_exp", net["n"], params=dict(
            common, tau_m=p["c"] / p["g_leak"] * 1e3, tau_syn_ex=tau, tau_syn_in=tau))
        w = net["weight"] * 1e12  # pA, signed
    nodes.V_m = net["v_init"] * 1e3
    first = nodes[0].global_id
    nest.Connect(net["pre"].astype(np.int64) + first, net["post"].astype(np.int64) + first,
                 conn_spec="one_to_one",
                 syn_spec={"synapse_model": "static_synapse", "weight": w,
                           "delay": net["delay"].astype(np.float64) * net["dt"] * 1e3})
    sr = None
    if record:
        sr = nest.Create("spike_recorder")
        nest.Connect(nodes, sr)
    return nodes, sr


# ---------------------------------------------------------------------------------------------
# Brian2


def brian_build(net, method=None, record=True):
    """Builds `net` as Brian2 objects (on the current device). Returns (objects, group, mon).

    Current synapses: `method='exact'` unless given (the equations are linear). Conductance
    synapses: exponential Euler (v is linear in itself with the conductances held over the
    step, which is also the kernel's scheme; 'exact' does not apply to the bilinear system).
    """
    import brian2 as b2

    p = net["neuron"]
    dt = net["dt"]
    cond = net["classes"][0]["kind"] == "conductance"
    ns = {"C": p["c"] * b2.farad, "gL": p["g_leak"] * b2.siemens,
          "EL": p["e_rest"] * b2.volt, "Ie": p["i_tonic"] * b2.amp,
          "vth": p["v_th"] * b2.volt, "vreset": p["v_reset"] * b2.volt}
    terms, syn_eqs = [], []
    for c, cl in enumerate(net["classes"]):
        ns[f"tau{c}"] = cl["tau"] * b2.second
        if cl["kind"] == "conductance":
            ns[f"E{c}"] = cl["e_syn"] * b2.volt
            terms.append(f"g{c}*(E{c} - v)")
            syn_eqs.append(f"dg{c}/dt = -g{c}/tau{c} : siemens")
        else:
            terms.append(f"g{c}")
            syn_eqs.append(f"dg{c}/dt = -g{c}/tau{c} : amp")
    eqs = ("dv/dt = (gL*(EL - v) + Ie + " + " + ".join(terms) + ")/C : volt (unless refractory)\n"
           + "\n".join(syn_eqs))
    if method is None:
        method = "exponential_euler" if cond else "exact"
    g = b2.NeuronGroup(net["n"], eqs, threshold="v >= vth", reset="v = vreset",
                       refractory=(p["t_ref"] + dt) * b2.second, method=method, namespace=ns,
                       dt=dt * b2.second, name="neurons")
    g.v = net["v_init"] * b2.volt
    objs = [g]
    unit = b2.siemens if cond else b2.amp
    for c in range(len(net["classes"])):
        sel = net["cls"] == c
        if not sel.any():
            continue
        s = b2.Synapses(g, g, "w : 1", on_pre=f"g{c}_post += w*unit{c}", namespace={f"unit{c}": unit},
                        dt=dt * b2.second, name=f"syn{c}")
        s.connect(i=net["pre"][sel].astype(np.int32), j=net["post"][sel].astype(np.int32))
        s.w = net["weight"][sel]
        s.delay = net["delay"][sel].astype(np.float64) * dt * b2.second
        objs.append(s)
    mon = None
    if record:
        mon = b2.SpikeMonitor(g, record=False, name="spikes")
        objs.append(mon)
    return objs, g, mon


def wall(f):
    t = time.perf_counter()
    r = f()
    return time.perf_counter() - t, r
