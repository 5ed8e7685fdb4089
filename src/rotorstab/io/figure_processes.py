"""Figure processes: forked children that render an analysis's figures while the parent writes the rest.

Two ways to get such a child:

* :class:`FigureProcesses` forks one child per group of writers when the files
  are written (the staging folder exists), and each child imports matplotlib
  itself;
* :class:`WarmProcesses` forks the children *before* the analysis: each imports
  the plotting stack (:data:`PLOTTING_MODULES`, about 1.2 s on the reference
  machine) while the parent loads the deck and analyses, then waits on a pipe
  for its group. A group sent to a warm child is a picklable recipe
  ``(factory, *args)``, ``factory(*args)`` giving the ``{name: write(path)}``
  dict; the results travel pickled through the pipe (about 1 MB for a
  391-speed Floquet sweep).

Either way the parent waits for its direct children (``waitpid``), re-renders the
group of a child that failed, and stops the children before the staging folder
is removed, so no late file can appear (:mod:`rotorstab.io.atomic`).
"""

from __future__ import annotations

import os
import pickle
import threading
from pathlib import Path

#: What a warm child imports while the parent analyses: the figures' matplotlib
#: (without pyplot), xarray and pandas (``results.nc``, ``modes.csv``) and the plots.
PLOTTING_MODULES = ("matplotlib.figure", "matplotlib.backends.backend_agg", "matplotlib.collections",
                    "matplotlib.layout_engine", "xarray", "pandas", "rotorstab.results", "rotorstab.mode_shapes")
#: The imports of the two children of an analysis (:func:`rotorstab.io.outputs.write_analysis`, in the
#: order of its groups): the Coleman and damping figures need matplotlib only (they read the plain
#: arrays); the mode shape, ``results.nc`` and ``modes.csv`` need xarray and pandas too. Each child
#: imports what its group uses: xarray and pandas cost ~0.7 s of CPU, on a machine whose two cores the
#: parent and both children share.
ANALYSIS_MODULES = (tuple(m for m in PLOTTING_MODULES if m not in ("xarray", "pandas", "rotorstab.mode_shapes")),
                    PLOTTING_MODULES)


#: The niceness a warm child adds while it imports (and keeps, as an unprivileged process must): the
#: parent's analysis is the critical path and keeps its core; once it waits, the children have both.
WARM_NICENESS = 10


def can_fork() -> bool:
    """True where children may be forked: POSIX ``fork``, this process has one thread only (a
    fork copies no other thread, and a lock one of them holds would stay held in the child), and
    ``ROTORSTAB_SERIAL_OUTPUT`` is not set."""
    return (hasattr(os, "fork") and threading.active_count() == 1
            and not os.environ.get("ROTORSTAB_SERIAL_OUTPUT"))


def writers_of(group) -> dict:
    """The ``{name: write(path)}`` dict of a group: the dict itself or ``factory(*args)`` of a recipe."""
    if isinstance(group, dict):
        return dict(group)
    factory, *args = group
    return dict(factory(*args))


def render(writers: dict, folder: Path, optional=()) -> None:
    """Run every writer into ``folder``; an optional one that fails is left out, a required one raises."""
    for name, write in writers.items():
        try:
            write(folder / name)
        except Exception:
            if name not in optional:
                raise


class WarmProcesses:
    """Children forked before the analysis, each importing :data:`PLOTTING_MODULES` meanwhile.

    Use as a context manager around the command's work and pass it to
    :class:`FigureProcesses` (``warm=``), which sends each child its group with
    :meth:`send`; leaving the block stops and reaps every child that got none (an
    error, or fewer groups than children). Where children cannot be forked
    (:func:`can_fork`) there are none and every group goes the usual way.

    >>> with WarmProcesses(0) as warm:
    ...     warm.ready
    0
    """

    def __init__(self, count: int = 2, modules=PLOTTING_MODULES):
        self.count = count
        # one tuple of module names for every child, or one tuple per child (child k: modules[k], in the
        # order the groups are sent; the last tuple for any further child)
        modules = tuple(modules)
        self.modules = modules if modules and not isinstance(modules[0], str) else (modules,)
        self.children: list[tuple[int, int]] = []        # (pid, write end of its pipe), not yet sent

    @property
    def ready(self) -> int:
        """How many children wait for a group."""
        return len(self.children)

    def __enter__(self) -> "WarmProcesses":
        if self.count and can_fork():
            for _ in range(self.count):
                read, write = os.pipe()
                try:
                    pid = os.fork()
                except OSError:
                    os.close(read)
                    os.close(write)
                    break
                if pid == 0:                                  # the child never returns from here
                    os.close(write)
                    for _, earlier in self.children:          # else an earlier child would never see
                        os.close(earlier)                     # the end of its group: this one holds it open
                    _warm_child(read, self.modules[min(len(self.children), len(self.modules) - 1)])
                os.close(read)
                self.children.append((pid, write))
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def send(self, group, folder: Path, optional=()) -> int | None:
        """Hand ``group`` (a recipe ``(factory, *args)``) to a waiting child; its pid, now the caller's
        to wait for, or None (no child left, or the recipe does not pickle: render it another way)."""
        if not self.children or isinstance(group, dict):
            return None
        try:
            payload = pickle.dumps((tuple(group), str(folder), tuple(optional)), protocol=pickle.HIGHEST_PROTOCOL)
        except Exception:
            return None
        pid, write = self.children.pop(0)
        try:
            with os.fdopen(write, "wb") as pipe:                # the child reads it meanwhile, in a thread
                pipe.write(payload)
        except OSError:                                       # the child is gone: stop and reap it
            _kill_and_reap(pid)
            return None
        except BaseException:                                 # interrupted: nobody else knows this child
            _kill_and_reap(pid)
            raise
        return pid

    def close(self) -> None:
        """Stop and reap every child that got no group."""
        while self.children:
            pid, write = self.children.pop()
            try:
                os.close(write)
            except OSError:  # pragma: no cover - already closed
                pass
            _kill_and_reap(pid)


