#!/usr/bin/env python3
"""Side-by-side peer comparison: spinal's kernel vs NEST 3 and Brian2, same networks, same run.

(a) controller size: a 40-neuron network stepped one 0.1 ms step at a time (µs per step);
    spinal's `Kernel::step` vs NEST driven by `nest.Run(0.1)` in a loop, plain and with inputs
    set / potentials read every step (what a closed-loop controller does).
(b) throughput: 10 000 LIF × 100 synapses, ~30 Hz, 2 s of network time: neuron-updates per
    second for spinal, Brian2 C++ standalone (build time apart), Brian2 runtime (Cython) and
    NEST; then 100 000 neurons once each, and 1 000 000 for spinal alone if memory allows.

Every simulator runs in a process of its own; repetitions are interleaved round-robin so that
the load of a shared machine falls on all of them alike. Results: benches/peers/results.json
and the tables in benches/peers/RESULTS.md. Run through run.sh (it builds the Rust examples).
"""

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import peernet  # noqa: E402

SEED = 1


# ---------------------------------------------------------------------------------------------
# Workers: each runs in a fresh interpreter and prints one JSON object on its last line.


def worker_nest(netdir, sim_s):
    import nest
    net = peernet.load_net(netdir)
    tb, (nodes, sr) = peernet.wall(lambda: peernet.nest_build(net))
    nest.Simulate(net["dt"] * 1e3)  # warm-up step: NEST prepares its buffers here
    before = sr.n_events
    t, _ = peernet.wall(lambda: nest.Simulate(sim_s * 1e3))
    return {"build_s": tb, "run_s": t, "spikes": int(sr.n_events - before),
            "model": nodes[0].model, "n": net["n"], "steps": round(sim_s / net["dt"])}


def worker_nest_step(netdir, steps, nin, nout):
    import nest
    net = peernet.load_net(netdir)
    nodes, sr = peernet.nest_build(net)
    dt_ms = net["dt"] * 1e3
    ie = net["neuron"]["i_tonic"] * 1e12
    ins = nodes[:nin] if nin else None
    outs = nodes[net["n"] - nout:] if nout else None
    nest.Prepare()
    for _ in range(100):
        nest.Run(dt_ms)
    before = sr.n_events
    t0 = time.perf_counter()
    sink = 0.0
    if ins is None and outs is None:
        for _ in range(steps):
            nest.Run(dt_ms)
    else:
        for s in range(steps):
            raw = (s % 1000) * 0.1
            if ins is not None:
                ins.I_e = ie + raw  # gain 1 pA per unit, as peer_net --io
            nest.Run(dt_ms)
            if outs is not None:
                sink += sum(outs.V_m)
    t = time.perf_counter() - t0
    nest.Cleanup()
    return {"run_s": t, "us_per_step": t / steps * 1e6, "steps": steps,
            "spikes": int(sr.n_events - before), "n": net["n"], "checksum": sink}


def worker_brian_runtime(netdir, sim_s):
    import brian2 as b2
    b2.prefs.codegen.target = "cython"
    b2.prefs.logging.console_log_level = "WARNING"
    net = peernet.load_net(netdir)
    tb, (objs, g, mon) = peernet.wall(lambda: peernet.brian_build(net))
    network = b2.Network(objs)
    # Warm-up step: code generation and Cython compilation (cached) happen here.
    tw, _ = peernet.wall(lambda: network.run(net["dt"] * b2.second))
    before = int(mon.num_spikes)
    t, _ = peernet.wall(lambda: network.run(sim_s * b2.second))
    return {"build_s": tb, "warmup_s": tw, "run_s": t, "spikes": int(mon.num_spikes) - before,
            "n": net["n"], "steps": round(sim_s / net["dt"])}


def worker_brian_standalone(netdir, sim_s, projdir):
    import brian2 as b2
    b2.prefs.logging.console_log_level = "WARNING"
    b2.set_device("cpp_standalone", directory=projdir, build_on_run=False)
    # The machine is shared: at most two compiler jobs.
    b2.prefs.devices.cpp_standalone.extra_make_args_unix = ["-j2"]
    net = peernet.load_net(netdir)
    objs, g, mon = peernet.brian_build(net)
    network = b2.Network(objs)
    network.run(sim_s * b2.second)
    dev = b2.get_device()
    tb, _ = peernet.wall(lambda: dev.build(directory=projdir, compile=True, run=False,
                                           with_output=False))
    tr, _ = peernet.wall(lambda: dev.run(directory=projdir, with_output=False))
    return {"build_s": tb, "make_s": dev.timers["compile"]["make"], "binary_s": tr,
            "loop_s": dev._last_run_time, "spikes": int(mon.num_spikes), "n": net["n"],
            "steps": round(sim_s / net["dt"]), "projdir": str(projdir)}


