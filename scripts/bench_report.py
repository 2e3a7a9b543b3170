#!/usr/bin/env python3
"""Writes docs/benchmarks.md from the JSON of the bench binaries (scripts/bench), and the README's
table between its <!-- bench:begin --> and <!-- bench:end --> markers.

Usage: bench_report.py RESULTS_DIR DOC_MD README_MD
"""
import datetime
import json
import pathlib
import platform
import re
import subprocess
import sys


def load(results_dir):
    runs, context = {}, {}
    for f in sorted(pathlib.Path(results_dir).glob("bench_*.json")):
        data = json.loads(f.read_text())
        context = data.get("context", context)
        for b in data.get("benchmarks", []):
            if b.get("run_type", "iteration") == "iteration":
                runs[b["name"]] = b
    return runs, context


SCALE = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def ns(run):
    # A benchmark of several threads, or of waiting, is timed by the wall clock (UseRealTime).
    key = "real_time" if "/real_time" in run["name"] else "cpu_time"
    return run[key] * SCALE[run.get("time_unit", "ns")]


def show_ns(value):
    if value < 1e3:
        return f"{value:.3g} ns"
    if value < 1e6:
        return f"{value / 1e3:.3g} µs"
    if value < 1e9:
        return f"{value / 1e6:.3g} ms"
    return f"{value / 1e9:.3g} s"


class Table:
    """Rows of (what, here, peer, thesis); a missing benchmark makes its row say so."""

    def __init__(self, runs):
        self.runs, self.rows, self.missing = runs, [], []

    def get(self, name):
        run = self.runs.get(name)
        if run is None:
            self.missing.append(name)
        return run

    def time(self, what, name, peer=None, peer_label="", thesis=""):
        ours = self.get(name)
        here = show_ns(ns(ours)) if ours else "not run"
        other = ""
        if peer:
            theirs = self.get(peer)
            if theirs and ours:
                other = f"{peer_label} {show_ns(ns(theirs))} ({ns(theirs) / ns(ours):.1f}×)"
        self.rows.append((what, here, other, thesis))

    def span(self, what, names, thesis=""):
        runs = [self.get(n) for n in names]
        values = [ns(r) for r in runs if r]
        here = f"{show_ns(min(values))} – {show_ns(max(values))}" if values else "not run"
        self.rows.append((what, here, "", thesis))

    def counters(self, what, name, keys, unit, thesis="", digits=".0f"):
        """keys: counter names, shown without a _us suffix, or (label, counter name) pairs."""
        run = self.get(name)
        pairs = [k if isinstance(k, tuple) else (k.removesuffix("_us"), k) for k in keys]
        suffix = f" {unit}" if unit else ""
        here = ", ".join(f"{label} {run[k]:{digits}}{suffix}" for label, k in pairs if k in run) if run else "not run"
        self.rows.append((what, here, "", thesis))

    def simulation(self, what, name, thesis=""):
        run = self.get(name)
        here = f"{show_ns(ns(run))}, {run['realtime_x']:.0f}× real time" if run else "not run"
        self.rows.append((what, here, "", thesis))

    def markdown(self):
        lines = ["| | here | peer, same process | thesis (3.5.6, Table 2.1) |", "|---|---|---|---|"]
        lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in self.rows]
        return "\n".join(lines)


def summary(runs):
    t = Table(runs)
    t.time("minimum-time interception step", "BM_MinimumTimeInterceptStep")
    t.time("reduced-torque step, exact solver", "BM_ReducedTorqueStepExact",
           thesis="T800 1.11 ms, IBM-AT 8.5 ms (the linearised solution)")
    t.span("reduced-torque step, linearised, 1–4 segments",
           [f"BM_ReducedTorqueStepLinearised/{n}" for n in range(1, 5)])
    t.time("jerk-limited step, three axes re-planned", "BM_JerkLimitedStep")
    t.time("return fitted to the joint limits, once per return (kept)", "BM_ReturnFit/0")
    t.time("return fitted to the joint limits (slowed, by bisection)", "BM_ReturnFit/1")
    t.time("elliptic integral E(φ \\| k)", "BM_LegendreE_Ours", "BM_LegendreE_StdEllint2", "std::ellint_2")
    t.simulation("thesis cycle (17.8 s), PUMA kinematic arm", "BM_SimulateThesisCycle/kinematic")
    t.simulation("thesis cycle, PUMA dynamic arm", "BM_SimulateThesisCycle/dynamic")
    t.time("PUMA forward kinematics", "FK/ours", "FK/KDL", "KDL", "T800 1.394 ms")
    t.time("PUMA inverse dynamics (RNE)", "RNE/ours", "RNE/KDL", "KDL")
    t.time("one 128 × 64 frame, labelling + moments", "BM_Frame_Ours", "BM_Frame_OpenCV", "OpenCV",
           "t_pr = 86·A_s + 26.2 ms")
    t.time("whole analysis of a three-frame part, fit", "BM_ThreeFrames_OursWholeAnalysis/0")
    t.time("whole analysis of a three-frame part, table", "BM_ThreeFrames_OursWholeAnalysis/1")
    t.time("channel across threads, latest value, contended", "Contended<Latest>/real_time/threads:2",
           "Contended<MutexSlot>/real_time/threads:2", "std::mutex slot")
    t.counters("DDS between processes, reliable, one way", "OneWayLatencyBetweenProcesses/feedback_reliable"
               "/iterations:1/real_time", ["p50_us", "p99_us"], "µs", "link message 7.4–11.8 µs")
    return t


