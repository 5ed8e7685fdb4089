"""``rotorstab analyze``: the main job, any model. Parses, calls :mod:`rotorstab.study`, writes files."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Optional

import typer
from rich.table import Table

from rotorstab.cli.options import (DamperOutOpt, DeckArg, ExampleOpt, FormatOpt, MethodOpt, MinDampingRatioOpt,
                                   MinDecayRateOpt, OperatingRangeOpt, RpmRangeOpt, check_format, check_out,
                                   load_deck_or_example, out_option, parse_rpm_range)
from rotorstab.errors import AccuracyWarning, InputError, PlausibilityWarning


def register(app: typer.Typer) -> None:
    @app.command("analyze")
    def analyze_command(
        deck: DeckArg = None,
        example: ExampleOpt = None,
        out: out_option("rotorstab-out") = Path("rotorstab-out"),
        rpm: RpmRangeOpt = None,
        method: MethodOpt = "auto",
        damper_out: DamperOutOpt = [],
        compare: bool = typer.Option(False, "--compare", help="Also run the engineering approximations and plot max Re λ of all."),
        fmt: FormatOpt = "png",
        measured: Optional[Path] = typer.Option(None, "--measured", help="identified.json or CSV of measured modes, overlaid and compared."),
        measured_rpm: Optional[float] = typer.Option(None, "--measured-rpm", help="Rotor speed \\[rpm] of an identified.json record without one (0: at rest)."),
        amplitudes: Optional[str] = typer.Option(
            None, "--amplitudes", help="Lag amplitudes START:STOP:COUNT with a unit ('0.1:5:30 deg'): limit cycles "
            "by describing function (lco.png). Automatic (0.02-10 deg) when a damper is nonlinear."),
        operating_range: OperatingRangeOpt = None,
        min_damping_ratio: MinDampingRatioOpt = 0.0,
        min_decay_rate: MinDecayRateOpt = None,
    ) -> None:
        """Stability sweep: Coleman diagram, damping, instability ranges, verdict and result files (with report.html).

        Exit status: 0 pass (or no requirement given), 1 requirement failed, 2 bad input."""
        check_format(fmt)
        check_out(out)
        rotor_speed = parse_rpm_range(rpm) if rpm is not None else None   # refused before the heavy imports
        from rotorstab.requirements import Requirement, check_range, exit_status

        requirement = Requirement.parse(operating_range, min_damping_ratio, min_decay_rate)
        from rotorstab.io.figure_processes import ANALYSIS_MODULES, WarmProcesses

        # two figure children, forked now: their matplotlib/xarray imports overlap the deck and the analysis
        with WarmProcesses(2, modules=ANALYSIS_MODULES) as warm:
            with warnings.catch_warnings(record=True) as odd:
                warnings.simplefilter("always", PlausibilityWarning)
                loaded = load_deck_or_example(deck, example)
            from rotorstab.cli import console
            from rotorstab.io.outputs import summary_dict, write_analysis
            from rotorstab.study import as_model, deck_damper_out

            if rotor_speed is None:
                rotor_speed = loaded.rotor_speed
            check_range(requirement, rotor_speed)          # bad input before any work: exit 2
            points = []
            if measured is not None:
                from rotorstab.measured import load_measured

                points = load_measured(measured, measured_rpm)
            chosen = as_model(loaded).damper_out(damper_out).choose_method(method)
            amplitude_axis = _amplitude_axis(as_model(loaded), amplitudes)
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", AccuracyWarning)
                results, extra_figures, comparison = _run(loaded, rotor_speed, method, damper_out, chosen, compare)
            inoperative = sorted(set(damper_out) | set(deck_damper_out(loaded)))
            summary = summary_dict(results, loaded.title, loaded.source, loaded.path, requirement=requirement,
                                   damper_inoperative=inoperative)
            summary["warnings"] = [str(w.message) for w in (*odd, *caught)
                                   if issubclass(w.category, (AccuracyWarning, PlausibilityWarning))]
            for w in caught:
                if not issubclass(w.category, AccuracyWarning):
                    warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
            summary["model"] = loaded.model
            summary["damper_inoperative"] = inoperative
            if comparison is not None:
                summary["comparison"] = comparison
            if amplitude_axis is not None:
                from rotorstab.lco_study import limit_cycle_analysis
                from rotorstab.results import ModalResults

                moving = rotor_speed > 0
                study = limit_cycle_analysis(loaded, rotor_speed[moving], amplitude_axis, method=method,
                                             damper_out=damper_out)
                extra_figures["lco"] = study.plot()
                summary["limit_cycles"] = study.summary()
                if moving.all():
                    results = ModalResults(study.attach(results.dataset))
            measured_rows = None
            if points:
                from rotorstab.measured import compare

                measured_rows = compare(results, points)
                summary["measured"] = {"file": str(measured), "residuals": measured_rows}
            from rotorstab.report import analysis_report

            report = lambda path: analysis_report(results, path, summary, deck=loaded, measured=points,  # noqa: E731
                                                  comparison=measured_rows, warnings=summary["warnings"],
                                                  mode_shape_file=path.parent / f"mode_shape.{fmt}")
            paths = write_analysis(results, out, summary, fmt, extra_figures, {"report.html": report}, warm=warm)
        _print_summary(console, summary, paths)
        if requirement.given and exit_status(summary["verdict"]):
            raise typer.Exit(exit_status(summary["verdict"]))

    def _run(loaded, rotor_speed, method, damper_out, chosen, compare):
        from rotorstab.study import analyze

        progress_cm = None
        if chosen == "floquet" and rotor_speed.size >= 50:
            from rich.progress import Progress

            progress_cm = Progress(transient=True)
        if progress_cm is None:
            results = analyze(loaded, rotor_speed, method=method, damper_out=damper_out)
        else:
            with progress_cm as bar:
                task = bar.add_task("Floquet sweep", total=rotor_speed.size)
                results = analyze(loaded, rotor_speed, method=method, damper_out=damper_out,
                                  progress=lambda done, total: bar.update(task, completed=done, total=total))
        extra_figures, comparison = {}, None
        if compare:
            from rotorstab.study import compare_approximations

            comparison, fig = compare_approximations(loaded, rotor_speed, damper_out, results)
            extra_figures["compare"] = fig
        return results, extra_figures, comparison


def _amplitude_axis(model, amplitudes: Optional[str]):
    """Lag amplitudes (rad) of the describing-function study, or None when not wanted."""
    from rotorstab.models.dampers import has_nonlinear_damper, supports_dampers

    if not supports_dampers(model):
        if amplitudes:
            raise InputError("--amplitudes", f"amplitude (limit-cycle) studies need blade lag dampers with laws; "
                             f"the {model.name} model has none")
        return None
    if not amplitudes and not has_nonlinear_damper(model.parameters):
        return None                        # no study: lco_study (and numba) are not imported
    from rotorstab.lco_study import default_amplitudes, parse_amplitudes

    return parse_amplitudes(amplitudes) if amplitudes else default_amplitudes()


def _print_summary(console, summary: dict, paths) -> None:
    table = Table(title=summary.get("title") or "rotorstab analysis", show_header=False)
    v = summary.get("verdict")
    if v:
        from rich.markup import escape

        table.add_row("verdict", ("[green]PASS[/green]" if v["pass"] else "[red]FAIL[/red]") + " — requirement: "
                      + escape(v["requirement"]["statement"]) + "\n" + escape("\n".join(v["reasons"])))
    table.add_row("method", summary["method"])
    from rotorstab.io.outputs import ranges_text

    table.add_row("unstable ranges", ranges_text(summary))
    ld = summary["least_damped"]
    table.add_row("least-damped coupled mode",
                  f"{ld['label']}: Re λ = {ld['real_part_per_s']:.4g} 1/s, ζ = {ld['damping_ratio']:.4g}, "
                  f"{ld['frequency_hz']:.4g} Hz at {ld['rotor_speed_rpm']:.1f} rpm")
    for d, v in summary["deutsch_min_lag_damping"].items():
        crit = summary["coleman_critical_speed_rpm"].get(d)
        deutsch = f"{v['value']:.4g} N·m·s/rad" if v["value"] is not None else "n/a (no finite value)"
        coleman = f"{crit:.1f} rpm" if crit is not None else "n/a"
        table.add_row(f"direction {d}", f"Deutsch min. lag damper {deutsch}; Coleman critical speed {coleman}")
    if "comparison" in summary:
        for name, entry in summary["comparison"].items():
            table.add_row(f"compare: {name}", ranges_text(entry, "{:.1f}–{:.1f} rpm"))
    for row in summary.get("measured", {}).get("residuals", []):
        table.add_row(f"measured at {row['rotor_speed_rpm']:.1f} rpm",
                      f"{row['label']} vs predicted {row['predicted_label']}: Δf = {row['frequency_residual_hz']:+.4g} Hz "
                      f"({row['frequency_residual_sigma']:+.2f}σ), Δζ = {row['damping_ratio_residual']:+.4g} "
                      f"({row['damping_ratio_residual_sigma']:+.2f}σ)")
    _limit_cycle_rows(table, summary.get("limit_cycles"))
    console.print(table)
    for message in summary.get("warnings", []):
        console.print(f"[yellow]warning:[/yellow] {message}", highlight=False)
    console.print("wrote: " + ", ".join(str(p) for p in paths))


def _cycle_span(cycles) -> str:
    """Where a kind of limit cycle lies: its speeds and amplitudes, one value when there is one.

    >>> _cycle_span([{"rotor_speed_rpm": 250.0, "amplitude_deg": 1.57}])
    '250.0 rpm, 1.57 deg lag'
    >>> _cycle_span([{"rotor_speed_rpm": s, "amplitude_deg": a} for s, a in ((300.0, 2.0), (260.0, 0.5), (300.0, 4.0))])
    '2 speeds, 260.0–300.0 rpm, 0.5–4 deg lag'
    """
    speeds = sorted({c["rotor_speed_rpm"] for c in cycles})
    lo = min(c["amplitude_deg"] for c in cycles)
    hi = max(c["amplitude_deg"] for c in cycles)
    where = f"{speeds[0]:.1f} rpm" if len(speeds) == 1 else f"{len(speeds)} speeds, {speeds[0]:.1f}–{speeds[-1]:.1f} rpm"
    return where + (f", {lo:.3g} deg lag" if f"{lo:.3g}" == f"{hi:.3g}" else f", {lo:.3g}–{hi:.3g} deg lag")


def _limit_cycle_rows(table, lco) -> None:
    if lco is None:
        return
    cycles = lco["limit_cycles"]
    for kind in ("stable", "unstable"):
        pts = [c for c in cycles if c["kind"] == kind]
        if pts:
            table.add_row(f"{kind} limit cycles", _cycle_span(pts))
    if not cycles:
        table.add_row("limit cycles", f"none between {lco['amplitude_deg']['start']:.3g} and "
                      f"{lco['amplitude_deg']['stop']:.3g} deg")
    if lco["grows_at_every_amplitude_rpm"]:
        table.add_row("grows at every amplitude", ", ".join(
            f"{a:.1f}–{b:.1f} rpm" for a, b in lco["grows_at_every_amplitude_rpm"]))
