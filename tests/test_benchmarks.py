"""Every benchmark still imports what it uses (the tests' helpers moved to tests/support
once, and a benchmark that no longer starts prints no figure): each module's top level
runs in a Python of its own, its main does not."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHECK = "import runpy, sys; runpy.run_path(sys.argv[1], run_name='sph1d_import_check')"


def test_every_benchmark_imports():
    paths = sorted((ROOT / "benchmarks").glob("*.py"))
    assert len(paths) >= 10
    procs = {p.name: subprocess.Popen([sys.executable, "-c", CHECK, str(p)], cwd="/", stdout=subprocess.PIPE,
                                      stderr=subprocess.PIPE, text=True) for p in paths}
    failed = {}
    for name, proc in procs.items():
        _, err = proc.communicate(timeout=300)
        if proc.returncode != 0:
            failed[name] = err.strip().splitlines()[-1:]
    assert failed == {}
