#!/usr/bin/env python3
"""Compact table of Google Benchmark JSON results, compared against a baseline.

    bench_compare.py [--baseline bench/baseline.json] [--threshold 0.2] RESULT.json...
    bench_compare.py --write-baseline bench/baseline.json RESULT.json...

The baseline maps benchmark name -> {cpu_time_ns, binary}. A benchmark whose CPU time exceeds
the baseline by more than the threshold (default 20%) is flagged SLOWER; the exit code is 0
regardless, because timings on shared machines are noisy and must never fail CI.
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
CONTEXT_KEY = "__context__"  # baseline entry describing the machine and commit, not a benchmark


def load(paths):
    """name -> (cpu_time_ns, binary) of the benchmarks that ran without error.

    A benchmark run with repetitions counts with its median (Google Benchmark's "median"
    aggregate, named by run_name), whether or not the single repetitions were reported.
    """
    rows, medians = {}, {}
    for p in paths:
        data = json.loads(Path(p).read_text())
        binary = Path(p).stem
        for b in data.get("benchmarks", []):
            if b.get("error_occurred"):
                continue
            ns = b["cpu_time"] * TO_NS[b.get("time_unit", "ns")]
            if b.get("run_type") == "aggregate":
                if b.get("aggregate_name") == "median":
                    medians[b.get("run_name", b["name"])] = (ns, binary)
                continue
            rows[b["name"]] = (ns, binary)
    rows.update(medians)
    return rows


def context(paths):
    """What the baseline was measured on: Google Benchmark's context of the first file, the
    git commit and the date."""
    ctx = json.loads(Path(paths[0]).read_text()).get("context", {})
    keep = {k: ctx[k] for k in ("date", "host_name", "num_cpus", "mhz_per_cpu", "load_avg",
                                "library_build_type") if k in ctx}
    try:
        keep["git_sha"] = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True,
                                         text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        keep["git_sha"] = "unknown"
    return keep


def fmt(ns):
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("us", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results", nargs="+")
    ap.add_argument("--baseline", default="bench/baseline.json")
    ap.add_argument("--threshold", type=float, default=0.2)
    ap.add_argument("--write-baseline")
    a = ap.parse_args()
    rows = load(a.results)
    if a.write_baseline:
        out = {CONTEXT_KEY: context(a.results)}
        out.update({n: {"cpu_time_ns": t, "binary": b} for n, (t, b) in sorted(rows.items())})
        Path(a.write_baseline).write_text(json.dumps(out, indent=1) + "\n")
        print(f"wrote {a.write_baseline} ({len(rows)} benchmarks)")
        return 0
    base = {}
    if Path(a.baseline).is_file():
        base = {n: v["cpu_time_ns"] for n, v in json.loads(Path(a.baseline).read_text()).items()
                if n != CONTEXT_KEY}
    else:
        print(f"(no baseline {a.baseline}: nothing to compare)")
    width = max([len(n) for n in rows] + [9])
    print(f"{'benchmark':<{width}}  {'CPU time':>10}  {'baseline':>10}  {'change':>8}")
    slower = 0
    for name, (ns, _) in rows.items():
        if name in base:
            change = ns / base[name] - 1.0
            flag = "  SLOWER" if change > a.threshold else ""
            slower += bool(flag)
            print(f"{name:<{width}}  {fmt(ns):>10}  {fmt(base[name]):>10}  {change:+7.0%}{flag}")
        else:
            print(f"{name:<{width}}  {fmt(ns):>10}  {'-':>10}  {'new':>8}")
    missing = sorted(set(base) - set(rows))
    print(f"{len(rows)} benchmarks, {slower} more than {a.threshold:.0%} slower than the baseline"
          + (f", {len(missing)} baseline entries not run" if missing else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
