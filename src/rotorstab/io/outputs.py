"""Writing an analysis to a folder: summary.json, modes.csv, results.nc and plots.

All files are rendered into a staging folder first and moved into place only
when every one of them has been written, so an error leaves no half-written
output (and no mix of old and new files from this run).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from rotorstab.results import ModalResults, save_figure


def ranges_text(summary: dict, form: str = "{:.2f}–{:.2f} rpm") -> str:
    """The unstable ranges of ``summary`` in words; never "none" where some speeds are unknown.

    >>> ranges_text({"unstable_ranges_rpm": [], "unknown_rotor_speeds_rpm": [200.0, 201.0]})
    'none found, but 2 speed(s) unknown (200.0–201.0 rpm: eigenvalues not finite)'
    """
    ranges = summary.get("unstable_ranges_rpm", [])
    text = ", ".join(form.format(a, b) for a, b in ranges) if ranges else None
    unknown = summary.get("unknown_rotor_speeds_rpm") or []
    if unknown:
        where = f"{min(unknown):.1f}–{max(unknown):.1f} rpm" if len(unknown) > 1 else f"{unknown[0]:.1f} rpm"
        tail = f"{len(unknown)} speed(s) unknown ({where}: eigenvalues not finite)"
        return f"{text}; {tail}" if text else f"none found, but {tail}"
    return text or "none in the sweep"


def summary_dict(results: ModalResults, title: str = "", source: str = "", deck_path: str | None = None,
                 requirement=None, parameters=None, damper_inoperative=()) -> dict:
    """The ``summary.json`` content of a modal analysis: the verdict (against ``requirement``,
    default stability over the sweep), the results, and the provenance (issue 7).
    ``damper_inoperative``: 1-based blades whose lag damper was out in this run (the deck's
    echoed input keeps its own values; the run's options and the Deutsch note use these)."""
    from rotorstab.provenance import deutsch_note, method_checks, provenance
    extra = json.loads(results.attrs.get("extra", "{}"))
    classical = extra.pop("classical", {})
    rpm = results.rotor_speed_rpm
    out = {
        "title": title,
        "source": source,
        "deck": deck_path,
        "method": results.method,
        "rotor_speed_rpm": {"start": float(rpm[0]), "stop": float(rpm[-1]), "count": int(rpm.size)},
        "unstable_ranges_rpm": results.unstable_ranges(),
        # speeds whose eigenvalues are not finite: neither stable nor unstable (issue 7)
        "unknown_rotor_speeds_rpm": [float(r) for r in rpm[np.isnan(results.max_real_part())]],
        "least_damped": results.least_damped(),
        "deutsch_min_lag_damping": {
            d: {"value": _finite(v.get("deutsch_min_lag_damping_n_m_s_per_rad")), "units": "N*m*s/rad"}
            for d, v in classical.items()},
        "coleman_critical_speed_rpm": {d: _finite(v.get("coleman_critical_speed_rpm")) for d, v in classical.items()},
        "coalescence_speed_rpm": {d: _finite(v.get("coalescence_speed_rpm")) for d, v in classical.items()},
        "checks": {k: _finite(v) for k, v in extra.items()},
        "units": {"real_part_per_s": "1/s", "frequency_hz": "Hz (damped, fixed-frame: |Im λ|/2π)",
                  "rotor_speed_rpm": "rpm"},
    }
    if parameters is None and deck_path is not None:
        try:
            from rotorstab.io.deck import load_deck

            parameters = load_deck(deck_path).parameters
        except Exception:       # a complex or unreadable deck: echo nothing rather than fail the run
            parameters = None
    out = {"verdict": results.verdict(requirement), **out}
    out_blades = sorted({int(i) for i in damper_inoperative})
    out["provenance"] = provenance(deck_path=deck_path, inputs=parameters, method=results.method,
                                   checks=method_checks(results),
                                   options={"damper_inoperative": out_blades} if out_blades else None)
    note = deutsch_note(out, parameters, out_blades)
    if note:
        out["deutsch_note"] = note
    return out


def report_markdown(summary: dict, fmt: str = "png", extra_figures=()) -> str:
    """A human-readable ``report.md`` from the summary, with the figures linked.

    >>> text = report_markdown({"title": "demo", "method": "mbc", "unstable_ranges_rpm": [[1.0, 2.0]],
    ...     "least_damped": {"label": "hub x", "real_part_per_s": -0.1, "damping_ratio": 0.01,
    ...     "frequency_hz": 2.0, "rotor_speed_rpm": 100.0}})
    >>> "1.00–2.00 rpm" in text
    True
    """
    from rotorstab.provenance import provenance_lines, verdict_lines

    lines = [f"# {summary.get('title') or 'rotorstab analysis'}", ""]
    if summary.get("verdict"):
        lines += verdict_lines(summary["verdict"])
    if summary.get("source"):
        lines += [f"Source: {summary['source']}", ""]
    lines += [f"- method: **{summary['method']}**"]
    if summary.get("damper_inoperative"):
        lines.append(f"- lag damper inoperative on blade(s): {', '.join(map(str, summary['damper_inoperative']))}")
    lines.append("- unstable ranges: " + ranges_text(summary, "**{:.2f}–{:.2f} rpm**"))
    ld = summary["least_damped"]
    lines.append(f"- least-damped coupled mode: {ld['label']}, Re λ = {ld['real_part_per_s']:.4g} 1/s, "
                 f"ζ = {ld['damping_ratio']:.4g}, {ld['frequency_hz']:.4g} Hz at {ld['rotor_speed_rpm']:.1f} rpm")
    deutsch = summary.get("deutsch_min_lag_damping", {})
    if deutsch:
        lines += ["", "| hub direction | Deutsch min. lag damper [N·m·s/rad] | Coleman critical speed [rpm] |"
                  " coalescence speed [rpm] |", "|---|---|---|---|"]
        for d, v in deutsch.items():
            cells = [v.get("value"), summary["coleman_critical_speed_rpm"].get(d),
                     summary["coalescence_speed_rpm"].get(d)]
            lines.append(f"| {d} | " + " | ".join("n/a" if c is None else f"{c:.4g}" for c in cells) + " |")
    if summary.get("comparison"):
        lines += ["", "| method | unstable ranges [rpm] | peak max Re λ [1/s] |", "|---|---|---|"]
        for name, entry in summary["comparison"].items():
            peak, at = entry["peak_max_real_part_per_s"], entry["peak_rotor_speed_rpm"]
            peak = (f"{peak:.4g} at {at:.1f} rpm" if peak is not None and math.isfinite(peak)
                    else "unknown (non-finite eigenvalues)")
            lines.append(f"| {name} | {ranges_text(entry, '{:.1f}–{:.1f}')} | {peak} |")
    if summary.get("deutsch_note"):
        lines += ["", summary["deutsch_note"]]
    for message in summary.get("warnings", []):
        lines += ["", f"> warning: {message}"]
    lines += [""] + [f"![{name}]({name}.{fmt})" for name in ("coleman", "damping", *extra_figures)]
    if summary.get("provenance"):
        lines += [""] + provenance_lines(summary["provenance"])
    return "\n".join(lines) + "\n"


def _finite(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_staged(out_dir, writers: dict, field: str = "--out", before_cleanup=None) -> list[Path]:
    """Write several files as one output folder, swapped in whole.

    ``writers`` maps a file name to a callable ``write(path)``. Every file is
    rendered into a staging folder beside ``out_dir``; only when all of them
    succeeded does the staging folder replace ``out_dir`` in one atomic rename
    (see :mod:`rotorstab.io.atomic`). A reader, or a run killed at any moment,
    sees either the earlier folder byte for byte or the complete new one, and
    never a mix of both runs' files. Returns the final paths.
    """
    from rotorstab.io.atomic import write_folder

    return write_folder(out_dir, writers, field=field, before_cleanup=before_cleanup)


def strict_json(data, path: str = ""):
    """``(clean, reasons)``: ``data`` with NaN/inf replaced by ``None`` and numpy scalars made plain.

    JSON has no NaN or Infinity; each replaced value gets a reason naming its place.

    >>> strict_json({"a": float("inf"), "b": [1.0, float("nan")]})
    ({'a': None, 'b': [1.0, None]}, ['a was inf (not representable in JSON), written as null', 'b[1] was nan (not representable in JSON), written as null'])
    """
    reasons: list[str] = []

    def clean(value, where):
        if isinstance(value, dict):
            return {str(k): clean(v, f"{where}.{k}" if where else str(k)) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [clean(v, f"{where}[{j}]") for j, v in enumerate(value)]
        if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
            return clean(value.tolist(), where)
        if isinstance(value, bool) or value is None or isinstance(value, (str, int)):
            return value
        if isinstance(value, float):
            if math.isfinite(value):
                return value
            reasons.append(f"{where} was {value} (not representable in JSON), written as null")
            return None
        if isinstance(value, complex):
            return clean({"real": value.real, "imag": value.imag}, where)
        return str(value)

    return clean(data, path), reasons


def write_json(path, data) -> None:
    """Strict JSON: NaN and inf are written as ``null`` with the reason added to ``warnings``."""
    clean, reasons = strict_json(data)
    if reasons and isinstance(clean, dict):
        clean["warnings"] = list(clean.get("warnings") or []) + reasons
    Path(path).write_text(json.dumps(clean, indent=2, allow_nan=False) + "\n")


def write_analysis(results: ModalResults, out_dir, summary: dict, fmt: str = "png", extra_figures: dict | None = None,
                   extra_writers: dict | None = None, warm=None) -> list[Path]:
    """Write summary.json, report.md, modes.csv, results.nc, coleman.FMT, damping.FMT (+ extra figures).

    Returns the final paths. Nothing appears in ``out_dir`` unless all files
    were produced. Two forked children (:class:`~rotorstab.io.figure_processes.FigureProcesses`)
    render the Coleman and damping figures, and the mode-shape figure,
    ``results.nc`` and ``modes.csv``, while this one writes the other files;
    ``warm``, a :class:`~rotorstab.io.figure_processes.WarmProcesses` entered
    before the analysis, provides children that have imported matplotlib
    meanwhile. ``extra_writers`` (e.g. ``report.html``, which embeds
    ``mode_shape.FMT``) run after the children have finished.
    """
    from rotorstab.io.figure_processes import FigureProcesses

    extra_figures = extra_figures or {}
    least = summary.get("least_damped") or {}
    # netCDF and CSV in a child too: xarray's and pandas' imports (~0.5 s each) stay out of this process
    background = FigureProcesses([(analysis_figures, results, fmt), (analysis_files, results, least, fmt)],
                                 optional={f"mode_shape.{fmt}"}, warm=warm)
    writers = {
        ".figures-started": background.start,
        "summary.json": lambda path: write_json(path, summary),
    }
    for name, fig in extra_figures.items():
        writers[f"{name}.{fmt}"] = lambda path, fig=fig: save_figure(fig, path, fmt)
    writers[".figures-done"] = background.finish

    def markdown(path):
        shown = (*extra_figures, *(["mode_shape"] if (path.parent / f"mode_shape.{fmt}").is_file() else []))
        path.write_text(report_markdown(summary, fmt, shown))

    writers["report.md"] = markdown
    writers.update(extra_writers or {})        # e.g. report.html, which embeds mode_shape.png
    try:
        return write_staged(out_dir, writers, before_cleanup=background.stop)
    finally:
        background.reap()


def analysis_figures(results: ModalResults, fmt: str) -> dict:
    """The writers of ``coleman.FMT`` and ``damping.FMT`` (one figure-process group)."""
    return {f"coleman.{fmt}": lambda path: save_figure(results.plot_coleman(), path, fmt),
            f"damping.{fmt}": lambda path: save_figure(results.plot_damping(), path, fmt)}


def analysis_files(results: ModalResults, least: dict, fmt: str) -> dict:
    """The writers of ``mode_shape.FMT`` (when the results carry shapes and a finite least-damped
    mode), ``results.nc`` and ``modes.csv`` (the other figure-process group)."""
    files = {}
    if results.has_variable("shape_real") and _finite(least.get("real_part_per_s")) is not None:
        files[f"mode_shape.{fmt}"] = lambda path: _save_mode_shape(results, least, path, fmt)
    files["results.nc"] = results.to_netcdf
    files["modes.csv"] = results.to_csv
    return files


def _save_mode_shape(results: ModalResults, least: dict, path, fmt: str) -> Path:
    """``mode_shape.FMT``: the least-damped mode's hub whirl, rotor view and histories."""
    from rotorstab.mode_shapes import plot_mode_shape

    return save_figure(plot_mode_shape(results, least["rotor_speed_rpm"], least["mode"]), path, fmt)
