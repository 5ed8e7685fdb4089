"""The analysis report: Coleman and damping diagrams with hover, toggling, measured points."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

from rotorstab.report.page import (COLOURS, _esc, _png_img, figure_div, img_tag, json_numbers, page, plotly_template,
                                   table_html, write_page)

_HOVER = ("%{meta}<br>label: %{customdata[4]}<br>rotor speed: %{customdata[0]:.2f} rpm<br>"
          "frequency: %{customdata[1]:.4g} Hz<br>σ = Re λ: %{customdata[2]:.4g} 1/s<br>ζ: %{customdata[3]:.4g}"
          "<extra>%{fullData.name}</extra>")


def _branch_traces(results, y):
    """One scatter trace (plotly JSON) per tracked branch, legend-grouped by its label, so a click
    toggles the label's whole family; customdata per point: rpm, Hz, σ, ζ, label."""
    rpm = results.rotor_speed_rpm
    freq = results.frequency_hz
    sigma = results.values("real_part")
    zeta = results.damping_ratio
    labels = results.labels
    x = json_numbers(rpm)
    traces = []
    shown = set()
    for k, label in enumerate(results.branch_labels):
        base = label.replace(" (overdamped)", "")
        custom = [list(row) for row in zip(x, json_numbers(freq[:, k]), json_numbers(sigma[:, k]),
                                           json_numbers(zeta[:, k]), [str(v) for v in labels[:, k]])]
        traces.append(dict(
            type="scatter", x=x, y=json_numbers(y[:, k]), mode="lines+markers", marker=dict(size=3),
            line=dict(width=1.6, color=COLOURS.get(base, "#555")), name=base, legendgroup=base,
            showlegend=base not in shown, customdata=custom, hovertemplate=_HOVER.replace("%{meta}", f"branch {k}"),
            meta="modes"))
        shown.add(base)
    return traces


def _layout(results, ytitle, title, shapes=(), **extra) -> dict:
    """Layout (plotly JSON): titles, the plotly_white template, unstable ranges shaded red."""
    rects = [dict(type="rect", xref="x", yref="y domain", x0=low, x1=high, y0=0, y1=1, fillcolor="red",
                  opacity=0.12, line=dict(width=0)) for low, high in results.unstable_ranges()]
    return dict(title=dict(text=title), xaxis=dict(title=dict(text="rotor speed [rpm]")),
                yaxis=dict(title=dict(text=ytitle), **extra), template=plotly_template("plotly_white"),
                hovermode="closest", legend=dict(groupclick="togglegroup"), margin=dict(t=50, r=20),
                shapes=rects + list(shapes))


def _measured_traces(points, kind):
    if not points:
        return []
    x = [p.rotor_speed_rpm for p in points]
    if kind == "frequency":
        y, err = [p.frequency_hz for p in points], [p.frequency_std_hz for p in points]
    elif kind == "damping_ratio":
        y, err = [p.damping_ratio for p in points], [p.damping_ratio_std for p in points]
    else:
        y = [p.real_part_per_s for p in points]
        err = [p.real_part_std_per_s for p in points]
    custom = [[*json_numbers([p.rotor_speed_rpm, p.frequency_hz, p.real_part_per_s, p.damping_ratio]),
               p.label or "measured"] for p in points]
    return [dict(type="scatter", x=json_numbers(x), y=json_numbers(y), mode="markers", name="measured (±1σ)",
                 legendgroup="measured", marker=dict(color="black", size=9, symbol="diamond"),
                 error_y=dict(type="data", array=[float(e) if np.isfinite(e) else 0.0 for e in err], visible=True),
                 customdata=custom, hovertemplate=_HOVER.replace("%{meta}", "measured"), meta="measured")]


def coleman_spec(results, measured: Sequence = ()) -> dict:
    """The interactive Coleman diagram as plotly JSON (``{"data": [...], "layout": {...}}``):
    branches, uncoupled lines, measured points with error bars.

    Plain dicts and lists, so ``report.html`` is written without building plotly's
    validated figure objects (~0.5 s per report); :func:`coleman_figure` wraps it in
    a validated ``plotly.graph_objects.Figure`` (the tests check the schema that way).
    """
    data = _branch_traces(results, results.frequency_hz)
    if results.has_variable("reference_frequency"):     # plain arrays: the report needs no xarray (~0.6 s)
        ref = results.values("reference_frequency")      # (rotor_speed, reference_line), rad/s
        x = json_numbers(results.rotor_speed_rpm)
        for i, line in enumerate(results.values("reference_line")):
            data.append(dict(type="scatter", x=x, y=json_numbers(ref[:, i] / (2 * np.pi)),
                             mode="lines", line=dict(dash="dash", color="#999", width=1), name="uncoupled",
                             legendgroup="uncoupled", showlegend=i == 0, hovertext=str(line),
                             hoverinfo="text+x+y", meta="reference"))
    data += _measured_traces(measured, "frequency")
    return dict(data=data, layout=_layout(results, "fixed-frame frequency [Hz]", f"Coleman diagram ({results.method})",
                                          rangemode="tozero"))


