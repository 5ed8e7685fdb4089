"""Output folders: checked before computing, swapped in whole, strict JSON, and safe under SIGKILL.

The kill test is the independent route: a real child process killed (SIGKILL) at random
moments while it rewrites a folder; after every kill the folder must hold one complete
version, byte for byte, never a mix."""

import json
import os
import random
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from rotorstab.errors import InputError
from rotorstab.io.atomic import MARKER, check_output_folder, clean_stale, write_folder
from rotorstab.io.outputs import strict_json, write_json
from tests.fresh_process import in_a_fresh_process


def snapshot(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_check_refuses_bad_folders(tmp_path, monkeypatch):
    (tmp_path / "file").write_text("x")
    (tmp_path / "foreign").mkdir()
    (tmp_path / "foreign" / "thesis.tex").write_text("precious")
    monkeypatch.chdir(tmp_path)
    for out, fragment in [("", "empty string"), ("  ", "empty string"), (".", "current folder"),
                          ("..", "current folder"), ("file", "not a folder"), ("file/sub", "is a file"),
                          ("file/a/b", "is a file"), ("foreign", "not a rotorstab output folder")]:
        with pytest.raises(InputError) as info:
            check_output_folder(out)
        assert str(info.value).startswith("--out: ") and fragment in str(info.value), (out, str(info.value))
    assert (tmp_path / "foreign" / "thesis.tex").read_text() == "precious"
    assert check_output_folder("new/deeper") == Path("new/deeper")


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write anywhere")
def test_check_refuses_unwritable(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        with pytest.raises(InputError, match="permission denied"):
            check_output_folder(locked / "out")
    finally:
        locked.chmod(0o700)


def test_swap_replaces_whole_folder(tmp_path):
    out = tmp_path / "out"
    write_folder(out, {"coleman.svg": lambda p: p.write_text("old svg"), "summary.json": lambda p: p.write_text("1")})
    write_folder(out, {"coleman.png": lambda p: p.write_bytes(b"png"), "summary.json": lambda p: p.write_text("2")})
    assert sorted(snapshot(out)) == [MARKER, "coleman.png", "summary.json"]   # the old svg is gone
    assert (out / "summary.json").read_text() == "2"
    assert [p.name for p in tmp_path.iterdir()] == ["out"]                      # no staging left


def test_late_failure_keeps_earlier_result(tmp_path):
    out = tmp_path / "out"
    write_folder(out, {f"f{i}.txt": (lambda p, i=i: p.write_text(f"old {i}")) for i in range(6)})
    before = snapshot(out)

    def fail(path):
        raise RuntimeError("figure failed")

    writers = {f"f{i}.txt": (lambda p, i=i: p.write_text(f"new {i}")) for i in range(4)}
    writers["f4.txt"] = fail
    with pytest.raises(RuntimeError):
        write_folder(out, writers)
    assert snapshot(out) == before
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


def test_stale_staging_removed_and_retired_restored(tmp_path):
    out = tmp_path / "out"
    dead = 2 ** 22 + 12345                       # above pid_max on this kind of system: never alive
    stale = tmp_path / f".out.rotorstab-staging-{dead}-abcd"
    stale.mkdir()
    (stale / "half.csv").write_text("1,2")
    retired = tmp_path / f".out.rotorstab-old-{dead}-abcd"
    retired.mkdir()
    (retired / "summary.json").write_text("earlier")
    (retired / MARKER).write_text("")
    clean_stale(out)
    assert not stale.exists() and (out / "summary.json").read_text() == "earlier"
    write_folder(out, {"a": lambda p: p.write_text("new")})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_strict_json_writes_null_with_reason(tmp_path):
    import numpy as np

    write_json(tmp_path / "s.json", {"least_damped": {"real_part_per_s": float("inf")}, "count": np.int64(3),
                                      "x": np.float64("nan"), "warnings": ["earlier"]})
    text = (tmp_path / "s.json").read_text()
    assert "Infinity" not in text and "NaN" not in text
    data = json.loads(text)
    assert data["least_damped"]["real_part_per_s"] is None and data["count"] == 3 and data["x"] is None
    assert data["warnings"][0] == "earlier" and "least_damped.real_part_per_s was inf" in data["warnings"][1]
    assert strict_json([1e400])[0] == [None]


CHILD = textwrap.dedent("""
    import sys, time, types
    # Load only rotorstab.io.atomic (and errors), not the package's numerical imports: a fast start.
    package = types.ModuleType("rotorstab")
    package.__path__ = [sys.argv[3]]
    sys.modules["rotorstab"] = package
    from rotorstab.io.atomic import write_folder
    out = sys.argv[1]
    version = int(sys.argv[2])
    print("ready", flush=True)
    while True:
        version += 1
        names = [f"f{i}.bin" for i in range(1 + version % 5)]
        def slow(path, v=version):
            path.write_bytes(str(v).encode() * 200000)
            time.sleep(0.002)
        write_folder(out, {name: slow for name in names} | {"version.txt": lambda p, v=version: p.write_text(str(v))})
""")


SRC = Path(__file__).resolve().parents[1] / "src"


def consistent(folder: Path) -> int:
    """The version held by ``folder``; fails if it is a mix or incomplete."""
    files = snapshot(folder)
    version = int(files.pop("version.txt").decode())
    files.pop(MARKER)
    assert sorted(files) == [f"f{i}.bin" for i in range(1 + version % 5)], (version, sorted(files))
    for content in files.values():
        assert content == str(version).encode() * 200000
    return version


def test_sigkill_leaves_earlier_or_complete_new_result(tmp_path):
    out = tmp_path / "out"
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    env = dict(os.environ, PYTHONPATH=str(SRC))
    rng = random.Random(14)
    version = 0
    write_folder(out, {"version.txt": lambda p: p.write_text("0"), "f0.bin": lambda p: p.write_bytes(b"0" * 200000)})
    seen = set()
    for _ in range(6):
        child = subprocess.Popen([sys.executable, str(script), str(out), str(version), str(SRC / "rotorstab")], env=env,
                                 stdout=subprocess.PIPE, text=True)
        assert child.stdout.readline().strip() == "ready"
        time.sleep(rng.uniform(0.0, 0.3))                 # a random moment of writing
        child.send_signal(signal.SIGKILL)
        child.wait()
        version = consistent(out)
        seen.add(version)
    assert len(seen) > 1                                   # the child really did rewrite the folder
    write_folder(out, {"version.txt": lambda p: p.write_text("1"), "f0.bin": lambda p: p.write_bytes(b"0")})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["child.py", "out"]   # leftovers cleaned


def _failed_write_stops_the_figure_child_before_removing_the_staging_folder(tmp_path):
    from rotorstab.io.figure_processes import FigureProcesses, can_fork

    assert can_fork(), "a fresh interpreter with one thread must be able to fork"

    def slow(path):                                  # a figure that takes a while, then writes
        time.sleep(2.0)
        path.write_text("late")

    background = FigureProcesses({"slow.txt": slow})

    def fail(path):
        assert background.pids                       # the child is running
        raise KeyboardInterrupt

    out = tmp_path / "o"
    with pytest.raises(KeyboardInterrupt):
        write_folder(out, {".start": background.start, "summary.json": fail}, before_cleanup=background.stop)
    assert not background.pids                       # stopped and reaped
    time.sleep(2.5)                                  # longer than the child would have taken
    assert [p.name for p in tmp_path.iterdir()] == []


@pytest.mark.skipif(not hasattr(os, "fork"), reason="the figure child is forked (POSIX)")
def test_failed_write_stops_the_figure_child_before_removing_the_staging_folder(tmp_path):
    """A writer fails (or Ctrl-C arrives) while the forked figure child is still rendering into the
    staging folder: the child is stopped first, so it can neither leave a half-removed staging folder
    nor write late files (CI once found ``.o.rotorstab-staging-*`` left after SIGINT). In a fresh
    interpreter (:mod:`tests.fresh_process`), so that the child is really forked."""
    in_a_fresh_process(_failed_write_stops_the_figure_child_before_removing_the_staging_folder, tmp_path)


def _interrupt_while_waiting_for_the_children_still_stops_them(tmp_path):
    import signal

    from rotorstab.io.figure_processes import FigureProcesses as _FigureProcess, can_fork

    assert can_fork(), "a fresh interpreter with one thread must be able to fork"

    def slow(path):
        time.sleep(3.0)
        path.write_text("late")

    background = _FigureProcess([{"a.txt": slow}, {"b.txt": slow}])
    marker = tmp_path / ".figures-started"
    background.start(marker)
    assert len(background.pids) == 2
    pids = list(background.pids.values())

    class Alarm(Exception):
        pass

    def ring(*_):
        raise Alarm

    previous = signal.signal(signal.SIGALRM, ring)
    signal.setitimer(signal.ITIMER_REAL, 0.3)
    try:
        with pytest.raises(Alarm):
            background.finish(marker)                # interrupted inside waitpid
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    assert sorted(background.pids.values()) == sorted(pids)   # still known
    background.stop()
    assert not background.pids
    for pid in pids:
        with pytest.raises(ChildProcessError):
            os.waitpid(pid, 0)                       # reaped
    time.sleep(3.5)
    assert not (tmp_path / "a.txt").exists() and not (tmp_path / "b.txt").exists()


@pytest.mark.skipif(not hasattr(os, "fork"), reason="the figure children are forked (POSIX)")
def test_interrupt_while_waiting_for_the_children_still_stops_them(tmp_path):
    """Ctrl-C while the parent waits in ``waitpid`` for a figure child: the child is not forgotten
    before it is reaped, so the cleanup (``stop``) kills it and no late file appears (the CLI once
    left ``.o.rotorstab-staging-*`` when SIGINT landed in that wait)."""
    in_a_fresh_process(_interrupt_while_waiting_for_the_children_still_stops_them, tmp_path)
