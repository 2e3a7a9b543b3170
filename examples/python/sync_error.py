#!/usr/bin/env python3
"""Simulates the thesis's cell at 100 mm/s (scenarios/thesis-cell-100.toml) through the Python
module, prints the synchronisation error, and with matplotlib plots it over the synchronised phase
(the error of section 4.4.3's figures). Usage: examples/python/sync_error.py [SCENARIO] [--set KEY=VALUE]...
[--plot FILE.png]; the module on PYTHONPATH (docs/python.md)."""
import argparse
import pathlib

import workcell

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("scenario", nargs="?",
                    default=pathlib.Path(workcell.data_directory()) / "scenarios" / "thesis-cell-100.toml")
parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
parser.add_argument("--plot", metavar="FILE.png", help="the sync error over the synchronised phase (matplotlib)")
args = parser.parse_args()

run = workcell.simulate(workcell.load_scenario(args.scenario, args.overrides))
summary = run.summary
error = summary["sync_error_mm"]
print(f"{summary['scenario']}: {summary['status']}")
print(f"  interception at t = {summary['interception']['time_s']:.3f} s, x = {summary['interception']['x_mm']:.1f} mm")
print(f"  synchronisation error (x) from t = {error['from_time_s']:.3f} s: max {error['max']:.3f} mm, "
      f"rms {error['rms']:.3f} mm, final {error['final']:.3f} mm ({error['samples']} samples)")

if args.plot:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise SystemExit("--plot needs matplotlib (Debian: python3-matplotlib)")
    trace = run.trace
    rows = [i for i, phase in enumerate(trace["phase"]) if phase == "synchronise"]
    start = summary["sync_start_time_s"]
    t = [trace["time_s"][i] - start for i in rows]
    e = [trace["sync_error_x_mm"][i] for i in rows]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t, e, label="sync error x")
    ax.axvline(error["from_time_s"] - start, linestyle=":", color="grey", label="settled (statistics from here)")
    ax.set_xlabel("time from the start of synchronisation (s)")
    ax.set_ylabel("effector x − part x (mm)")
    ax.set_title(f"{summary['scenario']}: synchronisation error")
    ax.legend()
    fig.savefig(args.plot, dpi=120, bbox_inches="tight")
    print(f"  wrote {args.plot}")
