#!/usr/bin/env python3
"""Median wall time of whole onejoc processes, one binary or several side by
side, their runs alternating: tools/whole_process.py [-n RUNS] BIN [BIN...]
-- ARGS...

Each run is a plain blocking wait (subprocess with a timeout polls, which
rounds times up by as much as 50 ms)."""
import statistics
import subprocess
import sys
import time

args = sys.argv[1:]
runs = 7
if args[:1] == ["-n"]:
    runs, args = int(args[1]), args[2:]
split = args.index("--")
bins, cmd = args[:split], args[split + 1:]
# Runs alternate between the binaries, so a machine whose speed drifts
# (a shared VM's does) slows them all alike.
times = {b: [] for b in bins}
for _ in range(runs):
    for b in bins:
        t = time.perf_counter()
        subprocess.run([b] + cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times[b].append(time.perf_counter() - t)
for b in bins:
    ts = times[b]
    m = statistics.median(ts)
    # Milliseconds to a tenth below a second (a short process is a few).
    if m < 1.0:
        print(f"{b} {' '.join(cmd)}: median {m * 1e3:.1f} ms "
              f"(min {min(ts) * 1e3:.1f}, max {max(ts) * 1e3:.1f}, {runs} runs)")
    else:
        print(f"{b} {' '.join(cmd)}: median {m:.3f} s "
              f"(min {min(ts):.3f}, max {max(ts):.3f}, {runs} runs)")
