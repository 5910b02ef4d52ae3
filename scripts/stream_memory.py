#!/usr/bin/env python3
"""Peak memory of `contactid-estimate --stream` over a long stream (issue 5).

Feeds N pose samples to the streaming mode through a pipe: the shipped
example log (1,451 samples, 50 Hz) over and over, its time shifted by one
log length per repetition so that t keeps increasing, with the labels left
off, with the example's offline RESULT.json as --prior (so that the
estimates are updated and written too, as in use). Prints the child's peak RSS (wait4's rusage of the finished child: its
high-water mark, in MB), the samples it reported in its final line, and
the wall time.

    scripts/stream_memory.py [--samples N] [--build build] [--every K]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def example_lines():
    rows = (ROOT / "examples/peg_in_hole/insertion.csv").read_text().splitlines()[1:]
    samples = []
    for row in rows:
        fields = row.split(",")
        samples.append((float(fields[0]), ",".join(fields[1:8])))
    return samples


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=10_000_000)
    parser.add_argument("--build", default=str(ROOT / "build"))
    parser.add_argument("--every", type=int, default=100_000)
    args = parser.parse_args()
    samples = example_lines()
    period = samples[1][0] - samples[0][0]
    span = samples[-1][0] - samples[0][0] + period
    exe = Path(args.build) / "bin" / "contactid-estimate"
    task = ROOT / "examples/peg_in_hole/task.yaml"
    prior = Path(tempfile.mkdtemp()) / "RESULT.json"
    subprocess.run([str(exe), "--task", str(task), "--input",
                    str(ROOT / "examples/peg_in_hole/insertion.csv"), "--output", str(prior)],
                   check=True, stdout=subprocess.DEVNULL)
    start = time.monotonic()
    child = subprocess.Popen([str(exe), "--stream", "--task", str(task), "--prior", str(prior),
                              "--every", str(args.every)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                             text=True, bufsize=1 << 20)
    last = {}

    def read():
        for line in child.stdout:
            last["line"] = line

    reader = threading.Thread(target=read)
    reader.start()
    child.stdin.write("t,px,py,pz,qw,qx,qy,qz\n")
    chunk = []
    for i in range(args.samples):
        t, pose = samples[i % len(samples)]
        chunk.append(f"{t + span * (i // len(samples)):.6f},{pose}\n")
        if len(chunk) == 10_000:
            child.stdin.write("".join(chunk))
            chunk.clear()
    child.stdin.write("".join(chunk))
    child.stdin.close()
    reader.join()
    # wait4: the rusage of this child alone (not of the offline run before it).
    _, status, usage = os.wait4(child.pid, 0)
    child.returncode = code = os.waitstatus_to_exitcode(status)
    wall = time.monotonic() - start
    peak_mb = usage.ru_maxrss / 1024.0  # Linux: kB
    final = json.loads(last.get("line", "{}"))
    print(f"samples sent: {args.samples:,}; final line: samples {final.get('samples')}, "
          f"reason {final.get('reason')!r}; exit {code}")
    print(f"peak RSS of contactid-estimate --stream: {peak_mb:.1f} MB; wall time {wall:.0f} s")
    return 0 if code == 0 and final.get("final") else 1


if __name__ == "__main__":
    sys.exit(main())
