"""The overhead of gesim.Model.run() over the same run in C++ (1000-step four-bar).

    python3 python/bench/run_overhead.py BUILD_DIR [REPEATS]

Times model.run() (median of REPEATS calls, default 30) with the module of BUILD_DIR/python and
the C++ sequence with BUILD_DIR/python/run_overhead_benchmark (Google Benchmark), alternately
over 5 rounds so that both see the same machine load, and prints the medians over the rounds,
the difference per call and in percent. The target
(docs/python.md): at most 5 % or 50 us per call, whichever is larger.
"""

import json
import os
import statistics
import subprocess
import sys
import time


def main():
    build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build/release")
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 30
    sys.path.insert(0, os.path.join(build, "python"))
    import gesim

    m = gesim.new("four-bar", t_end=1, t_incr=0.001)
    m.run()  # warm up
    binary = os.path.join(build, "python", "run_overhead_benchmark")
    python_rounds, cpp_rounds = [], []
    for _ in range(5):
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            m.run()
            times.append(time.perf_counter() - start)
        python_rounds.append(times)
        done = subprocess.run([binary, "--benchmark_format=json",
                               "--benchmark_repetitions=" + str(repeats),
                               "--benchmark_min_time=0.01"],
                              capture_output=True, text=True, check=True)
        runs = [b for b in json.loads(done.stdout)["benchmarks"] if b["run_type"] == "iteration"]
        factor = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}[runs[0]["time_unit"]]
        cpp_rounds.append([b["real_time"] * factor for b in runs])
    # Both statistics: on a loaded machine neither is steady alone (docs/performance.md).
    for label, pick in (("median", statistics.median), ("minimum", min)):
        p = statistics.median(pick(r) for r in python_rounds)
        c = statistics.median(pick(r) for r in cpp_rounds)
        print(f"{label:8s} C++ {c * 1e3:.3f} ms, Python {p * 1e3:.3f} ms: overhead "
              f"{(p - c) * 1e6:.1f} us ({100 * (p - c) / c:.2f} %)")
    python_s = statistics.median(statistics.median(r) for r in python_rounds)
    cpp_s = statistics.median(statistics.median(r) for r in cpp_rounds)
    overhead = python_s - cpp_s
    print(f"C++ run (1000-step four-bar): {cpp_s * 1e3:.3f} ms")
    print(f"Python model.run():           {python_s * 1e3:.3f} ms (median per round, median "
          f"of 5 rounds of {repeats} calls)")
    print(f"overhead: {overhead * 1e6:.1f} us per call, {100 * overhead / cpp_s:.2f} %")
    target = max(0.05 * cpp_s, 50e-6)
    print("within the target" if overhead <= target else
          f"over the target ({target * 1e6:.0f} us)")


if __name__ == "__main__":
    main()
