#!/usr/bin/env python3
"""Prints the benchmark table of scripts/bench from the groups' JSON files.

Rates are Google Benchmark's, which divide by CPU time: on this shared
2-core machine the CPU time of a single-threaded benchmark is what it costs,
while wall time also counts the other processes' turns.
"""
import json
import math
import sys
from pathlib import Path

TEN_MINUTES_AT_1KHZ = 600_000  # samples


# scripts/bench's groups, in the order the table lists them.
GROUPS = ["engine", "likelihood", "csv", "pipeline_2", "pipeline_10", "pipeline_40", "stream",
          "refine", "scaling", "threads", "ten_minute_log"]


def load(folder):
    runs = {}
    paths = [Path(folder) / f"{g}.json" for g in GROUPS]
    for path in [p for p in paths if p.exists()]:
        for b in json.loads(path.read_text())["benchmarks"]:
            if b.get("run_type", "iteration") == "iteration":
                runs[b["name"]] = b
    return runs


def seconds(b, key):
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
    return b[key] * scale


def rate(b):
    if "bytes_per_second" in b:
        return f'{b["bytes_per_second"] / 1e6:,.1f} MB/s'
    if "items_per_second" in b:
        return f'{b["items_per_second"]:,.0f} samples/s'
    return ""


def verdict(ok):
    if ok is None:
        return "not run"
    return "met" if ok else "NOT met"


def ratio(a, b):
    """a / b, or None when either is missing."""
    return a / b if a is not None and b is not None and b > 0 else None


def show(x, fmt):
    return "not run" if x is None else format(x, fmt)


