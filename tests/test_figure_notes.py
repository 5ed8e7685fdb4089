"""The label-change notes of the branch plots (:func:`rotorstab.results._note_offsets`): readable, i.e.
no two notes on top of each other where there is room, and each note next to its point where it is alone."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
from hypothesis import given, settings, strategies as st

from rotorstab.results import NOTE_SIZE, _note_offsets


def _boxes(points, texts, offsets):
    line = 1.25 * NOTE_SIZE
    return [(x + dx, y + dy, x + dx + 0.65 * NOTE_SIZE * len(t), y + dy + line)
            for (x, y), t, (dx, dy) in zip(points, texts, offsets)]


def _overlap(a, b):
    return min(a[2], b[2]) - max(a[0], b[0]) > 1e-9 and min(a[3], b[3]) - max(a[1], b[1]) > 1e-9


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(0, 400), st.floats(100, 200), st.sampled_from(["hub x", "regressing lag",
                                                                                    "body pitch 1.1 Hz"])),
                min_size=1, max_size=6))
def test_notes_never_overlap_where_there_is_room(notes):
    """Up to 6 notes within 100 points of height, 300 points of room above and below: no two boxes overlap."""
    points = [(x, y) for x, y, _ in notes]
    texts = [t for _, _, t in notes]
    boxes = _boxes(points, texts, _note_offsets(points, texts, height=300.0))
    assert not any(_overlap(a, b) for i, a in enumerate(boxes) for b in boxes[i + 1:])
    assert all(b[1] >= 0 and b[3] <= 300.0 for b in boxes)


def test_a_lone_note_stays_by_its_point_and_a_crowd_is_stacked():
    assert _note_offsets([(50.0, 50.0)], ["hub x"], height=300.0) == [(3.0, 3.0)]
    points = [(50.0, 50.0)] * 4
    offsets = _note_offsets(points, ["a", "b", "c", "d"], height=300.0)
    assert len({dy for _, dy in offsets}) == 4 and offsets[0] == (3.0, 3.0)


def test_crowded_notes_do_not_overlap_when_drawn(tmp_path):
    """On a drawn Coleman figure (as on the shipped utility-helicopter-gear deck, whose notes crowded at
    50-110 rpm): five branches change their names within 4 rpm and 0.1 Hz; the drawn text boxes."""
    from rotorstab.results import ModalResults

    rpm = np.linspace(20.0, 120.0, 101)
    lam = np.stack([-0.1 + 2j * np.pi * (1.0 + 0.002 * (rpm - 60.0) * k) for k in range(5)], axis=1)
    labels = np.array([["mode a"] * 5] * rpm.size, dtype=object)
    for k in range(5):            # every branch changes its name at 60-64 rpm, near the same frequency
        labels[40 + k:, k] = f"changed name {k}"
    res = ModalResults.from_arrays(rpm * np.pi / 30.0, lam, labels=labels.astype(str))
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from rotorstab.results import save_figure

    fig = res.plot_coleman()
    canvas = FigureCanvasAgg(fig)
    save_figure(fig, tmp_path / "coleman.png")          # laid out and drawn as the CLI saves it
    renderer = canvas.get_renderer()
    notes = [a for a in fig.axes[0].artists if hasattr(a, "annotations")]
    assert len(notes) == 1
    texts = notes[0].annotations
    assert len(texts) == 5
    from matplotlib.text import Text

    boxes = [Text.get_window_extent(t, renderer) for t in texts]      # the text alone, without its leader
    assert not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:])
