#!/usr/bin/python3
"""Soak test: a long on-line evolution keeps its resident memory and open files flat.

Runs `evorof run` of the caterpillar experiment in on-line mode (the organism is never reset)
with no generation limit for SECONDS (default 3600), samples the process's resident memory
(VmRSS) and open file descriptors every INTERVAL seconds (default 60), then kills the run
(it has no end of its own) and checks that it was running and writing fitness.csv rows to the
end and that neither measure grew after the warm-up (the first sixth of the samples, at least
one): resident memory by at most 2 % + 2 MiB, open files not at all.

Usage: tests/soak/soak_test.py SOURCE_DIR BUILD_DIR [--seconds S] [--interval S] [--out DIR]
Writes DIR/soak.csv (elapsed_s,rss_kib,open_fds,fitness_rows) and prints one JSON line.
Exit codes: 0 flat, 1 grew or the run failed, 2 bad usage.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time


def status_kib(pid, key):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    raise RuntimeError(f"no {key} in /proc/{pid}/status")


def open_fds(pid):
    return len(os.listdir(f"/proc/{pid}/fd"))


def rows(path):
    try:
        with open(path, "rb") as f:
            return sum(1 for _ in f)
    except FileNotFoundError:
        return 0


def main():
    parser = argparse.ArgumentParser(add_help=True)
    parser.add_argument("source")
    parser.add_argument("build")
    parser.add_argument("--seconds", type=float, default=3600.0)
    parser.add_argument("--interval", type=float, default=60.0)
    parser.add_argument("--out", default=None)
    try:
        args = parser.parse_args()
    except SystemExit as e:
        sys.exit(2 if e.code else 0)
    if not (args.seconds > 0 and args.interval > 0 and args.interval <= args.seconds):
        print("soak_test: --seconds and --interval must be > 0, interval <= seconds", file=sys.stderr)
        sys.exit(2)
    out = args.out or tempfile.mkdtemp(prefix="evorof-soak-")
    os.makedirs(out, exist_ok=True)
    run_dir = os.path.join(out, "run")
    command = [
        os.path.join(args.build, "bin", "evorof"), "run",
        os.path.join(args.source, "experiments", "caterpillar_cpg.toml"),
        "--seed", "1", "--out", run_dir, "--force", "--quiet",
        "--set", "environment.mode=on-line",
        "--set", f"environment.morphology={args.source}/morphologies/caterpillar.urdf",
        "--set", "stop.max_generations=1000000000000",
        "--set", "stop.max_evaluations=1000000000000",
    ]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    samples = []
    start = time.monotonic()
    next_sample = start + args.interval
    failed = None
    while True:
        now = time.monotonic()
        if process.poll() is not None:
            failed = f"the run ended by itself after {now - start:.0f} s (exit {process.returncode})"
            break
        if now >= next_sample:
            elapsed = now - start
            samples.append((round(elapsed), status_kib(process.pid, "VmRSS"), open_fds(process.pid),
                            rows(os.path.join(run_dir, "fitness.csv"))))
            next_sample += args.interval
            if elapsed >= args.seconds - 1e-6:
                break
        time.sleep(max(0.0, min(1.0, next_sample - time.monotonic())))
    process.kill()
    process.communicate()
    with open(os.path.join(out, "soak.csv"), "w") as f:
        f.write("elapsed_s,rss_kib,open_fds,fitness_rows\n")
        for s in samples:
            f.write(",".join(str(v) for v in s) + "\n")
    result = {"samples": len(samples), "out": out}
    if samples:
        warm = max(1, len(samples) // 6) - 1
        base_rss, base_fds = samples[warm][1], samples[warm][2]
        peak_rss = max(s[1] for s in samples[warm:])
        max_fds = max(s[2] for s in samples[warm:])
        result.update(rss_kib_after_warmup=base_rss, rss_kib_peak=peak_rss,
                      rss_kib_last=samples[-1][1], open_fds=base_fds, open_fds_max=max_fds,
                      fitness_rows=samples[-1][3])
        if failed is None and peak_rss > base_rss * 1.02 + 2048:
            failed = f"resident memory grew from {base_rss} KiB to {peak_rss} KiB"
        if failed is None and max_fds > base_fds:
            failed = f"open file descriptors grew from {base_fds} to {max_fds}"
        if failed is None and samples[-1][3] <= samples[warm][3]:
            failed = "fitness.csv stopped growing: the run made no progress"
    result["result"] = "flat" if failed is None else "failed"
    print(json.dumps(result))
    if failed is not None:
        print(f"soak_test: {failed}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