def full(runs):
    t = summary(runs)
    t.time("exact solver of (4.29) alone", "BM_SolveExact")
    t.span("linearised solver alone, 1–4 segments", [f"BM_SolveLinearised/{n}" for n in range(1, 5)],
           "T800 1.11 ms, IBM-AT 8.5 ms")
    t.simulation("thesis cycle, Cartesian point arm", "BM_SimulateThesisCycle/cartesian_point")
    for kernel in ["Jacobian", "Inertia", "IK"]:
        t.time(f"PUMA {kernel}" + (" (ours: all 8 solutions; KDL: one, iterative)" if kernel == "IK" else ""),
               f"{kernel}/ours", f"{kernel}/KDL", "KDL")
    t.time("three-frame part, labelling + moments", "BM_ThreeFrames_OursMoments", "BM_ThreeFrames_OpenCV", "OpenCV")
    for resolution, thesis in [(10, "1–2 ms"), (5, "6–15 ms"), (1, "40–130 ms")]:
        t.span(f"orientation table match, {resolution}° table, 1–4 parameters",
               [f"BM_TableMatch/{resolution}/{p}" for p in range(1, 5)], f"Table 2.1: {thesis}")
    t.time("channel write then read, latest value, one thread", "WriteThenReadNext<Latest>",
           "WriteThenReadNext<MutexSlot>", "std::mutex slot")
    t.counters("4 ms periodic thread, default scheduling, wake-up latency",
               "PeriodicWakeLatency/default_scheduling/iterations:1/real_time", ["p50_us", "p99_us", "max_us"], "µs")
    t.counters("4 ms periodic thread, SCHED_FIFO 80 on CPU 1, wake-up latency",
               "PeriodicWakeLatency/realtime/iterations:1/real_time", ["p50_us", "p99_us", "max_us"], "µs")
    t.counters("DDS between processes, best effort, one way", "OneWayLatencyBetweenProcesses/status_best_effort"
               "/iterations:1/real_time", ["p50_us", "p99_us"], "µs")
    t.time("DDS write then read in one process", "WriteThenReadNextInProcess")
    line = "BM_LineOneRobot/10000/iterations:2/real_time"
    t.simulation("line of 10,000 parts (160,000 s), one PUMA kinematic arm, wall time", line)
    t.counters("the same, largest resident size so far", line,
               [("at part 1,000", "peak_rss_mb_at_1000"), ("at part 10,000", "peak_rss_mb_at_end")], "MB", digits=".3g")
    t.counters("the same, every part accounted for; both runs' parts.csv rows identical (1: yes)", line,
               [("arrived", "parts_arrived"), ("served", "parts_served"), ("missed", "parts_missed"),
                ("rejected", "parts_rejected"), ("same records", "same_records")], "", digits=".0f")
    return t


def machine(context):
    def command(*args):
        try:
            return subprocess.run(args, capture_output=True, text=True, check=True).stdout
        except (OSError, subprocess.CalledProcessError):
            return ""
    model = re.search(r"Model name:\s*(.+)", command("lscpu"))
    compiler = command("c++", "--version").splitlines()
    return (f"{model.group(1).strip() if model else platform.processor()}, {context.get('num_cpus', '?')} CPUs at "
            f"{context.get('mhz_per_cpu', '?')} MHz; Linux {platform.release()}; "
            f"{compiler[0] if compiler else 'unknown compiler'}; Release build; "
            f"{datetime.date.today().isoformat()}")


def main(results_dir, doc, readme):
    runs, context = load(results_dir)
    table = full(runs)
    text = f"""# Benchmarks

Written by `scripts/bench` from the Google Benchmark binaries in `bench/`; do not edit by hand.
CPU time per call (wall-clock time for the benchmarks of two threads; the DDS and wake-up figures
are latencies); a peer is measured in the same
process on the same input, and the ratio is its time over ours. The single-threaded benchmarks run
pinned to CPU 0 (a virtual machine's CPUs need not run alike); the real-time threads' place
themselves on CPU 1; vision's (OpenCV's thread pool) and DDS's are left to the scheduler.

Machine: {machine(context)}.

{table.markdown()}
"""
    if table.missing:
        text += "\nNot run: " + ", ".join(sorted(set(table.missing))) + ".\n"
    pathlib.Path(doc).write_text(text)
    readme_path = pathlib.Path(readme)
    current = readme_path.read_text()
    begin, end = "<!-- bench:begin -->", "<!-- bench:end -->"
    if begin in current and end in current:
        head, rest = current.split(begin, 1)
        _, tail = rest.split(end, 1)
        block = (f"{begin}\n{summary(runs).markdown()}\n\nMore, and the machine: "
                 f"[docs/benchmarks.md](docs/benchmarks.md) (`scripts/bench`).\n{end}")
        readme_path.write_text(head + block + tail)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