def damping_spec(results, measured: Sequence = (), quantity: str = "real_part") -> dict:
    """Modal damping as plotly JSON: Re λ (1/s) or ζ against rotor speed, measured points with error bars."""
    y = results.values("real_part") if quantity == "real_part" else results.damping_ratio
    data = _branch_traces(results, y) + _measured_traces(measured, quantity)
    zero = dict(type="line", xref="x domain", x0=0, x1=1, yref="y", y0=0.0, y1=0.0,
                line=dict(width=1, color="black"))
    title = "real part of eigenvalue [1/s]" if quantity == "real_part" else "damping ratio ζ [-]"
    return dict(data=data, layout=_layout(results, title, f"Modal damping ({results.method})", shapes=[zero]))


def coleman_figure(results, measured: Sequence = ()):
    """Interactive Coleman diagram, a ``plotly.graph_objects.Figure`` (Jupyter) of :func:`coleman_spec`."""
    import plotly.graph_objects as go

    return go.Figure(coleman_spec(results, measured))


def damping_figure(results, measured: Sequence = (), quantity: str = "real_part"):
    """Interactive modal damping, a ``plotly.graph_objects.Figure`` of :func:`damping_spec`."""
    import plotly.graph_objects as go

    return go.Figure(damping_spec(results, measured, quantity))


def verdict_block(summary: dict, requirement: Optional[dict] = None) -> str:
    ranges = summary.get("unstable_ranges_rpm", [])
    ld = summary.get("least_damped", {})
    finite = ld and np.isfinite(ld.get("real_part_per_s", np.nan))
    if not finite:
        cls, text = "unknown", "UNKNOWN: the analysis gave no finite least-damped mode"
    elif ranges:
        cls, text = "unstable", "UNSTABLE in " + ", ".join(f"{a:.1f}–{b:.1f} rpm" for a, b in ranges)
    else:
        cls, text = "stable", "STABLE over the whole sweep"
    sweep = summary.get("rotor_speed_rpm", {})
    lines = [f"<div class='verdict {cls}'><b>{_esc(text)}</b>"]
    if sweep:
        lines.append(f"<br>sweep {sweep['start']:.1f}–{sweep['stop']:.1f} rpm ({sweep['count']} speeds), "
                     f"method {_esc(summary.get('method', ''))}")
    if finite:
        lines.append(f"<br>least-damped coupled mode: {_esc(ld['label'])}, Re λ = {ld['real_part_per_s']:.4g} 1/s, "
                     f"ζ = {ld['damping_ratio']:.4g}, {ld['frequency_hz']:.4g} Hz at {ld['rotor_speed_rpm']:.1f} rpm")
    if requirement:
        lines.append(f"<br>requirement: {_esc(requirement)}")
    lines.append("</div>")
    return "".join(lines)


def analysis_report(results, path, summary: Optional[dict] = None, deck=None, measured: Sequence = (),
                    comparison: Optional[list] = None, warnings: Sequence[str] = (), mode_shapes: bool = True,
                    title: Optional[str] = None, mode_shape_file=None) -> Path:
    """Write ``report.html`` for one analysis (atomically) and return its path.

    Parameters
    ----------
    results : ModalResults
    path : output file
    summary : the ``summary.json`` dict (default: :func:`rotorstab.io.outputs.summary_dict`)
    deck : the Deck, for the inputs table and provenance
    measured : :class:`rotorstab.measured.MeasuredPoint` sequence, overlaid with error bars
    comparison : rows from :func:`rotorstab.measured.compare` (computed when measured is given)
    warnings : lines shown in the warnings section
    mode_shapes : add the mode-shape figure of the least-damped mode
    mode_shape_file : that figure already drawn (PNG or SVG, e.g. ``mode_shape.png`` of the
        output folder), embedded as it is; drawn here when it is missing
    """
    from rotorstab.io.outputs import summary_dict

    if summary is None:
        summary = summary_dict(results, getattr(deck, "title", ""), getattr(deck, "source", ""), getattr(deck, "path", None))
    title = title or summary.get("title") or "rotorstab analysis"
    sections = []
    if measured and comparison is None:
        from rotorstab.measured import compare

        comparison = compare(results, measured)
    if comparison:
        sections.append(("Measured against predicted", _comparison_html(comparison)))
    sections.append(("Inputs and provenance", _inputs_html(summary, deck)))
    sections.append(("Coleman diagram", figure_div(coleman_spec(results, measured), "coleman")
                     + "<p class='small'>Hover a point for rpm, frequency, σ, ζ and label; click a legend entry to "
                       "hide or show a branch family (double-click: only that one). Shaded: unstable.</p>"))
    sections.append(("Modal damping", figure_div(damping_spec(results, measured), "damping")
                     + figure_div(damping_spec(results, measured, "damping_ratio"), "damping_ratio")))
    embedded = _embedded_image(mode_shape_file, "mode shape") if mode_shapes else None
    if embedded:
        sections.append(("Mode shape of the least-damped mode", embedded))
    elif mode_shapes and results.has_variable("shape_real"):
        try:
            from rotorstab.mode_shapes import plot_mode_shape

            ld = summary["least_damped"]
            fig = plot_mode_shape(results, ld["rotor_speed_rpm"], ld["mode"])
            sections.append(("Mode shape of the least-damped mode", _png_img(fig, "mode shape")))
        except Exception as exc:            # a report without the picture, but saying why
            warnings = list(warnings) + [f"mode shape not drawn: {exc}"]
    sections.append(("Tables", _tables_html(results, summary)))
    sections.append(("Warnings", "".join(f"<p class='warn'>{_esc(w)}</p>" for w in warnings) if warnings
                     else "<p>none</p>"))
    return write_page(page(title, sections, verdict_block(summary)), path)