WORKERS = {"nest": worker_nest, "nest_step": worker_nest_step,
           "brian_runtime": worker_brian_runtime, "brian_standalone": worker_brian_standalone}


# ---------------------------------------------------------------------------------------------
# Driver


def call_worker(name, *args, timeout=3600):
    py = sys.executable
    cmd = [py, str(Path(__file__).resolve()), "--worker", name, *map(str, args)]
    env = dict(os.environ, PYNEST_QUIET="1", OMP_NUM_THREADS="1")
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    if p.returncode != 0:
        raise RuntimeError(f"worker {name} failed ({p.returncode}):\n{p.stderr[-3000:]}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def spinal(*args):
    p = subprocess.run([str(peernet.example_bin("peer_net")), "bench", *map(str, args)],
                       capture_output=True, text=True, check=False)
    if p.returncode != 0:
        raise RuntimeError(f"peer_net bench {' '.join(map(str, args))} failed:\n{p.stderr}")
    return json.loads(p.stdout)


def standalone_rerun(projdir):
    """Runs an already built Brian2 standalone binary again: (wall s, loop s)."""
    t0 = time.perf_counter()
    subprocess.run(["./main"], cwd=projdir, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    loop = float((Path(projdir) / "results" / "last_run_info.txt").read_text().split()[0])
    return wall, loop


def med(xs):
    return statistics.median(xs)


def load():
    return os.getloadavg()[0]


def mem_available_bytes():
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def log(msg):
    print(msg, flush=True)


def controller_size(tmp, reps, steps):
    n, k = 40, 10
    d = tmp / "net40"
    peernet.export_net(n, k, SEED, d, conductance=False)
    res = {"n": n, "k": k, "steps": steps, "reps": reps, "spinal": [], "spinal_io": [],
           "nest": [], "nest_io": [], "spinal_controller": [], "spinal_controller_io": []}
    nin, nout = 6, 12
    for r in range(reps):
        log(f"  (a) rep {r + 1}/{reps}")
        res["spinal"].append(spinal(n, k, SEED, "--steps", steps, "--reps", 1))
        res["nest"].append(call_worker("nest_step", d, steps, 0, 0))
        res["spinal_io"].append(spinal(n, k, SEED, "--steps", steps, "--reps", 1,
                                       "--io", nin, nout))
        res["nest_io"].append(call_worker("nest_step", d, steps, nin, nout))
        res["spinal_controller"].append(spinal("controller", "--steps", steps, "--reps", 1))
        res["spinal_controller_io"].append(spinal("controller", "--steps", steps, "--reps", 1,
                                                  "--io", 0, 0))
    s = {key: med([x["us_per_step"] for x in res[key]]) for key in
         ("spinal", "nest", "spinal_io", "nest_io", "spinal_controller",
          "spinal_controller_io")}
    res["median_us_per_step"] = s
    res["ratio_nest_over_spinal"] = s["nest"] / s["spinal"]
    res["ratio_nest_over_spinal_io"] = s["nest_io"] / s["spinal_io"]
    res["io"] = {"inputs_set": nin, "outputs_read": nout}
    return res


def throughput(tmp, n, k, sim_s, reps, conductance, which):
    d = tmp / f"net{n}{'c' if conductance else ''}"
    if set(which) != {"spinal"}:
        log(f"  exporting N={n} k={k} ({'conductance' if conductance else 'current'} synapses)")
        peernet.export_net(n, k, SEED, d, conductance)
    steps = round(sim_s / 1e-4)
    flags = ["--conductance"] if conductance else []
    runs = {w: [] for w in which}
    sa_proj = tmp / f"brian_sa_{n}{'c' if conductance else ''}"
    sa_build = None
    for r in range(reps):
        for w in which:
            log(f"  N={n} rep {r + 1}/{reps}: {w} (load {load():.1f})")
            l0 = load()
            if w == "spinal":
                x = spinal(n, k, SEED, "--steps", steps, "--reps", 1, *flags)
                x = {"run_s": x["median_run_s"], "build_s": x["build_s"], "spikes": x["spikes"],
                     "synapse_bytes": x["synapse_bytes"]}
            elif w == "nest":
                x = call_worker("nest", d, sim_s)
            elif w == "brian_runtime":
                x = call_worker("brian_runtime", d, sim_s)
            elif w == "brian_standalone":
                if sa_build is None:
                    if sa_proj.exists():
                        shutil.rmtree(sa_proj)
                    sa_build = call_worker("brian_standalone", d, sim_s, sa_proj)
                    x = {"run_s": sa_build["loop_s"], "binary_s": sa_build["binary_s"],
                         "spikes": sa_build["spikes"]}
                else:
                    wall, loop = standalone_rerun(sa_proj)
                    x = {"run_s": loop, "binary_s": wall, "spikes": sa_build["spikes"]}
            x["load"] = [l0, load()]
            runs[w].append(x)
    out = {"n": n, "k": k, "sim_s": sim_s, "steps": steps, "reps": reps,
           "synapses": "conductance" if conductance else "current", "runs": runs}
    summary = {}
    for w in which:
        rs = runs[w]
        m = med([x["run_s"] for x in rs])
        s = {"median_run_s": m, "neuron_updates_per_s": n * steps / m,
             "rate_hz": med([x["spikes"] for x in rs]) / (n * sim_s)}
        if w == "brian_standalone":
            s["median_binary_s"] = med([x["binary_s"] for x in rs])
            s["binary_neuron_updates_per_s"] = n * steps / s["median_binary_s"]
            s["build_s"] = sa_build["build_s"]
            s["make_s"] = sa_build["make_s"]
        summary[w] = s
    if "spinal" in summary:
        sp = summary["spinal"]["neuron_updates_per_s"]
        for w in which:
            if w != "spinal":
                summary[w]["spinal_speedup"] = sp / summary[w]["neuron_updates_per_s"]
        if "brian_standalone" in summary:
            summary["brian_standalone"]["spinal_speedup_vs_binary_wall"] = (
                sp / summary["brian_standalone"]["binary_neuron_updates_per_s"])
    out["summary"] = summary
    shutil.rmtree(d, ignore_errors=True)
    return out


def fmt(x):
    return f"{x:.2e}"


def markdown(results):
    L = []
    meta = results["meta"]
    L.append("# Peer comparison: results\n")
    L.append(f"Measured {meta['date']} on {meta['machine']} ({meta['cpus']} CPUs, shared; load "
             f"average {meta['load_start']:.1f} at the start, {meta['load_end']:.1f} at the end). "
             f"{meta['versions']}. One thread everywhere. Medians over the repetitions shown; "
             "repetitions interleaved round-robin across simulators. Generated by "
             "`benches/peers/compare.py`; see README.md for what is compared and the caveats.\n")
    a = results.get("controller")
    if a:
        s = a["median_us_per_step"]
        L.append(f"## (a) Controller size: {a['n']} neurons × {a['k']} synapses, dt 0.1 ms, "
                 f"{a['steps']} steps, {a['reps']} repetitions\n")
        L.append("| run | spinal µs/step | NEST µs/step (`Run(0.1)` loop) | NEST / spinal |")
        L.append("|---|---|---|---|")
        L.append(f"| step only | {s['spinal']:.3f} | {s['nest']:.2f} | "
                 f"{a['ratio_nest_over_spinal']:.0f}× |")
        L.append(f"| step + set {a['io']['inputs_set']} inputs + read {a['io']['outputs_read']} "
                 f"potentials | {s['spinal_io']:.3f} | {s['nest_io']:.2f} | "
                 f"{a['ratio_nest_over_spinal_io']:.0f}× |")
        L.append(f"\nspinal on `bench_networks::controller_network()` (40 neurons, 82 synapses, "
                 f"depressing synapses, 6 sigmoid inputs, 12 outputs): "
                 f"{s['spinal_controller']:.3f} µs/step; setting its 6 inputs and reading its 12 "
                 f"outputs every step: {s['spinal_controller_io']:.3f} µs/step.\n")
    for key, title in (("t10k", "10 000 neurons"), ("t10k_cond", "10 000 neurons"),
                       ("t100k", "100 000 neurons"), ("t1m", "1 000 000 neurons")):
        t = results.get(key)
        if not t:
            continue
        L.append(f"## (b) Throughput: {title} × {t['k']} synapses ({t['synapses']} synapses), "
                 f"{t['sim_s']} s of network time, {t['reps']} repetition(s)\n")
        L.append("| simulator | run s (median) | neuron-updates/s | rate Hz | spinal speed-up |")
        L.append("|---|---|---|---|---|")
        names = {"spinal": "spinal", "brian_standalone": "Brian2 C++ standalone (loop)",
                 "brian_runtime": "Brian2 runtime (Cython)", "nest": "NEST 3"}
        for w, s in t["summary"].items():
            sp = f"{s['spinal_speedup']:.1f}×" if "spinal_speedup" in s else "—"
            L.append(f"| {names[w]} | {s['median_run_s']:.3f} | {fmt(s['neuron_updates_per_s'])}"
                     f" | {s['rate_hz']:.1f} | {sp} |")
            if w == "brian_standalone":
                L.append(f"| Brian2 C++ standalone (whole binary, setup included) | "
                         f"{s['median_binary_s']:.3f} | "
                         f"{fmt(s['binary_neuron_updates_per_s'])} | | "
                         f"{s['spinal_speedup_vs_binary_wall']:.1f}× |")
        sa = t["summary"].get("brian_standalone")
        if sa:
            L.append(f"\nBrian2 standalone build (code generation + compile): {sa['build_s']:.1f} s"
                     f" (of which `make` {sa['make_s']:.1f} s).")
        sp = t["summary"].get("spinal")
        if sp and t["runs"]["spinal"][0].get("build_s") is not None:
            L.append(f"spinal kernel construction (CSR, rings): "
                     f"{t['runs']['spinal'][0]['build_s']:.3f} s; synapse tables "
                     f"{t['runs']['spinal'][0]['synapse_bytes'] / 2**20:.0f} MiB.")
        L.append("")
    if results.get("skipped"):
        L.append("Not run: " + "; ".join(results["skipped"]) + ".\n")
    return "\n".join(L)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reps", type=int, default=3, help="repetitions (≥ 3 for medians)")
    ap.add_argument("--quick", action="store_true",
                    help="small sizes, to check the pipeline (results not written)")
    ap.add_argument("--no-large", action="store_true", help="skip the 100k and 1M runs")
    ap.add_argument("--no-conductance", action="store_true",
                    help="skip the 10k run with conductance synapses")
    ap.add_argument("--out", type=Path, default=HERE, help="where results.json/RESULTS.md go")
    ap.add_argument("--worker", nargs="+", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.worker:
        name, *args = a.worker
        f = WORKERS[name]
        conv = [int(x) if x.isdigit() else (float(x) if x.replace(".", "", 1).isdigit() else x)
                for x in args]
        print(json.dumps(f(*conv)))
        return 0

    import brian2
    import nest
    versions = (f"spinal-kernel (release), NEST {nest.__version__}, Brian2 {brian2.__version__},"
                f" numpy {__import__('numpy').__version__}, Python {platform.python_version()}")
    results = {"meta": {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                        "machine": f"{platform.machine()} {platform.processor() or ''}".strip(),
                        "cpus": os.cpu_count(), "load_start": load(), "versions": versions,
                        "seed": SEED},
               "skipped": []}
    all4 = ["spinal", "brian_standalone", "brian_runtime", "nest"]
    with tempfile.TemporaryDirectory(prefix="spinal-peers-") as tmp:
        tmp = Path(tmp)
        if a.quick:
            log("(a) controller size")
            results["controller"] = controller_size(tmp, 1, 2000)
            log("(b) throughput, quick")
            results["t10k"] = throughput(tmp, 1000, 100, 0.2, 1, False, all4)
        else:
            log("(a) controller size")
            results["controller"] = controller_size(tmp, a.reps, 20000)
            log("(b) throughput 10k")
            results["t10k"] = throughput(tmp, 10000, 100, 2.0, a.reps, False, all4)
            if not a.no_conductance:
                results["t10k_cond"] = throughput(tmp, 10000, 100, 2.0, a.reps, True, all4)
            if not a.no_large:
                log("(b) scaling 100k (once)")
                results["t100k"] = throughput(tmp, 100000, 100, 1.0, 1, False, all4)
                # 1M × 100: ~2.4 GB of spec plus ~1.6 GB of tables and 0.4 GB of rings.
                if mem_available_bytes() > 10 * 2**30:
                    log("(b) scaling 1M, spinal alone (once)")
                    results["t1m"] = throughput(tmp, 1000000, 100, 1.0, 1, False, ["spinal"])
                else:
                    results["skipped"].append("1M neurons (less than 10 GiB of memory free)")
    results["meta"]["load_end"] = load()
    text = json.dumps(results, indent=1)
    md = markdown(results)
    if a.quick:
        print(md)
    else:
        (a.out / "results.json").write_text(text + "\n")
        (a.out / "RESULTS.md").write_text(md + "\n")
        print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
