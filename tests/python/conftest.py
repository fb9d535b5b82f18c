"""Shared paths and helpers of the Python tests. ctest sets LE_BIN_DIR (the
apps) and PYTHONPATH (the module in the build tree); run by hand:
PYTHONPATH=build/python LE_BIN_DIR=build/bin python -m pytest tests/python
"""
import json
import os
import subprocess
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(os.environ.get("LE_BIN_DIR", ROOT / "build" / "bin"))
SHARED = Path(os.environ.get("LE_SHARED_DATA", ROOT.parent / "shared" / "data"))
FISH = ROOT / "examples" / "fish"
SPHERE = SHARED / "synthetic" / "sphere_f1280_canonical_s0"
BROKEN = SHARED / "synthetic" / "broken"


def pytest_configure(config):
    # An editable install's import hook comes before PYTHONPATH, so without
    # this check ctest would test whatever _core that install last copied.
    build_tree = os.environ.get("LE_PYTHON_DIR")
    if build_tree:
        import layout_embedding._core as core
        if Path(build_tree).resolve() not in Path(core.__file__).resolve().parents:
            raise pytest.UsageError(f"imported {core.__file__}, not the build tree's module in {build_tree}: "
                                    "an editable install comes first (pip uninstall layout-embedding, "
                                    "or install without -e)")


def shared(path: Path) -> Path:
    # A failure, not a skip, as in the C++ tests: a missing file must not
    # turn a test into one that passes without asserting anything.
    if not path.exists():
        pytest.fail(f"shared test data {path} not found (the tests need ../shared/data)")
    return path


def run_app(name, *args, expect=0):
    """Runs one of the apps; returns the completed process."""
    exe = BIN / name
    if not exe.exists():
        pytest.fail(f"{exe} not built (LE_BIN_DIR names the apps' folder)")
    proc = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
    assert proc.returncode == expect, proc.stderr
    return proc


def app_report(name, out_dir, *args):
    run_app(name, *args, "--quiet", "--out", out_dir)
    return json.loads((Path(out_dir) / "report.json").read_text())


def cli_error(name, *args, expect=2):
    """The message after "error: " that the app prints for bad input (it
    must write nothing)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        proc = run_app(name, *args, "--quiet", "--out", out, expect=expect)
        assert not out.exists()
    lines = [l for l in proc.stderr.splitlines() if l.startswith("error: ")]
    assert len(lines) == 1, proc.stderr
    return lines[0][len("error: "):]
