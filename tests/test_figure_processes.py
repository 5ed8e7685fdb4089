"""Figure processes forked before the analysis (:class:`rotorstab.io.figure_processes.WarmProcesses`).

Each test checks something a broken implementation gets wrong: the group rendered by a warm child
(not the parent), an earlier child not held up by a later one, children without a group stopped,
a failed child's group rendered again here, a stop leaving no late file, and the CLI's outputs
identical whether the children were warm, forked late or absent.
"""

import json
import os
import subprocess
import sys
import time

import pytest

from rotorstab.io.atomic import write_folder
from rotorstab.io.figure_processes import FigureProcesses, WarmProcesses, can_fork
from tests.fresh_process import in_a_fresh_process

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="the figure children are forked (POSIX)")


def pid_writer(name, delay=0.0):
    """A recipe factory (module level, so it pickles): ``name`` gets the pid of the process that wrote it."""
    def write(path):
        time.sleep(delay)
        path.write_text(str(os.getpid()))
    return {name: write}


def modules_writer(name, probes):
    """A recipe factory: ``name`` gets which of ``probes`` the writing process had imported."""
    def write(path):
        path.write_text(json.dumps([m in sys.modules for m in probes]))
    return {name: write}


def failing_in_children(name, parent):
    """Fails in any process but ``parent``: the parent's re-render succeeds."""
    def write(path):
        if os.getpid() != parent:
            raise RuntimeError("child failed")
        path.write_text(str(os.getpid()))
    return {name: write}


def _reaped(pid):
    try:
        os.waitpid(pid, os.WNOHANG)
    except ChildProcessError:
        return True
    return False


def _a_warm_child_renders_its_group(tmp_path):
    assert can_fork(), "a fresh interpreter with one thread must be able to fork"
    with WarmProcesses(2, modules=()) as warm:
        pids = [pid for pid, _ in warm.children]
        assert warm.ready == 2
        background = FigureProcesses([(pid_writer, "a.txt"), (pid_writer, "b.txt")], warm=warm)
        write_folder(tmp_path / "o", {".start": background.start, ".done": background.finish},
                     before_cleanup=background.stop)
        assert warm.ready == 0
    writers = {int((tmp_path / "o" / n).read_text()) for n in ("a.txt", "b.txt")}
    assert writers == set(pids) and os.getpid() not in writers
    assert all(_reaped(pid) for pid in pids)


def test_a_warm_child_renders_its_group(tmp_path):
    in_a_fresh_process(_a_warm_child_renders_its_group, tmp_path)


def _each_child_imports_its_own_modules(tmp_path):
    assert can_fork(), "a fresh interpreter with one thread must be able to fork"
    probes = ("colorsys", "wave", "xarray")
    assert not any(m in sys.modules for m in probes)
    with WarmProcesses(3, modules=(("colorsys",), ("wave", "xarray"))) as warm:
        background = FigureProcesses([(modules_writer, n, probes) for n in ("a.json", "b.json", "c.json")],
                                     warm=warm)
        write_folder(tmp_path / "o", {".start": background.start, ".done": background.finish},
                     before_cleanup=background.stop)
    seen = [json.loads((tmp_path / "o" / n).read_text()) for n in ("a.json", "b.json", "c.json")]
    assert seen == [[True, False, False], [False, True, True], [False, True, True]]   # the last for the rest
    assert not any(m in sys.modules for m in probes)           # nothing imported here


def test_each_child_imports_its_own_modules(tmp_path):
    """The analysis's figure child needs no xarray or pandas (~0.7 s): each child imports its own list."""
    in_a_fresh_process(_each_child_imports_its_own_modules, tmp_path)


