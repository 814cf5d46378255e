#!/usr/bin/env python3
"""The force-profile cost table of bench/README.md: every BM_ForceProfileCost case and
BM_ForceProfileLargestAllowed, each in a process of its own (so that its peak resident memory is
its own), CPU time per profile from Google Benchmark's JSON, peak RSS above an idle
srblab_bench's, and a least-squares line of CPU time against samples over the duration series.

    python3 bench/cost_table.py [--bench build/dev/bench/srblab_bench] [--repetitions 3]

Bounded: one process per case, each limited to 300 s.
"""
import argparse
import json
import re
import subprocess
import sys

TIMEOUT_S = 300


def run(bench, name_filter, repetitions):
    """(cpu ms per iteration, median over repetitions; peak RSS in MiB) of one filter."""
    cmd = ["/usr/bin/time", "-f", "%M", bench, "--benchmark_filter=" + name_filter,
           "--benchmark_format=json", "--benchmark_repetitions=%d" % repetitions,
           "--benchmark_report_aggregates_only=true"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT_S, check=True)
    rss_mib = int(p.stderr.strip().splitlines()[-1]) / 1024
    runs = json.loads(p.stdout)["benchmarks"] if p.stdout.strip() else []
    cpu = [b for b in runs if b.get("aggregate_name") == "median"] or runs
    cpu_ms = cpu[0]["cpu_time"] if cpu else float("nan")
    samples = cpu[0].get("samples", float("nan")) if cpu else float("nan")
    return cpu_ms, samples, rss_mib


def names(bench):
    out = subprocess.run([bench, "--benchmark_list_tests=true",
                          "--benchmark_filter=BM_ForceProfileCost|BM_ForceProfileLargestAllowed"],
                         capture_output=True, text=True, timeout=TIMEOUT_S, check=True).stdout
    return [n for n in out.split() if n]


def fit(points):
    """Least squares t = a + b n and R^2 over (n, t) points."""
    n = len(points)
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    sxx = sum((x - mx) ** 2 for x, _ in points)
    sxy = sum((x - mx) * (y - my) for x, y in points)
    b = sxy / sxx
    a = my - b * mx
    ss_res = sum((y - a - b * x) ** 2 for x, y in points)
    ss_tot = sum((y - my) ** 2 for _, y in points)
    return a, b, 1 - ss_res / ss_tot


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bench", default="build/dev/bench/srblab_bench")
    parser.add_argument("--repetitions", type=int, default=3)
    args = parser.parse_args()
    _, _, idle = run(args.bench, "^none$", 1)
    print("| case | samples | CPU per profile | peak RSS above idle (%.1f MiB) |" % idle)
    print("|---|---|---|---|")
    series = []
    for name in names(args.bench):
        reps = 1 if "Largest" in name else args.repetitions
        cpu_ms, samples, rss = run(args.bench, "^" + re.escape(name) + "$", reps)
        print("| `%s` | %d | %.2f ms | %.1f MiB |" % (name, samples, cpu_ms, rss - idle))
        m = re.search(r"ms:(\d+)/rows:2/rollers:21/defects:1/", name)
        if m:
            series.append((samples, cpu_ms))
        sys.stdout.flush()
    a, b, r2 = fit(series)
    print()
    print("CPU time vs samples (2 x 21 rollers, one defect, %d durations): "
          "t = %.3f ms + %.2f us x samples, R^2 = %.5f" % (len(series), a, b * 1e3, r2))


if __name__ == "__main__":
    main()
