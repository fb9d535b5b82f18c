"""The embedding time of one case from Python and from `embed`, five runs
each, alternating: docs/BENCHMARKS.md "Python module".

    PYTHONPATH=build/python build/python-venv/bin/python scripts/bench/python_vs_cli.py \
        build/bin/embed LAYOUT TARGET [LANDMARKS]

Both run branch-and-bound on one thread without a time limit, so they do the
same work; the figure compared is the search time each reports (embed_s of
report.json, Embedding.seconds), and the whole Python call as well.
"""
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import layout_embedding as le

embed_exe, layout, target = sys.argv[1:4]
landmarks = sys.argv[4] if len(sys.argv) > 4 else None
extra = ["--landmarks", landmarks] if landmarks else []
cli, py, py_call, costs = [], [], [], set()
for run in range(5):
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([embed_exe, layout, target, *extra, "--threads", "1", "--quiet", "--out", tmp + "/o"],
                       check=True)
        report = json.loads(Path(tmp, "o", "report.json").read_text())
    cli.append(report["timings"]["embed_s"])
    costs.add(round(report["cost"], 12))
    t = time.perf_counter()
    e = le.embed(layout, target, landmarks=landmarks, threads=1)
    py_call.append(time.perf_counter() - t)
    py.append(e.seconds)
    costs.add(round(e.cost, 12))
med = statistics.median
print(f"cost {sorted(costs)} (one value: both found the same embedding)")
print(f"embed (CLI) search  s: median {med(cli):.3f}  runs {' '.join(f'{x:.3f}' for x in cli)}")
print(f"Python search       s: median {med(py):.3f}  runs {' '.join(f'{x:.3f}' for x in py)}")
print(f"Python whole call   s: median {med(py_call):.3f}  runs {' '.join(f'{x:.3f}' for x in py_call)}")
print(f"Python / CLI search: {med(py) / med(cli):.3f}")
