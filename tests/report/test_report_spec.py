"""The report's figures as plain plotly JSON: valid against plotly's own schema, NaN as gaps,
the mode-shape figure drawn by the figure child and embedded, or left out with the reason."""

import json
import math

import numpy as np
import pytest

import rotorstab as rs
from rotorstab.io.outputs import summary_dict, write_analysis
from rotorstab.report.analysis import analysis_report, coleman_spec, damping_spec
from rotorstab.report.page import figure_div, json_numbers
from rotorstab.results import ModalResults


@pytest.fixture(scope="module")
def damper_out():
    deck = rs.load_example("hammond")
    return deck, rs.analyze(deck, np.linspace(150, 350, 41) * 2 * np.pi / 60, damper_out=[1])


def test_specs_pass_plotly_validation_and_keep_every_point(damper_out):
    """plotly's validated Figure accepts the dicts as they are (an unknown or misspelt property raises),
    and every predicted eigenvalue is one point with its five hover fields."""
    import plotly.graph_objects as go

    _, res = damper_out
    for spec in (coleman_spec(res), damping_spec(res), damping_spec(res, quantity="damping_ratio")):
        fig = go.Figure(spec)                      # validation on: raises on a property plotly does not know
        modes = [t for t in fig.data if t.meta == "modes"]
        assert sum(len(t.x) for t in modes) == res.rotor_speed.size * res.dataset.sizes["mode"]
        assert all(len(row) == 5 and isinstance(row[4], str) for t in modes for row in t.customdata)
        assert spec["layout"]["template"]["layout"]          # the template travels with the figure
    # unstable ranges shaded: one rectangle per range
    rects = [s for s in coleman_spec(res)["layout"]["shapes"] if s["type"] == "rect"]
    assert len(rects) == len(res.unstable_ranges()) > 0
    # hover fields are numbers, not strings
    row = coleman_spec(res)["data"][0]["customdata"][3]
    assert all(isinstance(v, float) for v in row[:4])
    np.testing.assert_allclose(row[:4], [res.rotor_speed_rpm[3], res.frequency_hz[3, 0],
                                         res.dataset["real_part"].values[3, 0], res.damping_ratio[3, 0]])


def test_specs_from_plain_arrays_equal_specs_from_the_dataset(damper_out, tmp_path):
    """The report reads plain arrays (no xarray import in the CLI's process); the same results read
    back from results.nc, where xarray's labelled selection gives the reference lines, make the same
    figures. ``fresh`` is a new object that has not built its Dataset."""
    deck, res = damper_out
    fresh = rs.analyze(deck, res.rotor_speed, damper_out=[1])
    assert fresh._plain is not None and fresh.has_variable("reference_frequency")
    res.to_netcdf(tmp_path / "r.nc")
    loaded = ModalResults.from_netcdf(tmp_path / "r.nc")
    for make in (coleman_spec, damping_spec, lambda r: damping_spec(r, quantity="damping_ratio")):
        a, b = make(fresh), make(loaded)
        assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)
    assert fresh._plain is not None                        # the specs did not build the Dataset
    lines = [t for t in coleman_spec(fresh)["data"] if t.get("meta") == "reference"]
    ref = loaded.dataset["reference_frequency"]
    assert len(lines) == ref.sizes["reference_line"] > 0
    for t, name in zip(lines, ref["reference_line"].values):
        assert t["hovertext"] == str(name)
        np.testing.assert_allclose(t["y"], ref.sel(reference_line=name).values / (2 * np.pi), rtol=0, atol=0)


def test_non_finite_values_are_gaps_and_the_payload_is_strict_json(damper_out):
    _, res = damper_out
    ds = res.dataset.copy(deep=True)
    ds["real_part"][5, 0] = np.nan
    ds["frequency"][6, 1] = np.nan
    spec = coleman_spec(ModalResults(ds))
    div = figure_div(spec, "coleman")
    payload = div.split("var f=", 1)[1].split(";Plotly.newPlot", 1)[0]
    back = json.loads(payload.replace("<\\/", "</"))   # strict JSON: no NaN or Infinity tokens
    assert back["data"][1]["y"][6] is None
    assert json_numbers([1.0, -math.inf, math.nan]) == [1.0, None, None]


def test_a_title_cannot_close_the_script(damper_out):
    _, res = damper_out
    spec = coleman_spec(res)
    spec["layout"]["title"]["text"] = "deck </script><script>alert(1)</script>"
    div = figure_div(spec, "x")
    assert div.count("</script>") == 1


def test_mode_shape_drawn_once_and_embedded(damper_out, tmp_path):
    deck, res = damper_out
    summary = summary_dict(res, deck.title, deck.source, deck.path)
    report = lambda path: analysis_report(res, path, summary, deck=deck,  # noqa: E731
                                          mode_shape_file=path.parent / "mode_shape.png")
    write_analysis(res, tmp_path / "out", summary, extra_writers={"report.html": report})
    png = (tmp_path / "out" / "mode_shape.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000
    import base64

    html = (tmp_path / "out" / "report.html").read_text()
    assert base64.b64encode(png).decode() in html                  # the very file, embedded
    assert "mode_shape.png" in (tmp_path / "out" / "report.md").read_text()


def test_mode_shape_failure_leaves_it_out_and_says_why(damper_out, tmp_path, monkeypatch):
    """A figure that cannot be drawn does not cost the run: the other files are written, the
    report names the reason, and report.md does not link a missing picture."""
    import rotorstab.mode_shapes as shapes

    deck, res = damper_out

    def broken(*args, **kwargs):
        raise ValueError("no shape at this speed")

    monkeypatch.setattr(shapes, "plot_mode_shape", broken)
    monkeypatch.setenv("ROTORSTAB_SERIAL_OUTPUT", "1")        # the monkeypatch must reach the writer
    summary = summary_dict(res, deck.title, deck.source, deck.path)
    report = lambda path: analysis_report(res, path, summary, deck=deck,  # noqa: E731
                                          mode_shape_file=path.parent / "mode_shape.png")
    write_analysis(res, tmp_path / "out", summary, extra_writers={"report.html": report})
    names = {p.name for p in (tmp_path / "out").iterdir()}
    assert {"coleman.png", "damping.png", "summary.json", "report.html"} <= names and "mode_shape.png" not in names
    assert "mode shape not drawn: no shape at this speed" in (tmp_path / "out" / "report.html").read_text()
    assert "mode_shape" not in (tmp_path / "out" / "report.md").read_text()
