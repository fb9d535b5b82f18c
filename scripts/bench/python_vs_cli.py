"""Branch-and-bound's speed from Python and from `embed` on one case, five
runs each, alternating: docs/BENCHMARKS.md "Python module".

    PYTHONPATH=build/python build/python-venv/bin/python scripts/bench/python_vs_cli.py \
        build/bin/embed LAYOUT TARGET [LANDMARKS] [--time-limit S]

Both search on one thread for the same time limit (default 5 s) on a case
whose gap does not close in that time (the bundled fish), so both run the
whole limit and the figure compared is the states expanded per second of
search (nodes over embed_s of report.json, over Embedding.seconds): the
module's signal and progress checks would show as fewer nodes.
"""
import argparse
import json
import statistics
import subprocess
import tempfile
from pathlib import Path

import layout_embedding as le

parser = argparse.ArgumentParser()
parser.add_argument("embed_exe")
parser.add_argument("layout")
parser.add_argument("target")
parser.add_argument("landmarks", nargs="?")
parser.add_argument("--time-limit", type=float, default=5.0)
args = parser.parse_args()
extra = ["--landmarks", args.landmarks] if args.landmarks else []
cli, py = [], []
for run in range(5):
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([args.embed_exe, args.layout, args.target, *extra, "--threads", "1", "--time-limit",
                        str(args.time_limit), "--quiet", "--out", tmp + "/o"], check=True, stderr=subprocess.DEVNULL)
        report = json.loads(Path(tmp, "o", "report.json").read_text())
    assert not report["proven"], "the gap closed: pick a longer case or a shorter limit"
    cli.append(report["nodes"] / report["timings"]["embed_s"])
    e = le.embed(args.layout, args.target, landmarks=args.landmarks, threads=1, time_limit=args.time_limit)
    assert not e.proven, "the gap closed: pick a longer case or a shorter limit"
    py.append(e.details["nodes"] / e.seconds)
med = statistics.median
print(f"embed (CLI) nodes/s: median {med(cli):.1f}  runs {' '.join(f'{x:.1f}' for x in cli)}")
print(f"Python      nodes/s: median {med(py):.1f}  runs {' '.join(f'{x:.1f}' for x in py)}")
print(f"Python / CLI: {med(py) / med(cli):.3f}")
