#!/usr/bin/env python3
"""Tilted holes and grasps through contactid-estimate, rigid and with the tilt search (issue 4).

Simulates insertions (three headings, 0.05 mm / 0.05 deg) with random tilts, a
hole tilt of 1-3 deg, a grasp tilt of 1-2 deg, or both (magnitude uniform in
the range, direction uniform; random.seed(2026), noise seeds from 101), and
runs each log through the shipped example task (rigid) and through the same
task with the tilts refined and `tilt_search_deg: 3`. Prints, per run, the
largest |error| / std of each, the contact agreement and the chi2/dof, and per
kind the RMS and maximum of the normalised errors with the search. The table
in docs/accuracy.md ("With the tilt search") came from this (2026-12-21).

    scripts/tilt_search_accuracy.py [--build build] [--kinds hole,grasp,both] [--runs KIND=N]
                                    [--out DIR]
"""
import argparse
import json
import math
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples/peg_in_hole/task.yaml"
# Runs per kind, and each kind's range of tilt magnitudes (deg): hole, grasp.
KINDS = {"hole": (10, (1, 3), None), "grasp": (6, None, (1, 2)), "both": (4, (1, 3), (1, 2))}


def searched_task(out, kind):
    text = EXAMPLE.read_text()
    replace = [("tilt_search_deg: 0 ", "tilt_search_deg: 3 ")]
    if kind in ("hole", "both"):
        replace.append(("environment_tilt: false", "environment_tilt: true"))
    if kind in ("grasp", "both"):
        replace.append(("grasp_tilt: false", "grasp_tilt: true"))
    for old, new in replace:
        if old not in text:
            sys.exit(f"{EXAMPLE}: '{old}' not found")
        text = text.replace(old, new, 1)
    path = out / f"task_{kind}.yaml"
    path.write_text(text)
    return path


def normalised_errors(result, truth):
    z = {}
    for name, p in result.get("parameters", {}).items():
        if name in truth and isinstance(p, dict) and p.get("std"):
            z[name] = (p["value"] - truth[name]) / p["std"]
    for name, p in result.get("refinement", {}).get("parameters", {}).items():
        if name in truth and name not in z and p.get("std"):
            z[name] = (p["value"] - truth[name]) / p["std"]
    return z


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--kinds", default="hole,grasp,both")
    ap.add_argument("--runs", action="append", default=[], metavar="KIND=N",
                    help="N runs of KIND instead of its default (the first ones are the table's)")
    ap.add_argument("--out", default=None, help="folder for the logs and results (default: a temporary one)")
    args = ap.parse_args()
    bin_dir = Path(args.build) / "bin"
    out = Path(args.out or tempfile.mkdtemp(prefix="tilt_search_"))
    out.mkdir(parents=True, exist_ok=True)
    random.seed(2026)
    seed = 101
    counts = {kind: runs for kind, (runs, _, _) in KINDS.items()}
    for change in args.runs:
        kind, n = change.split("=")
        if kind not in counts:
            sys.exit(f"--runs {change}: no kind {kind}")
        counts[kind] = int(n)
    for kind, (_, hole, grasp) in KINDS.items():
        runs = counts[kind]
        task = searched_task(out, kind)
        all_z = []
        for _ in range(runs):
            tilt = [0.0, 0.0, 0.0, 0.0]  # grasp x, y, hole x, y (deg)
            # The same draws as the measured table: hole first, then grasp.
            for offset, rng in ((2, hole), (0, grasp)):
                if rng:
                    m, a = random.uniform(*rng), random.uniform(0, 2 * math.pi)
                    tilt[offset], tilt[offset + 1] = m * math.cos(a), m * math.sin(a)
            this_seed, seed = seed, seed + 1
            if kind not in args.kinds.split(","):
                continue
            d = out / f"{kind}_{this_seed}"
            d.mkdir(exist_ok=True)
            subprocess.run([str(bin_dir / "contactid-simulate"), "--seed", str(this_seed), "--insertions", "3",
                            "--position-noise", "5e-5", "--orientation-noise-deg", "0.05",
                            f"--grasp-tilt-x-deg={tilt[0]}", f"--grasp-tilt-y-deg={tilt[1]}",
                            f"--hole-tilt-x-deg={tilt[2]}", f"--hole-tilt-y-deg={tilt[3]}",
                            "--output", str(d / "log.csv"), "--truth", str(d / "truth.json")],
                           check=True, capture_output=True)
            truth = json.loads((d / "truth.json").read_text())["parameters"]
            line = [f"{kind:5} seed {this_seed} tilt " + " ".join(f"{v:+.2f}" for v in tilt)]
            for label, t in (("rigid", EXAMPLE), ("search", task)):
                start = time.time()
                subprocess.run([str(bin_dir / "contactid-estimate"), "--task", str(t), "--input",
                                str(d / "log.csv"), "--output", str(d / f"{label}.json")],
                               capture_output=True)
                wall = time.time() - start
                r = json.loads((d / f"{label}.json").read_text())
                z = normalised_errors(r, truth)
                ref = r.get("refinement", {})
                chi2 = ref["chi2"] / ref["dof"] if ref.get("dof") else float("nan")
                agree = r.get("agreement", {}).get("per_sample_in_contact", float("nan"))
                worst = max(z.items(), key=lambda kv: abs(kv[1])) if z else ("-", float("nan"))
                line.append(f"{label}: {len(z)} values, worst {worst[0]} {worst[1]:+.2f}, "
                            f"agreement {agree:.4f}, chi2/dof {chi2:.2f}, {wall:.0f} s")
                if label == "search":
                    all_z += list(z.values())
            print(" | ".join(line), flush=True)
        if all_z:
            rms = math.sqrt(sum(v * v for v in all_z) / len(all_z))
            print(f"{kind}: {len(all_z)} normalised errors with the search, RMS {rms:.2f}, "
                  f"max {max(abs(v) for v in all_z):.2f}, {sum(abs(v) > 3 for v in all_z)} above 3")
    print(f"logs and results in {out}")


if __name__ == "__main__":
    main()
