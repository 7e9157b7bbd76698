"""The outcomes of the learning tests (tests/test_learning.py) over many seeds, threads and CPU kernels.

A short learning run amplifies the rounding of the CPU's kernels into a different policy, so a
learning test's threshold must hold for every seed and kernel set, not just the ones of one machine.
This runs each test's training (the test's own ``train`` function) for seeds 0..N-1 and writes one
JSON line per run (resumable: runs already in the output are skipped). ``--report`` prints, per
test case, the worst, median and best return after training, next to the test's threshold.

    python benchmarks/learning_test_spread.py --seeds 10 --threads 1 --out benchmarks/results/learning_spread.jsonl
    ATEN_CPU_CAPABILITY=avx2 MKL_ENABLE_INSTRUCTIONS=AVX2 ONEDNN_MAX_CPU_ISA=AVX2 python benchmarks/learning_test_spread.py ...
    python benchmarks/learning_test_spread.py --report benchmarks/results/learning_spread.jsonl

``--broken`` trains with learning_rate = 0, to show that the thresholds fail when learning does.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import statistics
from pathlib import Path

import torch as th

ROOT = Path(__file__).resolve().parents[1]
#: The variables that force torch, MKL and oneDNN onto other kernels (a stand-in for another CPU).
KERNEL_VARIABLES = ("ATEN_CPU_CAPABILITY", "MKL_ENABLE_INSTRUCTIONS", "ONEDNN_MAX_CPU_ISA")


def _learning_tests():
    spec = importlib.util.spec_from_file_location("test_learning", ROOT / "tests" / "test_learning.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--cases", default="", help="comma-separated case names (default: all)")
    parser.add_argument("--broken", action="store_true", help="learning_rate = 0")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "learning_spread.jsonl")
    parser.add_argument("--report", type=Path, help="print the summary of this output and exit")
    args = parser.parse_args()
    tests = _learning_tests()
    if args.report:
        report(args.report, tests)
        return
    th.set_num_threads(args.threads)
    kernels = "/".join(os.environ.get(k, "-") for k in KERNEL_VARIABLES)
    setting = dict(threads=args.threads, kernels=kernels, capability=th.backends.cpu.get_cpu_capability(), broken=args.broken)
    done = set()
    if args.out.exists():
        for line in args.out.read_text().splitlines():
            row = json.loads(line)
            done.add((row["case"], row["seed"], json.dumps(row["setting"], sort_keys=True)))
    wanted = set(filter(None, args.cases.split(",")))
    for case, run in tests.CASES.items():
        if wanted and case not in wanted:
            continue
        for seed in range(args.seeds):
            if (case, seed, json.dumps(setting, sort_keys=True)) in done:
                continue
            kwargs = dict(learning_rate=0.0) if args.broken else {}
            before, after = run(seed, **kwargs)
            row = dict(case=case, seed=seed, setting=setting, before=before, after=after)
            with open(args.out, "a") as f:
                f.write(json.dumps(row) + "\n")
            print(json.dumps(row), flush=True)


def report(path: Path, tests) -> None:
    rows = [json.loads(line) for line in path.read_text().splitlines()]
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        s = row["setting"]
        groups.setdefault((row["case"], s["broken"], s["threads"], s["capability"], s["kernels"]), []).append(row)
    columns = ["case", "lr = 0", "threads", "torch CPU capability", "forced kernels", "seeds"]
    columns += ["worst after", "median after", "best after", "worst after - before", "threshold"]
    print("| " + " | ".join(columns) + " |")
    print("|" + "---|" * len(columns))
    for (case, broken, threads, capability, kernels), group in sorted(groups.items()):
        after = [r["after"] for r in group]
        gain = [r["after"] - r["before"] for r in group]
        print(
            f"| {case} | {'yes' if broken else 'no'} | {threads} | {capability} | {kernels} | {len(group)} | "
            f"{min(after):.4f} | {statistics.median(after):.4f} | {max(after):.4f} | {min(gain):.4f} | "
            f"{tests.THRESHOLDS[case]} |"
        )


if __name__ == "__main__":
    main()