def _kill_and_reap(pid: int) -> None:
    import signal

    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:  # pragma: no cover - already gone
        pass
    try:
        os.waitpid(pid, 0)
    except ChildProcessError:  # pragma: no cover - reaped elsewhere
        pass


def _warm_child(read: int, modules) -> None:
    """A warm child: import ``modules`` while a thread reads the group from the pipe, render it, leave.

    Exits 0 when every file was written (or no group came: end of file), 1 otherwise; never returns
    and never runs the parent's clean-up (``os._exit``)."""
    status = 1
    try:
        die_with_parent()
        try:
            os.nice(WARM_NICENESS)           # the parent's analysis first: these imports take the spare time
        except OSError:  # pragma: no cover - not permitted
            pass
        chunks: list[bytes] = []
        reader = threading.Thread(target=_read_all, args=(read, chunks), daemon=True)
        reader.start()                       # the parent's write never blocks on a child still importing
        _import(modules)
        reader.join()
        payload = b"".join(chunks)
        if payload:
            group, folder, optional = pickle.loads(payload)
            render(writers_of(group), Path(folder), set(optional))
        status = 0
    except BaseException:
        pass
    finally:
        os._exit(status)


def _read_all(fd: int, chunks: list) -> None:
    with os.fdopen(fd, "rb") as pipe:
        chunks.append(pipe.read())


def _import(modules) -> None:
    import importlib

    import matplotlib

    matplotlib.use("Agg")
    for name in modules:
        try:
            importlib.import_module(name)
        except Exception:  # pragma: no cover - the group's own import then says what is missing
            pass


class FigureProcesses:
    """Render groups of writers in forked children (one per group) while the parent writes the other files.

    ``groups``: a dict (one group), or a sequence of dicts and recipes
    ``(factory, *args)`` (see :func:`writers_of`). Each child writes into the
    staging folder (figures atomically, through :func:`~rotorstab.results.save_figure`)
    and exits 0 only when every file of its group was written; :meth:`finish`
    waits for them and re-renders in this process the group of a child that
    failed or could not be started (no ``fork``, other threads running,
    ``ROTORSTAB_SERIAL_OUTPUT`` set), so errors surface here as before. A recipe
    goes to a child of ``warm`` (:class:`WarmProcesses`) when one waits; other
    groups get a child forked in :meth:`start`. On two or more cores the figures
    overlap each other and the parent's files (``benchmarks/bench_outputs.py``).
    :meth:`start` and :meth:`finish` take the marker path of a ``write_folder``
    entry that writes nothing.
    """

    def __init__(self, groups, optional=(), warm: WarmProcesses | None = None):
        self.recipes = [groups] if isinstance(groups, dict) else [g for g in groups if g]
        self.groups = [writers_of(g) for g in self.recipes]
        self.optional = set(optional)
        self.warm = warm
        self.pids: dict[int, int] = {}                 # group index → child pid
        self.done: dict[int, bool] = {}                # group index → the child exited 0
        self.folder = None

    def start(self, marker: Path) -> None:
        self.folder = marker.parent
        for index, recipe in enumerate(self.recipes):
            pid = self.warm.send(recipe, self.folder, self.optional) if self.warm is not None else None
            if pid is not None:
                self.pids[index] = pid
        if not can_fork():
            return
        for index, group in enumerate(self.groups):
            if index in self.pids:
                continue
            try:
                pid = os.fork()
            except OSError:
                return                                 # the rest is rendered here by finish()
            if pid == 0:                               # the child: render, then leave without cleanup
                status = 1
                try:
                    die_with_parent()
                    render(group, self.folder, self.optional)
                    status = 0
                except BaseException:
                    pass
                finally:
                    os._exit(status)
            self.pids[index] = pid

    def finish(self, marker: Path) -> None:
        """Wait for the children; render here what they did not write. An optional figure that fails
        is left out (``report.html`` then says why), a required one raises."""
        self._wait()
        for index, group in enumerate(self.groups):
            ok = self.done.get(index, False)
            for name, write in group.items():
                if ok and (self.folder / name).is_file():
                    continue
                if name in self.optional and ok:
                    continue                       # the child tried and failed: the report retries and says why
                try:
                    write(self.folder / name)
                except Exception:
                    if name not in self.optional:
                        raise

    def _wait(self) -> None:
        for index, pid in list(self.pids.items()):
            # forgotten only once reaped: an interruption inside waitpid leaves it to stop() to kill
            try:
                _, status = os.waitpid(pid, 0)
                ok = os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0
            except ChildProcessError:
                ok = False
            del self.pids[index]
            self.done[index] = ok

    def stop(self) -> None:
        """Stop the children still running (an error or an interruption here) and wait for them, before
        the staging folder they write into is removed: no late file, no folder left behind."""
        import signal

        for pid in self.pids.values():
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        self._wait()

    def reap(self) -> None:
        """Wait for children still running (an earlier writer failed): no zombie, no late writes."""
        self._wait()


def die_with_parent() -> None:
    """Linux: have the kernel stop this (child) process when its parent dies (PR_SET_PDEATHSIG)."""
    import signal
    import sys

    if sys.platform.startswith("linux"):
        try:
            import ctypes

            ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL))   # PR_SET_PDEATHSIG = 1
        except Exception:  # pragma: no cover - best effort
            pass
