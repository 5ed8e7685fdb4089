"""Command-line interface. Thin: parse, call the library, write files.

One module per command in this package (``rotorstab.cli.analyze`` …), option
parsing shared in :mod:`rotorstab.cli.options`; commands know models only
through the study layer (:mod:`rotorstab.study`).

Every :class:`~rotorstab.errors.RotorstabError` becomes one line on stderr and
exit status 2; nothing is written in that case.
"""

from __future__ import annotations

import os
import signal
import sys


def _interrupted_at_start_up(signum, frame):  # pragma: no cover - exercised by a subprocess test
    # Nothing to clean up while modules load: one line and exit status 130 (128 + SIGINT).
    os.write(2, b"error: interrupted\n")
    os._exit(130)


if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
    signal.signal(signal.SIGINT, _interrupted_at_start_up)


class Interrupted(BaseException):
    """Raised by the SIGINT handler while a command runs (not a KeyboardInterrupt, which click would swallow)."""


def _raise_interrupted(signum, frame):
    raise Interrupted()


import typer  # noqa: E402  (after the start-up SIGINT handler)
from rich.console import Console

from rotorstab.errors import RotorstabError

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="rotorstab: helicopter ground and air resonance analysis.")
console = Console()
err_console = Console(stderr=True)


def _version(value: bool) -> None:
    if value:
        from rotorstab import __version__

        console.print(f"rotorstab {__version__}")
        raise typer.Exit()


@app.callback()
def _root(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="Print the version and exit.")) -> None:
    """rotorstab: helicopter ground and air resonance analysis."""


#: Command modules, each with ``register(app)``; one module per command (group).
COMMANDS = ("examples", "analyze", "map", "simulate", "experiment", "study", "report")


def _register_commands() -> None:
    import importlib

    for name in COMMANDS:
        importlib.import_module(f"rotorstab.cli.{name}").register(app)


_register_commands()


def _kernel_notice() -> None:
    """One line, once, when the numerical kernels get compiled; CLI runs never wait for that compile
    (policy "auto": a cold cache runs the numpy scheme while the kernel compiles in the background)."""
    global _notice_registered
    if _notice_registered:
        return
    _notice_registered = True
    from rotorstab.analysis import notices

    notices.front_end_policy = "auto"
    notices.on_compile(lambda: err_console.print("compiling numerical kernels (once per machine)…",
                                                 highlight=False, markup=False))


_notice_registered = False


def _run(argv, click_exceptions, abort) -> None:
    """Run the command; every outcome ends in SystemExit with the documented status."""
    try:
        code = app(args=argv, standalone_mode=False, prog_name="rotorstab")
    except RotorstabError as exc:
        _one_line(f"error: {exc}")
        sys.exit(2)
    except (Interrupted, KeyboardInterrupt, abort):
        _one_line("error: interrupted")
        sys.exit(130)
    except click_exceptions.UsageError as exc:
        if type(exc).__name__ == "NoArgsIsHelpError":     # the help is already printed
            sys.exit(2)
        command = exc.ctx.command_path if exc.ctx is not None else "rotorstab"
        _one_line(f"error: {exc.format_message()} (see '{command} --help')")
        sys.exit(2)
    except click_exceptions.ClickException as exc:
        _one_line(f"error: {exc.format_message()}")
        sys.exit(2)
    except BrokenPipeError:
        sys.exit(1)
    except MemoryError:
        _one_line("error: out of memory; reduce the sweep, map or duration (see rotorstab.limits)")
        sys.exit(1)
    except Exception as exc:
        if os.environ.get("ROTORSTAB_DEBUG"):
            raise
        _one_line(f"internal error: {type(exc).__name__}: {exc} (set ROTORSTAB_DEBUG=1 for the traceback)")
        sys.exit(1)
    sys.exit(code if isinstance(code, int) else 0)     # as typer's standalone mode did: always SystemExit


#: The commands that use dask (``dask.distributed``); every other command hides it, see :func:`_hide_dask`.
USES_DASK = ("study",)


