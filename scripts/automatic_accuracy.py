#!/usr/bin/env python3
"""Issue 3's and issue 10's bars through contactid-estimate, on seeds the tests do not use.

Simulates, for each noise seed and each setting of the chosen cases, the
default noisy insertion (`--cases issue3`: 0.05 mm / 0.05 deg, 50 Hz, one
insertion; default, 1% clearance) or three insertions with compliance,
bounces and rim slip (`--cases realistic`: 0.02, 0.05 and 0.1 mm / deg; and
exact contacts at 0.05 mm), runs
the shipped task on it (automatic segmentation; `--use-labels` with --labels),
and prints per setting:

* how many seeds meet each bar: every true boundary within +-5 samples,
  contact agreement >= 97%, every parameter of RESULT.json's `parameters`
  (the refined answer, what a user reads) within 3 std of the truth;
* each boundary type's offsets (min, max, how many beyond 5 samples);
* per parameter, for the refined answer and for the two-pass one: the mean
  and spread of error / std, how many beyond 3, how many 95% intervals hold
  the truth, the mean error and RMS error against the mean std (micrometres),
  and the RMS error over the Cramer-Rao bound.

The boundaries are the simulator's phase boundaries (its truth segments):
a bounce (labelled free, shorter than the minimum segment) stays inside its
phase, as in the tests `Realistic.*`; the agreement counts it as free.

`--set key=value` changes one key of the task file (e.g. outlier_scale=5.0).
docs/segmentation.md ("Through contactid-estimate") and docs/accuracy.md
("Weak excitation at tight clearance", "Estimates after the loop") came from
this (2026-12-22).

    scripts/automatic_accuracy.py [--build build] [--seeds 31-60] [--labels]
                                  [--cases issue3|realistic] [--set key=value ...]
                                  [--out DIR]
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
IMPERFECT = ["--insertions", "3", "--compliance", "5e-6", "--bounce-rate", "0.5",
             "--rim-slip", "2e-4"]
CASES = {
    # issue 3: one insertion, 0.05 mm / 0.05 deg
    "issue3": {
        "default insertion": NOISE,
        "1% clearance": NOISE + ["--clearance-ratio", "0.01"],
        "1% clearance, c23 from 4 deg": NOISE + ["--clearance-ratio", "0.01",
                                                 "--c23-start-tilt-deg", "4"],
    },
    # issue 10: three insertions with compliance, bounces and rim slip (docs/accuracy.md,
    # "Realistic insertions"), at the three noise levels, and without them
    "realistic": {
        **{f"imperfect, {mm} mm / {mm} deg": IMPERFECT + ["--position-noise", f"{mm / 1000:g}",
                                                         "--orientation-noise-deg", f"{mm:g}"]
           for mm in (0.02, 0.05, 0.1)},
        # the same three insertions without the imperfections: the ideal model's own figures
        "exact contacts, 0.05 mm / 0.05 deg": ["--insertions", "3"] + NOISE,
    },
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
                    str(truth), "--seed", str(seed)] + sim_args,
                   check=True, capture_output=True)
    seg = out / f"g{seed}.csv"
    command = [str(bin_dir / "contactid-estimate"), "--task", str(task), "--input", str(csv),
               "--output", str(result), "--segmentation", str(seg),
               "--threads", "1"] + (["--use-labels"] if labels else [])
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        return {"seed": seed, "failed": done.stderr.strip().splitlines()[-1:]}
    r, t = json.loads(result.read_text()), json.loads(truth.read_text())["parameters"]

    def errors(block):
        bound = r.get("refinement", {}).get("parameters", {})
        return {name: ((v["value"] - t[name]) / v["std"], v["value"] - t[name], v["std"],
                       bound.get(name, {}).get("crlb_std"))
                for name, v in r.get(block, {}).items() if v.get("std")}

    agreement = r.get("agreement", {})
    truth_json = json.loads(truth.read_text())
    return {"seed": seed,
            "boundaries": phase_boundaries(truth_json["segments"], seg) if not labels else [],
            "agreement": agreement.get("per_sample_in_contact"),
            "refined": errors("parameters"), "two_pass": errors("two_pass_parameters")}


def changes(states):
    return [(i, states[i - 1], states[i]) for i in range(1, len(states))
            if states[i] != states[i - 1]]


def phase_boundaries(segments, seg_csv):
    """Offsets of the simulator's phase boundaries (its truth segments, which leave the
    bounces inside their phase) in the decided segmentation, matched as
    compare_segmentations does (core/src/segment/agreement.cpp): the nearest decided change
    between the same two states closer to the boundary than to its neighbours."""
    phase = [None] * (segments[-1]["last_index"] + 1)
    for s in segments:
        phase[s["first_index"]:s["last_index"] + 1] = [s["state"]] * (
            s["last_index"] - s["first_index"] + 1)
    decided = [line.split(",")[1] for line in seg_csv.read_text().splitlines()[1:]]
    truth, found = changes(phase), changes(decided)
    offsets = []
    for b, (here, before, after) in enumerate(truth):
        lo = (truth[b - 1][0] + here) // 2 if b > 0 else 0
        hi = (truth[b + 1][0] + here) // 2 if b + 1 < len(truth) else len(phase)
        near = [at - here for at, f, t in found if (f, t) == (before, after) and lo <= at <= hi]
        offsets.append((f"{before} -> {after}", min(near, key=abs) if near else None))
    return offsets


def report(name, runs, labels):
    ok = [r for r in runs if "failed" not in r]
    print(f"\n## {name}: {len(runs)} seeds" + (" (true labels)" if labels else ""))
    for r in runs:
        if "failed" in r:
            print(f"  seed {r['seed']}: contactid-estimate failed: {r['failed']}")
    late = sum(any(o is None or abs(o) > 5 for _, o in r["boundaries"]) for r in ok)
    low = sum(r["agreement"] is not None and r["agreement"] < 0.97 for r in ok)
    off = sum(max(abs(row[0]) for row in r["refined"].values()) > 3 for r in ok)
    if not labels:
        print(f"  seeds with a boundary beyond +-5 samples: {late}; with contact agreement "
              f"< 97%: {low}")
    print(f"  seeds with a refined parameter beyond 3 std: {off}")
    # Which seeds, so that a miss can be rerun and looked at (--out keeps its files).
    misses = {"late": [r["seed"] for r in ok
                       if any(o is None or abs(o) > 5 for _, o in r["boundaries"])],
              "beyond 3 std": [r["seed"] for r in ok
                               if max(abs(row[0]) for row in r["refined"].values()) > 3]}
    for what, seeds in misses.items():
        if seeds:
            print(f"    {what}: seeds " + " ".join(map(str, seeds)))
    kinds = {}
    for r in ok:
        for kind, offset in r["boundaries"]:
            kinds.setdefault(kind, []).append(offset)
    for kind, offsets in kinds.items():
        found = [o for o in offsets if o is not None]
        span = f"{min(found):+d} .. {max(found):+d}" if found else "none matched"
        print(f"  {kind:14s} offsets {span}, beyond 5: "
              f"{sum(abs(o) > 5 for o in found)}, unmatched: {len(offsets) - len(found)}")
    # RMS / CRLB: the refined RMS error over the root mean square of the runs' Cramer-Rao
    # bounds (issue 4's bar: <= 1.2); "95% in": runs whose +-1.96 std interval holds the
    # truth (bar: 90-99%). A ratio from n runs has a relative standard error of about
    # 1 / sqrt(2 n), so 30 runs cannot tell 1.05 from 1.2.
    print("  answer     parameter        z mean  z sd  |z|>3  95% in  mean err um  RMS um"
          "  mean std um  RMS/CRLB")
    for block in ("refined", "two_pass"):
        names = sorted({n for r in ok for n in r[block]})
        for n in names:
            rows = [r[block][n] for r in ok if n in r[block]]
            z = [row[0] for row in rows]
            mean = sum(z) / len(z)
            sd = math.sqrt(sum((a - mean) ** 2 for a in z) / len(z))
            err = [row[1] * 1e6 for row in rows]
            rms = math.sqrt(sum(e * e for e in err) / len(err))
            bounds = [row[3] * 1e6 for row in rows if row[3]]
            ratio = (f"{rms / math.sqrt(sum(b * b for b in bounds) / len(bounds)):8.2f}"
                     if len(bounds) == len(rows) else "       -")
            print(f"  {block:9s}  {n:15s}  {mean:+6.2f}  {sd:4.2f}  {sum(abs(a) > 3 for a in z):5d}"
                  f"  {sum(abs(a) <= 1.96 for a in z):6d}  {sum(err) / len(err):+11.1f}  {rms:6.1f}"
                  f"  {sum(row[2] for row in rows) / len(rows) * 1e6:11.1f}  {ratio}")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--build", default="build", help="build folder with bin/ (default: build)")
    p.add_argument("--seeds", default="31-60", help="noise seeds, FIRST-LAST (default: 31-60)")
    p.add_argument("--labels", action="store_true", help="segment by the true labels")
    p.add_argument("--cases", choices=sorted(CASES), default="issue3",
                   help="issue3: one insertion, default and 1%% clearance (default); "
                        "realistic: three imperfect insertions at 0.02, 0.05, 0.1 mm")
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
        for name, sim_args in CASES[a.cases].items():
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