def main(folder):
    runs = load(folder)
    if not runs:
        sys.exit(f"bench_table: no benchmark results in {folder}")
    print(f'{"benchmark":<36} {"wall/iter":>11} {"CPU/iter":>11} {"rate":>22} {"samples":>9} '
          f'{"peak RSS":>10}')
    for name, b in runs.items():
        samples = f'{b["samples"]:,.0f}' if "samples" in b else ""
        rss = f'{b["peak_rss_MB"]:.0f} MB' if "peak_rss_MB" in b else ""
        # A benchmark that times a child process: its CPU is the child's.
        cpu = b["child_cpu_s"] if "child_cpu_s" in b else seconds(b, "cpu_time")
        print(f'{name:<36} {seconds(b, "real_time"):>10.4f}s {cpu:>10.4f}s '
              f'{rate(b):>22} {samples:>9} {rss:>10}')

    def per_second(name):
        """The run's rate; None when it did not run or stopped with an error
        (Google Benchmark drops an errored run's counters)."""
        b = runs.get(name)
        if b is None or b.get("error_occurred") or "items_per_second" not in b:
            return None
        return b["items_per_second"]

    inc = per_second("BM_EngineIncremental")
    scratch = per_second("BM_EngineFromScratch")
    factor = per_second("BM_EngineFactorUpdateOnly")
    rows = per_second("BM_NetworkRowsFromPoses")
    lik = per_second("BM_LikelihoodScoresAllFitted")
    lik_fixed = per_second("BM_LikelihoodScoresGlobalsFixed")
    with_rows = (1 / (1 / inc + 1 / rows)) if inc is not None and rows is not None else None
    print("\nratios in the engine group (same process, same rows: 2 logs of 2 insertions)")
    print(f"  incremental engine / from-scratch recompute: {show(ratio(inc, scratch), '6.2f')}x")
    print(f"  factor update alone / from-scratch recompute: "
          f"{show(ratio(factor, scratch), '6.2f')}x")
    print(f"  incremental engine incl. building rows: {show(with_rows, ',.0f')} samples/s")
    lik_scratch = per_second("BM_LikelihoodScoresGlobalsFixedFromScratch")
    lik_bare = per_second("BM_LikelihoodScoresGlobalsFixedScoresOnly")
    print("ratios in the likelihood group (same process, same rows: 1 log of 2 insertions)")
    print(f"  likelihood_scores (globals fixed), moving-window fits / every window from "
          f"scratch: {show(ratio(lik_fixed, lik_scratch), '6.2f')}x")
    print(f"  likelihood_scores (globals fixed), scores alone / with the windows' diagnostics: "
          f"{show(ratio(lik_bare, lik_fixed), '6.2f')}x")
    print("per-sample rates across the two groups (different processes and logs)")
    print(f"  incremental engine / likelihood_scores as it is (all fitted): "
          f"{show(ratio(inc, lik), '6.2f')}x")
    print(f"  incremental engine / likelihood_scores as it is (globals fixed): "
          f"{show(ratio(inc, lik_fixed), '6.2f')}x")

    pipeline = sorted((b["samples"], seconds(b, "cpu_time"), b.get("peak_rss_MB", math.nan))
                      for n, b in runs.items()
                      if n.startswith("BM_Pipeline/") and not b.get("error_occurred"))
    if pipeline:
        # 50 Hz logs: their extrapolation to 600,000 samples is a log of ~1,260
        # insertions, not the 10-minute 1 kHz log of issue 5 (64 insertions),
        # which docs/performance.md measures with contactid-estimate itself.
        print("\nwhole pipeline (segment_and_estimate) on 50 Hz logs, CPU time")
        for n, t, rss in pipeline:
            print(f"  {n:>8,.0f} samples: {t:8.2f} s  ({n / t:,.0f} samples/s, peak RSS {rss:.0f} MB)")
        n, t, _ = pipeline[-1]
        linear = t * TEN_MINUTES_AT_1KHZ / n
        print(f"  {TEN_MINUTES_AT_1KHZ:,} samples at 50 Hz, linear from the largest run: "
              f"{linear:,.0f} s")
        if len(pipeline) >= 2:
            (n0, t0, _), (n1, t1, _) = pipeline[-2], pipeline[-1]
            exponent = math.log(t1 / t0) / math.log(n1 / n0)
            power = t1 * (TEN_MINUTES_AT_1KHZ / n1) ** exponent
            print(f"  growth between the two largest runs: time ~ samples^{exponent:.2f}; "
                  f"extrapolated so: {power:,.0f} s")

    refine_rows = [(n.split("/")[1], runs[n], runs.get("BM_TwoPass/" + n.split("/")[1]))
                   for n in runs if n.startswith("BM_Refine/")]
    if refine_rows:
        print("\njoint refinement against the two-pass estimate it starts from, CPU time")
        for insertions, r, t in refine_rows:
            if r.get("error_occurred") or (t and t.get("error_occurred")):
                failed = r if r.get("error_occurred") else t
                print(f"  {insertions:>3} insertions: FAILED: {failed.get('error_message', '')}")
                continue
            times = (f"{seconds(r, 'cpu_time') / seconds(t, 'cpu_time'):5.2f}x the two-pass"
                     if t else "two-pass not run")
            print(f"  {insertions:>3} insertions: refinement {seconds(r, 'cpu_time') * 1e3:8.1f} ms, "
                  f"{times}")
    for n in [n for n in runs if "Scaling" in n and "long_over_short" in runs[n]]:
        print(f"  {n}: per-sample cost, long over short log: {runs[n]['long_over_short']:.2f}x "
              "(1.00 = linear)")

    threads = sorted((b for n, b in runs.items() if n.startswith("BM_PipelineThreads/")),
                     key=lambda b: b.get("samples", 0))
    if threads:
        print("\nwhole pipeline with 1 and 2 threads, wall time, same process")
        for b in threads:
            if b.get("error_occurred"):
                print(f"  {b['name']}: FAILED: {b.get('error_message', '')}")
                continue
            print(f"  {b['samples']:>8,.0f} samples: {b['one_thread_s']:7.2f} s -> "
                  f"{b['two_threads_s']:7.2f} s ({b['speedup']:.2f}x), results identical")

    csv_run = runs.get("BM_ParsePoseCsv", {})
    csv = (csv_run["bytes_per_second"] / 1e6
           if "bytes_per_second" in csv_run and not csv_run.get("error_occurred") else None)
    speedup = ratio(inc, scratch)
    print("\nissue 5 targets")
    print(f"  >= 1,000,000 samples/s, network at window 30: {show(inc, ',.0f')} -> "
          f"{verdict(None if inc is None else inc >= 1e6)}")
    print(f"  >= 50x the from-scratch recompute: {show(speedup, '.2f')}x -> "
          f"{verdict(None if speedup is None else speedup >= 50)}")
    print(f"  CSV parsing >= 100 MB/s: {show(csv, ',.1f')} MB/s -> "
          f"{verdict(None if csv is None else csv >= 100)}")
    ten = next((b for n, b in runs.items() if n.startswith("BM_EstimateTenMinuteLog/")), None)
    if ten is None:
        print("  whole pipeline, 10-minute 1 kHz log < 2 s: not run")
    elif ten.get("error_occurred"):
        print(f"  whole pipeline, 10-minute 1 kHz log < 2 s: FAILED: {ten.get('error_message', '')}")
    else:
        print(f"  whole pipeline, 10-minute 1 kHz log < 2 s: {ten['wall_s']:,.1f} s wall "
              f"(contactid-estimate --threads 2, {ten['samples']:,.0f} samples, "
              f"{ten['child_cpu_s']:,.1f} s CPU, peak RSS {ten['peak_rss_MB']:,.0f} MB) -> "
              f"{verdict(ten['wall_s'] < 2)}")
    stream = [runs[n] for n in runs
              if n.startswith("BM_StreamLatency") and not runs[n].get("error_occurred")]
    if stream:
        p99 = max(b["p99_us"] for b in stream)
        rss = max(b["peak_rss_MB"] for b in stream)
        print(f"  streaming latency p99 <= 20 us: {p99:,.0f} us (worst of "
              f"{len(stream)} runs) -> {verdict(p99 <= 20)}")
        floor = next((runs[n] for n in runs if n.startswith("BM_TimingFloor")), None)
        if floor:
            # The tail any fixed computation of that length has on this machine
            # (interrupts, the hypervisor): the stream's own share is the rest.
            print(f"    this machine's floor, a fixed {floor['median_us']:.1f} us computation timed "
                  f"alike: p99 {floor['p99_us']:.1f} us, {floor['p99_us'] - floor['median_us']:.1f} "
                  f"us over its median; the stream: "
                  + ", ".join(f"{b['p99_us'] - b['median_us']:.1f} us over its median "
                              f"{b['median_us']:.1f}" for b in stream))
        # The group's process high-water mark (its benchmarks and the latency
        # buffer together): an upper bound on the stream's own, over far fewer
        # samples than the target's 10^7 (scripts/stream_memory.py measures that).
        print(f"  streaming peak RSS < 50 MB over 10^7 samples: not measured here; this "
              f"process's high-water mark {rss:.0f} MB over "
              f"{min(b['samples'] for b in stream):,.0f} samples (scripts/stream_memory.py "
              f"measures the target)")
    else:
        print("  streaming latency p99 <= 20 us, streaming peak RSS < 50 MB: not run")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "build-bench/bench")