def _hide_dask(args: list[str]) -> bool:
    """Hide dask from a process that runs one command which never uses it; True if hidden.

    pint (``pint.compat``) and xarray (its duck-array check, on the first Dataset)
    import dask whenever it is installed, only to recognise dask arrays: about
    0.75 s of every run on the reference machine, a seventh of a warm
    ``rotorstab analyze``. A ``None`` entry in :data:`sys.modules` makes
    ``import dask`` raise ImportError, which both treat as "not installed". Only
    a process of its own does this (never an in-process ``main([...])``, whose
    caller may use dask), and not for :data:`USES_DASK` or a dask already imported.
    """
    command = next((a for a in args if not a.startswith("-")), None)
    if command is None or command in USES_DASK or "dask" in sys.modules:
        return False
    sys.modules["dask"] = None
    return True


def _one_blas_thread() -> None:
    """One OpenBLAS thread in a process of its own, unless the user set ``OPENBLAS_NUM_THREADS``.

    The products of the CLI's analyses are small (blocks of lanes of a 12-state
    system, per-speed eigenproblems): a second BLAS thread gains nothing, and it
    spins while the figure children (:class:`~rotorstab.io.figure_processes.WarmProcesses`)
    hold the other core, which cost the default ``analyze`` 0.9 s of CPU (2.0 →
    3.1 s, ``benchmarks/bench_first_run.py``). Set before numpy is first imported,
    which reads it once; study workers (separate processes) inherit it, as Dask advises.
    """
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def own_process(args: list[str]) -> None:
    """The start-up of a process that runs one command (``args``, without the program name) and
    exits: :func:`_hide_dask` and :func:`_one_blas_thread`, before anything imports numpy.
    :func:`main` calls it for the console script; ``benchmarks/bench_first_run.py`` too."""
    _hide_dask(args)
    _one_blas_thread()


def main(argv: list[str] | None = None) -> None:
    """Entry point of the ``rotorstab`` console script."""
    if argv is None:
        own_process(sys.argv[1:])
    _kernel_notice()
    try:
        from typer._click import exceptions as click_exceptions  # typer >= 0.20 bundles its own click
    except ImportError:  # pragma: no cover - older typer on the real click
        from click import exceptions as click_exceptions
    abort = getattr(click_exceptions, "Abort", Interrupted)

    signal.signal(signal.SIGINT, _raise_interrupted)   # from here on, cleanup (finally) runs before exit
    try:
        _run(argv, click_exceptions, abort)
    except SystemExit as exc:
        if argv is None:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            _leave(exc.code)
        raise
    finally:
        if argv is None:        # a process of its own: the work is done (or failed and said so); a Ctrl-C now
            signal.signal(signal.SIGINT, signal.SIG_IGN)   # would only kill the interpreter's teardown (exit -2)


def _leave(code) -> None:
    """End a process of its own now, without the interpreter's teardown; returns only where it cannot.

    Freeing every module and object at exit costs about 0.3 s of each run on the
    reference machine (measured from the end of :func:`main` to the end of the
    process: 0.30-0.34 s, against 0.02 s this way). What a normal exit does that
    matters still happens: the ``atexit`` handlers run (the deferred kernel compile,
    logging), and stdout and stderr are flushed. Every output file is already
    closed (written atomically), every figure child reaped. Returns, leaving it to
    the normal exit, when another thread still runs (a normal exit would join it)
    or Python has no ``atexit._run_exitfuncs``.
    """
    import atexit
    import threading

    run_exit_handlers = getattr(atexit, "_run_exitfuncs", None)
    if run_exit_handlers is None or threading.active_count() > 1:
        return
    if code is None:
        status = 0
    elif isinstance(code, int):
        status = code
    else:                                   # as Python does for sys.exit("text")
        print(code, file=sys.stderr)
        status = 1
    run_exit_handlers()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except Exception:                   # a closed pipe: nothing more can be said
            pass
    os._exit(status)


def _one_line(text: str) -> None:
    """Print ``text`` to stderr on one line, whatever it contains."""
    err_console.print(" ".join(str(text).split()), highlight=False, markup=False, soft_wrap=True)


if __name__ == "__main__":
    main()
