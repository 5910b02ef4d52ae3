#!/usr/bin/env python3
"""Refinement by rows against refinement by exact conditions, on real-peg contacts (issue 4).

Simulates insertions whose c2 keeps the peg's side tangent to the rim while the
heading swings (`contactid-simulate --exact-rim-tangency`, 0.05 mm / 0.05 deg,
50 Hz, noise seeds 1..N) in three settings: one insertion with the rim contact
sliding 0.4 mm, three insertions 120 deg apart, and three with the peg spinning
at 10 deg/s in c2 and c23. Each log goes through contactid-estimate with the
labels (`--use-labels`) and the shipped task with the true noise as its noise
block and `peg_radius: {min: 0.001}` (which rejects the c2 rows' collapse to
r ~ 0), once with the rows and once with `exact_conditions: true`. Prints, per
setting and parameter: the two-pass RMS error, the RMS error and 95% coverage
of each refinement, its mean std and mean Cramér-Rao std, and the largest
|error| / std. Errors in mm. The tables of docs/accuracy.md ("Exact
conditions") came from this (2026-12-22).

    scripts/exact_conditions_accuracy.py [--build build] [--seeds 50] [--out DIR]
"""
import argparse
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples/peg_in_hole/task.yaml"
NAMES = ["peg_radius", "peg_length", "surface_height", "hole_center_x", "hole_center_y", "hole_radius"]
SETTINGS = {
    "one insertion, 0.4 mm rim slip": ["--insertions", "1", "--rim-slip", "4e-4"],
    "three insertions": ["--insertions", "3"],
    "three insertions, spin 10 deg/s": ["--insertions", "3", "--spin-deg-per-s", "10"],
}
NOISE = ("noise:\n  position_std: 5.0e-5\n  orientation_std: 8.726646259971648e-4\n")


def task(out, exact):
    text = EXAMPLE.read_text()
    replace = [("peg_radius:     {min: 0.0,", "peg_radius:     {min: 0.001,"),
               ("# noise:", NOISE + "# noise:")]
    if exact:
        replace.append(("exact_conditions: false", "exact_conditions: true"))
    for old, new in replace:
        if old not in text:
            sys.exit(f"{EXAMPLE}: '{old}' not found")
        text = text.replace(old, new, 1)
    path = out / f"task_{'exact' if exact else 'rows'}.yaml"
    path.write_text(text)
    return path


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--seeds", type=int, default=50)
    ap.add_argument("--out", default=None, help="folder for the logs and results (default: a temporary one)")
    args = ap.parse_args()
    bin_dir = Path(args.build) / "bin"
    out = Path(args.out or tempfile.mkdtemp(prefix="exact_conditions_"))
    out.mkdir(parents=True, exist_ok=True)
    tasks = {"rows": task(out, False), "exact": task(out, True)}
    for setting, flags in SETTINGS.items():
        # errors[method][name] = list of (error, std, crlb) in mm
        errors = {m: {n: [] for n in NAMES} for m in ("two-pass", "rows", "exact")}
        chi2 = {"rows": [], "exact": []}
        for seed in range(1, args.seeds + 1):
            d = out / f"{''.join(c if c.isalnum() else '_' for c in setting)}_{seed}"
            d.mkdir(exist_ok=True)
            subprocess.run([str(bin_dir / "contactid-simulate"), "--seed", str(seed), "--exact-rim-tangency",
                            "--position-noise", "5e-5", "--orientation-noise-deg", "0.05", *flags,
                            "--output", str(d / "log.csv"), "--truth", str(d / "truth.json")],
                           check=True, capture_output=True)
            truth = json.loads((d / "truth.json").read_text())["parameters"]
            for method, t in tasks.items():
                subprocess.run([str(bin_dir / "contactid-estimate"), "--task", str(t), "--input",
                                str(d / "log.csv"), "--use-labels", "--output", str(d / f"{method}.json")],
                               capture_output=True)
                r = json.loads((d / f"{method}.json").read_text())
                ref = r.get("refinement", {})
                if ref.get("dof"):
                    chi2[method].append(ref["chi2"] / ref["dof"])
                if method == "rows":
                    two_pass = r.get("two_pass_parameters", r["parameters"])
                    for n in NAMES:
                        if n in two_pass:
                            errors["two-pass"][n].append((1e3 * (two_pass[n]["value"] - truth[n]), 0, 0))
                for n, p in ref.get("parameters", {}).items():
                    if n in NAMES:
                        errors[method][n].append((1e3 * (p["value"] - truth[n]), 1e3 * p["std"],
                                                  1e3 * p["crlb_std"]))
        print(f"\n{setting} ({args.seeds} seeds; chi2/dof rows "
              f"{sum(chi2['rows']) / max(1, len(chi2['rows'])):.2f}, exact "
              f"{sum(chi2['exact']) / max(1, len(chi2['exact'])):.2f})")
        print("| parameter | two-pass RMS | rows RMS | rows cover | exact RMS | exact mean std | CRLB "
              "| exact RMS / CRLB | exact max abs(z) | exact cover |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for n in NAMES:
            def rms(v):
                return math.sqrt(sum(e * e for e, _, _ in v) / len(v)) if v else float("nan")

            def cover(v):
                return f"{sum(abs(e) <= 1.96 * s for e, s, _ in v)}/{len(v)}" if v else "not refined"
            ex = errors["exact"][n]
            crlb = sum(c for _, _, c in ex) / len(ex) if ex else float("nan")
            std = sum(s for _, s, _ in ex) / len(ex) if ex else float("nan")
            worst = max((abs(e / s) for e, s, _ in ex), default=float("nan"))
            rows = errors["rows"][n]
            print(f"| {n} | {rms(errors['two-pass'][n]):.4f} | "
                  f"{rms(rows):.4f} | {cover(rows)} | {rms(ex):.4f} | {std:.4f} | {crlb:.4f} | "
                  f"{rms(ex) / crlb:.2f} | {worst:.2f} | {cover(ex)} |", flush=True)
    print(f"logs and results in {out}")


if __name__ == "__main__":
    main()