def _embedded_image(path, alt: str) -> Optional[str]:
    """An ``<img>`` with the PNG or SVG file at ``path`` inlined (base64), or None when there is none."""
    if path is None or not Path(path).is_file():
        return None
    mime = {".png": "image/png", ".svg": "image/svg+xml"}.get(Path(path).suffix.lower())
    return img_tag(Path(path).read_bytes(), mime, alt) if mime else None


def _inputs_html(summary, deck) -> str:
    rows = [["title", summary.get("title", "")], ["source", summary.get("source", "")],
            ["deck file", summary.get("deck") or ""], ["method", summary.get("method", "")]]
    if summary.get("damper_inoperative"):
        rows.append(["lag damper inoperative (blades)", ", ".join(map(str, summary["damper_inoperative"]))])
    out = table_html(rows)
    params = getattr(deck, "parameters", None)
    blades = getattr(params, "blades", ())
    if params is not None and blades and all(hasattr(blades[0], k) for k in ("mass", "first_moment", "lag_inertia",
                                                                           "lag_spring", "lag_damper")) \
            and hasattr(params, "hub_mass_x"):
        b = params.blades
        prow = [["blade count", params.blade_count, ""], ["hinge offset", f"{params.hinge_offset:.6g}", "m"]]
        for name, unit in (("mass", "kg"), ("first_moment", "kg·m"), ("lag_inertia", "kg·m²"),
                           ("lag_spring", "N·m/rad"), ("lag_damper", "N·m·s/rad")):
            prow.append([f"blade {name}", ", ".join(f"{getattr(x, name):.6g}" for x in b), unit])
        for name, unit in (("hub_mass", "kg"), ("hub_stiffness", "N/m"), ("hub_damping", "N·s/m")):
            prow.append([name + " (x, y)", f"{getattr(params, name + '_x'):.6g}, {getattr(params, name + '_y'):.6g}", unit])
        out += "<p>Parameters (SI, as analysed):</p>" + table_html(prow, ["parameter", "value", "unit"])
    return out


def _tables_html(results, summary) -> str:
    ranges = summary.get("unstable_ranges_rpm", [])
    out = "<p>Unstable ranges:</p>" + (table_html([[f"{a:.3f}", f"{b:.3f}"] for a, b in ranges], ["from [rpm]", "to [rpm]"])
                                      if ranges else "<p>none in the sweep</p>")
    ld = summary.get("least_damped", {})
    out += "<p>Least-damped coupled mode:</p>" + table_html([[k, v] for k, v in ld.items()], ["quantity", "value"])
    classical = {k: summary.get(k) for k in ("coleman_critical_speed_rpm", "coalescence_speed_rpm") if summary.get(k)}
    if classical or summary.get("deutsch_min_lag_damping"):
        rows = [[k, json.dumps(v)] for k, v in classical.items()]
        rows += [["deutsch_min_lag_damping (N·m·s/rad)", json.dumps({d: v.get("value") for d, v in
                                                                   summary.get("deutsch_min_lag_damping", {}).items()})]]
        out += "<p>Classical estimates:</p>" + table_html(rows, ["quantity", "value"])
    if summary.get("checks"):
        out += "<p>Numerical checks:</p>" + table_html([[k, v] for k, v in summary["checks"].items()], ["check", "value"])
    return out


def _comparison_html(rows) -> str:
    header = ["rotor speed [rpm]", "label", "measured f [Hz]", "predicted f [Hz]", "Δf [Hz]", "Δf/σ",
              "measured ζ", "predicted ζ", "Δζ", "Δζ/σ", "branch"]
    body = [[f"{r['rotor_speed_rpm']:.2f}", r["label"], f"{r['measured_frequency_hz']:.4g}",
             f"{r['predicted_frequency_hz']:.4g}", f"{r['frequency_residual_hz']:+.4g}",
             f"{r['frequency_residual_sigma']:+.2f}", f"{r['measured_damping_ratio']:.4g}",
             f"{r['predicted_damping_ratio']:.4g}", f"{r['damping_ratio_residual']:+.4g}",
             f"{r['damping_ratio_residual_sigma']:+.2f}", r["predicted_label"]] for r in rows]
    return (table_html(body, header) + "<p class='small'>Residual = measured − predicted at the measured rotor speed "
            "(prediction interpolated linearly between sweep speeds, on the branch nearest in frequency); "
            "σ = the measurement's one standard deviation.</p>")
