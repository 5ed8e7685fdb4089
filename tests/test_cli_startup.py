"""The console script's start-up policies for a process of its own (``rotorstab.cli.main()``)."""

import os
import subprocess
import sys

import pytest


def _python(code, **env):
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path), **env))


@pytest.mark.parametrize("command, hidden", [("analyze", True), ("map", True), ("study", False)])
def test_dask_is_hidden_from_the_commands_that_never_use_it(command, hidden):
    """pint and xarray import dask only to recognise dask arrays; a command that makes none hides it
    (0.75 s of start-up), and ``study``, which runs on dask.distributed, keeps it."""
    pytest.importorskip("dask")
    code = ("import sys; from rotorstab.cli import _hide_dask; h = _hide_dask([%r, '--out', 'x']); "
            "import pint, numpy, xarray; xarray.Dataset({'a': ('x', numpy.zeros(2))}); "
            "print(h, sys.modules.get('dask') is not None)" % command)
    proc = _python(code)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == [str(hidden), str(not hidden)]


# printed by an atexit handler: the console script leaves through os._exit after running them
MAIN = ("import atexit, os, sys; sys.argv = ['rotorstab', 'examples']; from rotorstab.cli import main; "
        "atexit.register(lambda: print('BLAS', os.environ.get('OPENBLAS_NUM_THREADS'))); main(%s)")


@pytest.mark.parametrize("argv, user, expected", [("None", None, "1"), ("None", "2", "2"), ("['examples']", None, "None")])
def test_one_blas_thread_unless_the_user_chose(argv, user, expected):
    """The console script runs one OpenBLAS thread (a second one only spins beside the figure
    children); a user's OPENBLAS_NUM_THREADS wins, and an in-process ``main([...])`` changes nothing."""
    env = {} if user is None else {"OPENBLAS_NUM_THREADS": user}
    base = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    proc = subprocess.run([sys.executable, "-c", MAIN % argv], capture_output=True, text=True,
                          env=dict(base, PYTHONPATH=os.pathsep.join(sys.path), **env))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split()[-2:] == ["BLAS", expected]


def test_the_console_script_leaves_without_teardown_but_with_its_exit_handlers_and_output(tmp_path):
    """``main()`` ends its own process with os._exit (0.3 s of teardown saved): the atexit handlers
    still run, buffered output still arrives in full, and the exit status is the command's."""
    code = ("import atexit, sys; from rotorstab.cli import main; "
            "atexit.register(lambda: print('handler ran')); sys.argv = ['rotorstab'] + sys.argv[1:]; "
            "print('x' * 100000, end=''); main(); print('not reached')")
    ok = subprocess.run([sys.executable, "-c", code, "examples"], capture_output=True, text=True,
                        env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert ok.returncode == 0 and ok.stdout.startswith("x" * 100000) and "hammond" in ok.stdout
    assert ok.stdout.rstrip().endswith("handler ran") and "not reached" not in ok.stdout
    bad = subprocess.run([sys.executable, "-c", code, "analyze", "--example", "nope", "--out", str(tmp_path / "o")],
                         capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert bad.returncode == 2 and "unknown example" in bad.stderr and "handler ran" in bad.stdout
