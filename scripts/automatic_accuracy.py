#!/usr/bin/env python3
"""Issue 3's bars through contactid-estimate, on seeds the tests do not use.

Simulates the default noisy insertion (0.05 mm / 0.05 deg, 50 Hz) for each
noise seed and each setting, runs the shipped task on it (automatic
segmentation; `--use-labels` with --labels), and prints per setting:

* how many seeds meet each bar: every true boundary within +-5 samples,
  contact agreement >= 97%, every parameter of RESULT.json's `parameters`
  (the refined answer, what a user reads) within 3 std of the truth;
* each boundary type's offsets (min, max, how many beyond 5 samples);
* per parameter, for the refined answer and for the two-pass one: the mean
  and spread of error / std, how many beyond 3, the mean error and RMS error
  against the mean std (micrometres).

`--set key=value` changes one key of the task file (e.g. outlier_scale=5.0).
docs/segmentation.md ("Through contactid-estimate") and docs/accuracy.md
("Weak excitation at tight clearance") came from this (2026-12-22).

    scripts/automatic_accuracy.py [--build build] [--seeds 31-60] [--labels]
                                  [--set key=value ...] [--out DIR]
"""
import argparse
import concurrent.futures
import json
import math
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples/peg_in_hole/task.yaml"
NOISE = ["--position-noise", "5e-5", "--orientation-noise-deg", "0.05"]
SETTINGS = {
    "default insertion": [],
    "1% clearance": ["--clearance-ratio", "0.01"],
    "1% clearance, c23 from 4 deg": ["--clearance-ratio", "0.01", "--c23-start-tilt-deg", "4"],
}


def task_text(changes):
    text = EXAMPLE.read_text()
    for change in changes:
        key, value = change.split("=", 1)
        text, count = re.subn(rf"(\n\s*){re.escape(key)}:\s*[^\s#]+", rf"\g<1>{key}: {value}", text)
        if count != 1:
            sys.exit(f"--set {change}: the task file has {count} keys named {key}")
    return text


def run_one(bin_dir, task, out, seed, sim_args, labels):
    csv, truth, result = out / f"s{seed}.csv", out / f"s{seed}.json", out / f"r{seed}.json"
    subprocess.run([str(bin_dir / "contactid-simulate"), "--output", str(csv), "--truth",
                    str(truth), "--seed", str(seed)] + NOISE + sim_args,
                   check=True, capture_output=True)
    command = [str(bin_dir / "contactid-estimate"), "--task", str(task), "--input", str(csv),
               "--output", str(result), "--threads", "1"] + (["--use-labels"] if labels else [])
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        return {"seed": seed, "failed": done.stderr.strip().splitlines()[-1:]}
    r, t = json.loads(result.read_text()), json.loads(truth.read_text())["parameters"]

    def errors(block):
        return {name: ((v["value"] - t[name]) / v["std"], v["value"] - t[name], v["std"])
                for name, v in r.get(block, {}).items() if v.get("std")}

    agreement = r.get("agreement", {})
    return {"seed": seed,
            "boundaries": [(b["from"] + " -> " + b["to"], b["offset_samples"])
                           for b in agreement.get("boundaries", [])],
            "agreement": agreement.get("per_sample_in_contact"),
            "refined": errors("parameters"), "two_pass": errors("two_pass_parameters")}


def report(name, runs, labels):
    ok = [r for r in runs if "failed" not in r]
    print(f"\n## {name}: {len(runs)} seeds" + (" (true labels)" if labels else ""))
    for r in runs:
        if "failed" in r:
            print(f"  seed {r['seed']}: contactid-estimate failed: {r['failed']}")
    late = sum(any(o is None or abs(o) > 5 for _, o in r["boundaries"]) for r in ok)
    low = sum(r["agreement"] is not None and r["agreement"] < 0.97 for r in ok)
    off = sum(max(abs(z) for z, _, _ in r["refined"].values()) > 3 for r in ok)
    if not labels:
        print(f"  seeds with a boundary beyond +-5 samples: {late}; with contact agreement "
              f"< 97%: {low}")
    print(f"  seeds with a refined parameter beyond 3 std: {off}")
    kinds = {}
    for r in ok:
        for kind, offset in r["boundaries"]:
            kinds.setdefault(kind, []).append(offset)
    for kind, offsets in kinds.items():
        found = [o for o in offsets if o is not None]
        print(f"  {kind:14s} offsets {min(found):+d} .. {max(found):+d}, beyond 5: "
              f"{sum(abs(o) > 5 for o in found)}, unmatched: {len(offsets) - len(found)}")
    print("  answer     parameter        z mean  z sd  |z|>3  mean err um  RMS um  mean std um")
    for block in ("refined", "two_pass"):
        names = sorted({n for r in ok for n in r[block]})
        for n in names:
            rows = [r[block][n] for r in ok if n in r[block]]
            z = [a for a, _, _ in rows]
            mean = sum(z) / len(z)
            sd = math.sqrt(sum((a - mean) ** 2 for a in z) / len(z))
            err = [e * 1e6 for _, e, _ in rows]
            print(f"  {block:9s}  {n:15s}  {mean:+6.2f}  {sd:4.2f}  {sum(abs(a) > 3 for a in z):5d}"
                  f"  {sum(err) / len(err):+11.1f}  {math.sqrt(sum(e * e for e in err) / len(err)):6.1f}"
                  f"  {sum(s for _, _, s in rows) / len(rows) * 1e6:11.1f}")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--build", default="build", help="build folder with bin/ (default: build)")
    p.add_argument("--seeds", default="31-60", help="noise seeds, FIRST-LAST (default: 31-60)")
    p.add_argument("--labels", action="store_true", help="segment by the true labels")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="change one key of the shipped task file")
    p.add_argument("--out", help="keep the logs and results here (default: a temporary folder)")
    p.add_argument("--jobs", type=int, default=2)
    a = p.parse_args()
    first, last = (int(x) for x in a.seeds.split("-"))
    bin_dir = ROOT / a.build / "bin"  # an absolute --build replaces ROOT
    if not (bin_dir / "contactid-estimate").exists():
        sys.exit(f"no contactid-estimate in {bin_dir}: build first (scripts/test)")
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(a.out or tmp)
        for name, sim_args in SETTINGS.items():
            out = base / re.sub(r"[^a-z0-9]+", "_", name.lower())
            out.mkdir(parents=True, exist_ok=True)
            task = out / "task.yaml"
            task.write_text(task_text(a.set))
            with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
                runs = list(pool.map(lambda s: run_one(bin_dir, task, out, s, sim_args, a.labels),
                                     range(first, last + 1)))
            report(name, runs, a.labels)


if __name__ == "__main__":
    main()
