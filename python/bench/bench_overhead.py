"""Overhead of the Python module: sliver.verify on a built-in problem from Python against the same
work done in process by C++ (python/bench/verify_cpp.cpp), both on one thread, medians of N runs.
Passes (exit 0) when python <= 2 * cpp + 50 us.

Run: PYTHONPATH=build/python /usr/bin/python3 python/bench/bench_overhead.py build/python/bench_verify_cpp [NAME] [N]
"""
import json
import statistics
import subprocess
import sys
import time

import sliver


def main():
    binary = sys.argv[1]
    name = sys.argv[2] if len(sys.argv) > 2 else "vanderpol"
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 50
    cpp = json.loads(subprocess.run([binary, name, str(runs)], check=True, capture_output=True, text=True).stdout)
    sliver.verify("builtin:" + name, threads=1)  # warm-up (imports, first allocation)
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        r = sliver.verify("builtin:" + name, threads=1)
        times.append(time.perf_counter() - start)
    py = statistics.median(times)
    c = cpp["median_seconds"]
    bound = 2 * c + 50e-6
    print(f"{name}: status {r.status}; C++ in process {c * 1e3:.3f} ms, Python {py * 1e3:.3f} ms, "
          f"ratio {py / c:.3f}, overhead {(py - c) * 1e6:.1f} us; bound 2x + 50 us = {bound * 1e3:.3f} ms: "
          f"{'ok' if py <= bound else 'EXCEEDED'}")
    return 0 if py <= bound else 1


if __name__ == "__main__":
    sys.exit(main())
