"""Run a test scenario in a new interpreter, for tests of forked children.

The test process may hold threads (a dask client of an earlier test module leaves some), and a
process with threads forks no figure child (``rotorstab.io.figure_processes.can_fork``): run there,
such a scenario would be skipped or pass without forking. ``body`` is a module-level function of a
test module taking ``tmp_path``; an assertion failing in it fails the test with its traceback.
"""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def in_a_fresh_process(body, tmp_path) -> None:
    code = ("import importlib, pathlib, sys; sys.path[:0] = [%r, %r]; "
            "importlib.import_module(%r).%s(pathlib.Path(%r))"
            % (str(ROOT), str(ROOT / "src"), body.__module__, body.__name__, str(tmp_path)))
    env = {k: v for k, v in os.environ.items() if k != "ROTORSTAB_SERIAL_OUTPUT"}
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