def test_the_coleman_and_damping_figures_need_no_xarray():
    """The first analysis child imports no xarray: its figures must be drawn from the plain arrays."""
    from rotorstab.io.figure_processes import ANALYSIS_MODULES

    assert "xarray" not in ANALYSIS_MODULES[0] and "xarray" in ANALYSIS_MODULES[1]
    probe = ("import sys, tempfile, rotorstab as rs; from rotorstab.analysis import kernels; kernels.set_policy('numpy')\n"
             "from rotorstab.io.outputs import analysis_figures\n"
             "r = rs.analyze(rs.load_example('hammond'), rotor_speed=[20.0, 26.0, 32.0], method='floquet')\n"
             "folder = __import__('pathlib').Path(tempfile.mkdtemp())\n"
             "[write(folder / name) for name, write in analysis_figures(r, 'png').items()]\n"
             "print(sorted(p.name for p in folder.iterdir()), 'xarray' in sys.modules, 'pandas' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["['coleman.png',", "'damping.png']", "False", "False"], out


def _an_earlier_child_is_not_held_up_by_a_later_one(tmp_path):
    assert can_fork(), "a fresh interpreter with one thread must be able to fork"
    with WarmProcesses(2, modules=()) as warm:
        first = warm.send((pid_writer, "a.txt"), tmp_path)
        assert first is not None and warm.ready == 1          # the second child still waits
        deadline = time.monotonic() + 20
        while not (tmp_path / "a.txt").exists() and time.monotonic() < deadline:
            time.sleep(0.02)
        assert (tmp_path / "a.txt").read_text() == str(first)
        _, status = os.waitpid(first, 0)
        assert os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0
        second = warm.children[0][0]
    assert _reaped(second)                                     # stopped when the block ended


def test_an_earlier_child_is_not_held_up_by_a_later_one(tmp_path):
    """The second child is forked while the first one's pipe is open; unless it closes that copy, the
    first child never sees the end of its group and waits for the second to exit."""
    in_a_fresh_process(_an_earlier_child_is_not_held_up_by_a_later_one, tmp_path)


def _children_without_a_group_are_stopped_on_an_error(tmp_path):
    assert can_fork(), "a fresh interpreter with one thread must be able to fork"
    with pytest.raises(ValueError):
        with WarmProcesses(2) as warm:
            pids = [pid for pid, _ in warm.children]
            raise ValueError("bad deck")
    assert len(pids) == 2 and all(_reaped(pid) for pid in pids) and warm.ready == 0


def test_children_without_a_group_are_stopped_on_an_error(tmp_path):
    in_a_fresh_process(_children_without_a_group_are_stopped_on_an_error, tmp_path)


def _a_group_that_does_not_pickle_gets_a_child_of_its_own(tmp_path):
    assert can_fork(), "a fresh interpreter with one thread must be able to fork"
    with WarmProcesses(1, modules=()) as warm:
        warm_pid = warm.children[0][0]
        background = FigureProcesses([{"a.txt": lambda p: p.write_text(str(os.getpid()))}], warm=warm)
        write_folder(tmp_path / "o", {".start": background.start, ".done": background.finish},
                     before_cleanup=background.stop)
        assert warm.ready == 1                                 # a lambda does not pickle: not sent
    writer = int((tmp_path / "o" / "a.txt").read_text())
    assert writer not in (os.getpid(), warm_pid)
    assert _reaped(warm_pid)


def test_a_group_that_does_not_pickle_gets_a_child_of_its_own(tmp_path):
    in_a_fresh_process(_a_group_that_does_not_pickle_gets_a_child_of_its_own, tmp_path)


def _the_group_of_a_failed_warm_child_is_rendered_here(tmp_path):
    assert can_fork(), "a fresh interpreter with one thread must be able to fork"
    with WarmProcesses(1, modules=()) as warm:
        background = FigureProcesses([(failing_in_children, "a.txt", os.getpid())], warm=warm)
        write_folder(tmp_path / "o", {".start": background.start, ".done": background.finish},
                     before_cleanup=background.stop)
        assert background.done == {0: False}                   # the child did fail
    assert (tmp_path / "o" / "a.txt").read_text() == str(os.getpid())


def test_the_group_of_a_failed_warm_child_is_rendered_here(tmp_path):
    in_a_fresh_process(_the_group_of_a_failed_warm_child_is_rendered_here, tmp_path)


def _a_stop_leaves_no_late_file(tmp_path):
    assert can_fork(), "a fresh interpreter with one thread must be able to fork"

    def fail(path):
        raise KeyboardInterrupt

    with WarmProcesses(1, modules=()) as warm:
        background = FigureProcesses([(pid_writer, "slow.txt", 2.0)], warm=warm)
        with pytest.raises(KeyboardInterrupt):
            write_folder(tmp_path / "o", {".start": background.start, "summary.json": fail},
                         before_cleanup=background.stop)
        assert not background.pids
    time.sleep(2.5)                                            # longer than the child would have taken
    assert list(tmp_path.iterdir()) == []


def test_a_stop_leaves_no_late_file(tmp_path):
    in_a_fresh_process(_a_stop_leaves_no_late_file, tmp_path)


def test_without_fork_there_are_no_warm_children(monkeypatch):
    monkeypatch.setenv("ROTORSTAB_SERIAL_OUTPUT", "1")
    with WarmProcesses(2) as warm:
        assert warm.ready == 0
        assert warm.send((pid_writer, "a.txt"), "/nonexistent") is None


def _cli(args, env):
    return subprocess.run([sys.executable, "-m", "rotorstab.cli", *args], capture_output=True, text=True, env=env)


@pytest.mark.parametrize("example", ["hammond-damper-out"])
def test_cli_outputs_do_not_depend_on_how_the_figures_were_rendered(tmp_path, example):
    """The console script (dask hidden, warm children) and a serial run (ROTORSTAB_SERIAL_OUTPUT: no
    child at all) write the same modes.csv and summary, and the same files."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    args = ["analyze", "--example", example, "--rpm", "200:300:51"]
    warm = _cli([*args, "--out", str(tmp_path / "warm")], env)
    serial = _cli([*args, "--out", str(tmp_path / "serial")], dict(env, ROTORSTAB_SERIAL_OUTPUT="1"))
    assert warm.returncode == 0 and serial.returncode == 0, warm.stderr + serial.stderr
    names = sorted(p.name for p in (tmp_path / "warm").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "serial").iterdir())
    assert {"coleman.png", "damping.png", "mode_shape.png", "results.nc", "modes.csv", "report.html"} <= set(names)
    assert (tmp_path / "warm" / "modes.csv").read_bytes() == (tmp_path / "serial" / "modes.csv").read_bytes()
    a, b = (json.loads((tmp_path / d / "summary.json").read_text()) for d in ("warm", "serial"))
    a.pop("provenance", None), b.pop("provenance", None)
    assert a == b
