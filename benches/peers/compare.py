#!/usr/bin/env python3
"""Side-by-side peer comparison: spinal's kernel vs NEST 3 and Brian2, same networks, same run.

(a) controller size: a 40-neuron network stepped one 0.1 ms step at a time (µs per step);
    spinal's `Kernel::step` vs NEST driven by `nest.Run(0.1)` in a loop, plain and with inputs
    set / potentials read every step (what a closed-loop controller does).
(b) throughput: 10 000 LIF × 100 synapses, ~30 Hz, 2 s of network time: neuron-updates per
    second for spinal, Brian2 C++ standalone (build time apart), Brian2 runtime (Cython) and
    NEST; then 100 000 neurons once each (0.5 s), and 1 000 000 for spinal alone (0.05 s) if
    memory allows.

Every simulator runs in a process of its own; repetitions are interleaved round-robin so that
the load of a shared machine falls on all of them alike. Results: benches/peers/results.json
and the tables in benches/peers/RESULTS.md. Run through run.sh (it builds the Rust examples).
"""

import argparse
import json
import os
import platform
import resource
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
    c0 = time.process_time()
    t, _ = peernet.wall(lambda: nest.Simulate(sim_s * 1e3))
    cpu = time.process_time() - c0
    return {"build_s": tb, "run_s": t, "cpu_s": cpu, "spikes": int(sr.n_events - before),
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
    c0 = time.process_time()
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
    cpu = time.process_time() - c0
    nest.Cleanup()
    return {"run_s": t, "us_per_step": t / steps * 1e6, "cpu_s": cpu,
            "cpu_us_per_step": cpu / steps * 1e6, "steps": steps,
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
    c0 = time.process_time()
    t, _ = peernet.wall(lambda: network.run(sim_s * b2.second))
    cpu = time.process_time() - c0
    return {"build_s": tb, "warmup_s": tw, "run_s": t, "cpu_s": cpu,
            "spikes": int(mon.num_spikes) - before,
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
    c0 = children_cpu()
    tr, _ = peernet.wall(lambda: dev.run(directory=projdir, with_output=False))
    return {"build_s": tb, "make_s": dev.timers["compile"]["make"], "binary_s": tr,
            "binary_cpu_s": children_cpu() - c0, "loop_cpu_s": dev._last_run_time, "spikes": int(mon.num_spikes), "n": net["n"],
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


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def standalone_rerun(projdir):
    """Runs an already built Brian2 standalone binary again: (wall s, CPU s, loop CPU s)."""
    c0 = children_cpu()
    t0 = time.perf_counter()
    subprocess.run(["./main"], cwd=projdir, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    cpu = children_cpu() - c0
    # The binary's own timing of its main loop: std::clock(), i.e. process CPU time.
    loop = float((Path(projdir) / "results" / "last_run_info.txt").read_text().split()[0])
    return wall, cpu, loop


def med(xs):
    return statistics.median(xs)


def div(a, b):
    # A CPU time below the clock's resolution reads 0: no figure rather than infinity.
    return a / b if b > 0 else float("nan")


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
    nin, nout = 6, 12
    # spinal's CPU time comes from /proc/thread-self/schedstat, which advances in scheduler
    # ticks (a few ms): spinal runs 10× the steps NEST does, so that a run is ≥ 0.1 s of CPU
    # (10⁶ steps: at ~0.16 µs per step, 2×10⁵ steps were only ~30 ms).
    # PyNEST's per-call cost makes its loop with inputs/outputs ~100× slower per step again:
    # fewer steps there keep the run short (per-step figures are what is compared).
    io_steps = max(steps // 100, 100)
    nest_steps = max(steps // 10, 100)
    keys = ("spinal", "nest", "spinal_io", "nest_io", "spinal_controller", "spinal_controller_io")
    res = {"n": n, "k": k, "steps": steps, "steps_nest": nest_steps, "io_steps_nest": io_steps,
           "reps": reps,
           "io": {"inputs_set": nin, "outputs_read": nout}, **{key: [] for key in keys}}
    for r in range(reps):
        log(f"  (a) rep {r + 1}/{reps} (load {load():.1f})")
        res["spinal"].append(spinal(n, k, SEED, "--steps", steps, "--reps", 1))
        res["nest"].append(call_worker("nest_step", d, nest_steps, 0, 0))
        res["spinal_io"].append(spinal(n, k, SEED, "--steps", steps, "--reps", 1,
                                       "--io", nin, nout))
        res["nest_io"].append(call_worker("nest_step", d, io_steps, nin, nout))
        res["spinal_controller"].append(spinal("controller", "--steps", steps, "--reps", 1))
        # --io 0 0 on the controller network: its own 6 inputs and 12 outputs.
        res["spinal_controller_io"].append(spinal("controller", "--steps", steps, "--reps", 1,
                                                  "--io", 0, 0))
    res["median_cpu_us_per_step"] = {key: med([x["cpu_us_per_step"] for x in res[key]])
                                     for key in keys}
    res["median_wall_us_per_step"] = {key: med([x["us_per_step"] for x in res[key]])
                                      for key in keys}
    c, w = res["median_cpu_us_per_step"], res["median_wall_us_per_step"]
    res["ratio_nest_over_spinal_cpu"] = div(c["nest"], c["spinal"])
    res["ratio_nest_over_spinal_io_cpu"] = div(c["nest_io"], c["spinal_io"])
    res["ratio_nest_over_spinal_wall"] = div(w["nest"], w["spinal"])
    res["ratio_nest_over_spinal_io_wall"] = div(w["nest_io"], w["spinal_io"])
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
                x = {"run_s": x["median_run_s"], "cpu_s": x["median_cpu_s"],
                     "build_s": x["build_s"], "spikes": x["spikes"],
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
                    x = {"run_s": sa_build["binary_s"], "cpu_s": sa_build["loop_cpu_s"],
                         "binary_cpu_s": sa_build["binary_cpu_s"], "spikes": sa_build["spikes"]}
                else:
                    wall, cpu, loop = standalone_rerun(sa_proj)
                    x = {"run_s": wall, "cpu_s": loop, "binary_cpu_s": cpu,
                         "spikes": sa_build["spikes"]}
            x["load"] = [l0, load()]
            runs[w].append(x)
    out = {"n": n, "k": k, "sim_s": sim_s, "steps": steps, "reps": reps,
           "synapses": "conductance" if conductance else "current", "runs": runs}
    summary = {}
    updates = n * steps
    for w in which:
        rs = runs[w]
        c, t = med([x["cpu_s"] for x in rs]), med([x["run_s"] for x in rs])
        s = {"median_cpu_s": c, "median_wall_s": t, "updates_per_cpu_s": div(updates, c),
             "updates_per_wall_s": div(updates, t),
             "rate_hz": med([x["spikes"] for x in rs]) / (n * sim_s)}
        if w == "brian_standalone":
            s["median_binary_cpu_s"] = med([x["binary_cpu_s"] for x in rs])
            s["binary_updates_per_cpu_s"] = div(updates, s["median_binary_cpu_s"])
            s["build_s"] = sa_build["build_s"]
            s["make_s"] = sa_build["make_s"]
        summary[w] = s
    if "spinal" in summary:
        sp = summary["spinal"]
        for w in which:
            if w != "spinal":
                summary[w]["spinal_speedup_cpu"] = div(sp["updates_per_cpu_s"],summary[w]["updates_per_cpu_s"])
                summary[w]["spinal_speedup_wall"] = div(sp["updates_per_wall_s"],summary[w]["updates_per_wall_s"])
        if "brian_standalone" in summary:
            b = summary["brian_standalone"]
            b["spinal_speedup_vs_binary_cpu"] = div(sp["updates_per_cpu_s"],b["binary_updates_per_cpu_s"])
    out["summary"] = summary
    shutil.rmtree(d, ignore_errors=True)
    return out


def fmt(x):
    return f"{x:.2e}"


NAMES = {"spinal": "spinal", "brian_standalone": "Brian2 C++ standalone (main loop)",
         "brian_runtime": "Brian2 runtime (Cython)", "nest": "NEST 3"}


def markdown(results):
    L = ["# Peer comparison: results\n"]
    L.append("Generated by `benches/peers/compare.py` (README.md: what is compared, caveats). "
             "One thread everywhere; medians over the repetitions shown, repetitions interleaved "
             "round-robin across simulators. **CPU time** is the primary measure: the machine "
             "(2 cores) was shared with many other processes (load average shown), so wall "
             "time mostly measured the scheduler; wall-time figures are given alongside.\n")
    for key in SECTIONS:
        if key not in results:
            continue
        r = results[key]
        m = r["meta"]
        when = (f"Measured {m['date']}, {m['cpus']} CPUs, load average {m['load_start']:.1f} → "
                f"{m['load_end']:.1f}; {m['versions']}.")
        if key == "controller":
            c, w = r["median_cpu_us_per_step"], r["median_wall_us_per_step"]
            L.append(f"## (a) Controller size: {r['n']} neurons × {r['k']} synapses each, "
                     f"dt 0.1 ms, stepped one step at a time\n")
            L.append(when + f" Steps per run: spinal {r['steps']}, NEST {r['steps_nest']} "
                     f"(with inputs/outputs {r['io_steps_nest']}); {r['reps']} repetitions.\n")
            L.append("| per step | spinal µs CPU (wall) | NEST `Run(0.1)` loop µs CPU (wall) |"
                     " NEST / spinal, CPU (wall) |")
            L.append("|---|---|---|---|")
            L.append(f"| step only | {c['spinal']:.2f} ({w['spinal']:.2f}) | {c['nest']:.2f} "
                     f"({w['nest']:.2f}) | {r['ratio_nest_over_spinal_cpu']:.1f}× "
                     f"({r['ratio_nest_over_spinal_wall']:.1f}×) |")
            L.append(f"| step + set {r['io']['inputs_set']} inputs + read "
                     f"{r['io']['outputs_read']} potentials | {c['spinal_io']:.2f} "
                     f"({w['spinal_io']:.2f}) | {c['nest_io']:.1f} ({w['nest_io']:.1f}) | "
                     f"{r['ratio_nest_over_spinal_io_cpu']:.0f}× "
                     f"({r['ratio_nest_over_spinal_io_wall']:.0f}×) |")
            L.append(f"\nspinal on `bench_networks::controller_network()` (40 neurons, 82 "
                     f"synapses, depressing synapses): {c['spinal_controller']:.2f} µs CPU per "
                     f"step; with its 6 sigmoid inputs set and 12 outputs read every step: "
                     f"{c['spinal_controller_io']:.2f} µs.\n")
            continue
        L.append(f"## (b) Throughput: {r['n']:,} neurons × {r['k']} synapses "
                 f"({r['synapses']} synapses), {r['sim_s']} s of network time\n")
        L.append(when + f" {r['reps']} repetition(s).\n")
        L.append("| simulator | CPU s | neuron-updates per CPU s | wall s | "
                 "neuron-updates per wall s | rate Hz | spinal speed-up, CPU (wall) |")
        L.append("|---|---|---|---|---|---|---|")
        for w, s in r["summary"].items():
            sp = (f"{s['spinal_speedup_cpu']:.1f}× ({s['spinal_speedup_wall']:.1f}×)"
                  if "spinal_speedup_cpu" in s else "—")
            L.append(f"| {NAMES[w]} | {s['median_cpu_s']:.2f} | {fmt(s['updates_per_cpu_s'])} | "
                     f"{s['median_wall_s']:.2f} | {fmt(s['updates_per_wall_s'])} | "
                     f"{s['rate_hz']:.1f} | {sp} |")
            if w == "brian_standalone":
                sv = s.get("spinal_speedup_vs_binary_cpu")
                L.append(f"| Brian2 C++ standalone (whole binary, setup included) | "
                         f"{s['median_binary_cpu_s']:.2f} | "
                         f"{fmt(s['binary_updates_per_cpu_s'])} | | | | "
                         f"{'' if sv is None else f'{sv:.1f}×'} |")
        sa = r["summary"].get("brian_standalone")
        if sa:
            L.append(f"\nBrian2 standalone build (code generation + compile, wall, make -j2): "
                     f"{sa['build_s']:.0f} s (of which `make` {sa['make_s']:.0f} s).")
        sp = r["runs"].get("spinal")
        if sp:
            L.append(f"spinal kernel construction (CSR, rings): {sp[0]['build_s']:.2f} s wall; "
                     f"synapse tables + delay rings {sp[0]['synapse_bytes'] / 2**20:.0f} MiB.")
        L.append("")
    if results.get("skipped"):
        L.append("Not run: " + "; ".join(results["skipped"]) + ".\n")
    L.append(crosscheck_markdown())
    L.append(history_markdown())
    return "\n".join(L)


def crosscheck_markdown():
    """The table of the last `crosscheck.py` run (crosscheck.json), if there is one."""
    f = HERE / "crosscheck.json"
    if not f.exists():
        return ""
    x = json.loads(f.read_text())
    L = ["## Cross-check: spinal vs Brian2, spike times\n",
         f"Measured {x['date']}; Brian2 {x['brian2']}, dt {x['dt_ms']} ms, tolerance 1 step; "
         "`benches/peers/crosscheck.py` (README.md: networks and semantics).\n",
         "| network | neurons | synapses | s | spikes spinal | spikes Brian2 | max Δt (steps) |"
         " result |",
         "|---|---|---|---|---|---|---|---|"]
    for name, r in x["networks"].items():
        L.append(f"| `{name}` | {r['neurons']} | {r['synapses']} | {r['duration_s']} | "
                 f"{r['spikes']} | {r['spikes_brian2']} | {r['max_diff_steps']} | "
                 f"{'PASS' if r['ok'] else 'FAIL'} |")
    L.append("")
    return "\n".join(L)


def history_markdown():
    """Earlier recorded runs (history.md, kept by hand), appended after the current tables."""
    f = HERE / "history.md"
    return f.read_text().rstrip() + "\n" if f.exists() else ""


SECTIONS = ("controller", "t10k", "t10k_cond", "t100k", "t1m")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reps", type=int, default=3, help="repetitions (≥ 3 for medians)")
    ap.add_argument("--reps-large", type=int, default=1,
                    help="repetitions of the 100k section (default 1: it is long)")
    ap.add_argument("--quick", action="store_true",
                    help="small sizes, to check the pipeline (results not written)")
    ap.add_argument("--sections", default="controller,t10k,t100k,t1m",
                    help=f"comma-separated subset of {','.join(SECTIONS)}; results of other "
                         "sections already in results.json are kept")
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
    sections = [s for s in a.sections.split(",") if s]
    bad = [s for s in sections if s not in SECTIONS]
    if bad:
        ap.error(f"unknown section(s) {bad}; choose from {SECTIONS}")

    import brian2
    import nest
    versions = (f"spinal-kernel (release), NEST {nest.__version__}, Brian2 {brian2.__version__},"
                f" numpy {__import__('numpy').__version__}, Python {platform.python_version()}")
    rj = a.out / "results.json"
    results = json.loads(rj.read_text()) if rj.exists() and not a.quick else {}
    results["skipped"] = []
    all4 = ["spinal", "brian_standalone", "brian_runtime", "nest"]

    def meta():
        return {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                "cpus": os.cpu_count(), "load_start": load(), "versions": versions,
                "seed": SEED}

    def save():
        if not a.quick:
            rj.write_text(json.dumps(results, indent=1) + "\n")
            (a.out / "RESULTS.md").write_text(markdown(results) + "\n")

    plan = {
        "controller": lambda t: controller_size(t, a.reps, 1000000),
        "t10k": lambda t: throughput(t, 10000, 100, 2.0, a.reps, False, all4),
        "t10k_cond": lambda t: throughput(t, 10000, 100, 2.0, a.reps, True, all4),
        "t100k": lambda t: throughput(t, 100000, 100, 0.5, a.reps_large, False, all4),
        "t1m": lambda t: throughput(t, 1000000, 100, 0.05, 1, False, ["spinal"]),
    }
    if a.quick:
        plan = {"controller": lambda t: controller_size(t, 1, 20000),
                "t10k": lambda t: throughput(t, 1000, 100, 0.2, 1, False, all4)}
        sections = list(plan)
    with tempfile.TemporaryDirectory(prefix="spinal-peers-") as tmp:
        for sec in sections:
            # 1M × 100: ~2.4 GB of spec while building, ~1.6 GB of tables, 0.4 GB of rings.
            if sec == "t1m" and mem_available_bytes() < 10 * 2**30:
                results["skipped"].append("1M neurons (less than 10 GiB of memory free)")
                continue
            log(f"== {sec}")
            m = meta()
            r = plan[sec](Path(tmp))
            m["load_end"] = load()
            r["meta"] = m
            results[sec] = r
            save()
    print(markdown(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
