"""One labelled results object for every modal analysis (MBC, Floquet).

:class:`ModalResults` wraps an :class:`xarray.Dataset` with dimensions
``rotor_speed`` × ``mode``. It stores the eigenvalues (real part in 1/s and
fixed-frame frequency in rad/s), physics labels, participation and mode
shapes; damping ratio and log decrement are derived from them, not stored::

    ζ = −σ / √(σ² + ω²),      δ = −2π σ / ω        (λ = σ + iω)

Examples
--------
>>> import numpy as np
>>> w = np.linspace(1.0, 3.0, 3)
>>> lam = np.array([[-0.1 + 2j], [0.05 + 2j], [-0.1 + 2j]])
>>> res = ModalResults.from_arrays(w, lam, labels=np.array([["hub x"]] * 3), method="demo")
>>> res
<ModalResults method=demo: 3 rotor speeds (9.5–28.6 rpm) × 1 modes; unstable: [[15.9, 22.3]] rpm>
>>> round(res.least_damped()["real_part_per_s"], 3)
0.05
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional, Sequence

from typing import TYPE_CHECKING

import numpy as np

from rotorstab.analysis.stability import growth_threshold, instability_ranges
from rotorstab.io.atomic import atomic_path
from rotorstab.units import rad_per_s_to_rpm

if TYPE_CHECKING:
    import xarray as xr

LABEL_COLOURS = {
    "hub x": "tab:blue", "hub y": "tab:orange", "regressing lag": "tab:red",
    "progressing lag": "tab:green", "collective lag": "tab:purple", "differential lag": "tab:brown",
    "body pitch": "tab:cyan", "body roll": "tab:olive", "flap": "tab:pink",
    "regressing flap": "magenta", "progressing flap": "gold", "collective flap": "darkviolet",
    "differential flap": "sienna",
}
#: Colours for a branch whose label colour another branch already uses.
EXTRA_COLOURS = ("teal", "navy", "crimson", "darkgoldenrod", "slategray", "lime", "indigo", "coral")
DEFAULT_COUPLED = ("hub x", "hub y", "regressing lag", "progressing lag", "body pitch", "body roll")


class ModalResults:
    """Modal results against rotor speed; see the module docstring.

    Built by :meth:`from_arrays`, the object holds the plain arrays and builds its
    :attr:`dataset` on first use, so that an analysis and its summary (eigenvalues,
    unstable ranges, least-damped mode, verdict) need neither xarray nor pandas
    (nor the dask that xarray imports to recognise dask arrays): they cost about
    0.8 s CPU at start-up. Plots, files and ``res.dataset`` build it.
    """

    def __init__(self, dataset: "xr.Dataset | None" = None, *, _plain=None):
        self._dataset = dataset
        self._plain = _plain              # (data, coords, attrs) until the Dataset is built

    @property
    def dataset(self) -> "xr.Dataset":
        """The results as an :class:`xarray.Dataset` (dimensions ``rotor_speed`` × ``mode``)."""
        if self._dataset is None:
            import xarray as xr

            data, coords, attrs = self._plain
            dataset = xr.Dataset(data, coords=coords)
            dataset.attrs.update(attrs)
            self._dataset, self._plain = dataset, None
        return self._dataset

    @dataset.setter
    def dataset(self, value: "xr.Dataset") -> None:
        self._dataset, self._plain = value, None

    def values(self, name: str) -> np.ndarray:
        """The values of a variable or coordinate (``"participation"`` …), from the Dataset or,
        before it is built, the plain arrays (no xarray import)."""
        return self._values(name)

    def _values(self, name: str) -> np.ndarray:
        if self._plain is None:
            return self.dataset[name].values
        data, coords, _ = self._plain
        entry = data[name] if name in data else coords[name]
        return np.asarray(entry[1] if isinstance(entry, tuple) else entry)

    @property
    def _attrs(self) -> dict:
        return self._plain[2] if self._plain is not None else self.dataset.attrs

    @property
    def attrs(self) -> dict:
        """The metadata (the Dataset's ``attrs``: ``method``, ``extra``, …), without building the Dataset."""
        return self._attrs

    def has_variable(self, name: str) -> bool:
        """True if ``name`` is a data variable or coordinate (``"shape_real"`` …), without building the Dataset.

        >>> res = ModalResults.from_arrays([1.0, 2.0], [[-1 + 2j], [-1 + 3j]])
        >>> res.has_variable("real_part"), res.has_variable("shape_real"), "xarray" in str(type(res._plain))
        (True, False, False)
        """
        if self._plain is None:
            return name in self.dataset.variables
        data, coords, _ = self._plain
        return name in data or name in coords

    def add_variable(self, name: str, variable) -> None:
        """Add a data variable: ``(dims, values[, attrs])`` as for :class:`xarray.Dataset`, or a DataArray."""
        if self._plain is not None and isinstance(variable, tuple):
            self._plain[0][name] = variable
        else:
            self.dataset[name] = variable

    # -- construction -----------------------------------------------------
    @classmethod
    def from_arrays(cls, rotor_speed, eigenvalues, *, labels=None, shapes=None,
                    shape_coordinates: Sequence[str] = (), participation=None, method: str = "",
                    reference_lines: Optional[dict] = None, unstable_ranges=None,
                    coupled_labels: Sequence[str] = DEFAULT_COUPLED, markers_rpm: Optional[dict] = None,
                    notes: Sequence[str] = (), attrs: Optional[dict] = None) -> "ModalResults":
        """Build from plain arrays.

        Parameters
        ----------
        rotor_speed : (m,) rad/s
        eigenvalues : (m, modes) complex, 1/s; the imaginary part is the
            fixed-frame (identified) frequency in rad/s.
        labels : (m, modes) str, optional
        shapes : (m, modes, k) complex, optional, fixed-frame mode shapes
        shape_coordinates : names of the k shape coordinates
        participation : (m, modes) float in [0, 1], optional (1 for MBC)
        method : str, e.g. ``"mbc"`` or ``"floquet"``
        reference_lines : {name: (m,) rad/s}, uncoupled frequency lines
        unstable_ranges : list of (low, high) rad/s, refined boundaries
        coupled_labels : labels eligible for :meth:`least_damped`
        markers_rpm : {name: rpm}, vertical markers for plots (e.g. Coleman critical speed)
        notes : text lines shown on plots and in the summary
        attrs : extra JSON-serialisable metadata
        """
        rotor_speed = np.asarray(rotor_speed, dtype=float)
        eigenvalues = np.asarray(eigenvalues, dtype=complex)
        m, modes = eigenvalues.shape
        coords = {"rotor_speed": ("rotor_speed", rotor_speed, {"units": "rad/s"}),
                  "rotor_speed_rpm": ("rotor_speed", rad_per_s_to_rpm(rotor_speed), {"units": "rpm"}),
                  "mode": np.arange(modes)}
        data = {
            "real_part": (("rotor_speed", "mode"), eigenvalues.real,
                          {"units": "1/s", "long_name": "real part of the eigenvalue (modal damping)"}),
            "frequency": (("rotor_speed", "mode"), np.abs(eigenvalues.imag),
                          {"units": "rad/s", "long_name": "fixed-frame damped modal frequency |Im λ|"}),
            "label": (("rotor_speed", "mode"), np.asarray(labels if labels is not None else
                                                          np.full((m, modes), "mode"), dtype=str)),
            "participation": (("rotor_speed", "mode"), np.ones((m, modes)) if participation is None
                              else np.asarray(participation, dtype=float),
                              {"long_name": "energy share of the identified harmonic"}),
        }
        if shapes is not None:
            coords["coordinate"] = list(shape_coordinates)
            data["shape_real"] = (("rotor_speed", "mode", "coordinate"), np.real(shapes))
            data["shape_imag"] = (("rotor_speed", "mode", "coordinate"), np.imag(shapes))
        if reference_lines:
            coords["reference_line"] = list(reference_lines)
            data["reference_frequency"] = (("rotor_speed", "reference_line"),
                                           np.stack([np.broadcast_to(v, (m,)) for v in reference_lines.values()], -1),
                                           {"units": "rad/s", "long_name": "uncoupled frequency lines"})
        metadata = {
            "method": method,
            "coupled_labels": json.dumps(list(coupled_labels)),
            "markers_rpm": json.dumps(markers_rpm or {}),
            "notes": json.dumps(list(notes)),
            "extra": json.dumps(attrs or {}, default=float),
        }
        if unstable_ranges is not None:
            metadata["unstable_ranges_rad_s"] = json.dumps([[float(a), float(b)] for a, b in unstable_ranges])
        return cls(_plain=(data, coords, metadata))

    @classmethod
    def from_netcdf(cls, path) -> "ModalResults":
        """Load results written by :meth:`to_netcdf`.

        Raises :class:`~rotorstab.errors.InputError` (one line naming the file)
        when the file is missing, unreadable or not a rotorstab results file.
        """
        import os

        import xarray as xr

        from rotorstab.errors import InputError

        if not isinstance(path, (str, os.PathLike)) or str(path) == "":
            raise InputError("path", f"expected a file path, got {path!r:.40}")
        if not Path(path).is_file():
            raise InputError(str(path), "file not found" if not Path(path).exists() else "not a file")
        try:
            dataset = xr.load_dataset(path)
        except Exception as exc:  # every backend failure means the same to the user
            raise InputError(str(path), f"not a readable netCDF results file ({type(exc).__name__})") from None
        missing = [name for name in ("rotor_speed", "real_part", "frequency", "label") if name not in dataset.variables]
        if missing or "method" not in dataset.attrs:
            raise InputError(str(path), "not a rotorstab results file (missing " + ", ".join(missing or ["method"]) + ")")
        return cls(dataset)

    # -- arrays -----------------------------------------------------------
    @property
    def method(self) -> str:
        return self._attrs.get("method", "")

    @property
    def rotor_speed(self) -> np.ndarray:
        """Rotor speeds, rad/s."""
        return self._values("rotor_speed")

    @property
    def rotor_speed_rpm(self) -> np.ndarray:
        return self._values("rotor_speed_rpm")

    @property
    def eigenvalues(self) -> np.ndarray:
        """(m, modes) complex, 1/s; imaginary part = fixed-frame frequency."""
        return self._values("real_part") + 1j * self._values("frequency")

    @property
    def labels(self) -> np.ndarray:
        return self._values("label").astype(str)

    @property
    def frequency_hz(self) -> np.ndarray:
        """Damped (observed) frequency |Im λ|/2π, Hz: ``frequency_hz`` in every output."""
        return self._values("frequency") / (2 * np.pi)

    @property
    def natural_frequency_hz(self) -> np.ndarray:
        """Undamped natural frequency |λ|/2π, Hz (identify's ``natural_frequency_hz``)."""
        return np.abs(self.eigenvalues) / (2 * np.pi)

    @property
    def damping_ratio(self) -> np.ndarray:
        """ζ = −σ/|λ| (1 for a non-oscillating decaying mode)."""
        lam = self.eigenvalues
        mag = np.abs(lam)
        return np.where(mag > 0, -lam.real / np.where(mag > 0, mag, 1.0), 0.0)

    @property
    def log_decrement(self) -> np.ndarray:
        """δ = −2πσ/ω; NaN where the mode does not oscillate."""
        sigma, omega = self._values("real_part"), self._values("frequency")
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(omega > 0, -2 * np.pi * sigma / omega, np.nan)

    @property
    def branch_labels(self) -> list[str]:
        """Most frequent label along each tracked branch (for colouring)."""
        out = []
        for column in self.labels.T:
            names, counts = np.unique(column, return_counts=True)
            out.append(str(names[np.argmax(counts)]))
        return out

    @property
    def coupled_labels(self) -> list[str]:
        return json.loads(self._attrs.get("coupled_labels", "[]"))

    def _significant(self) -> np.ndarray:
        """Mask of modes that are not neutral only by degeneracy (|λ| ≈ 0)."""
        from rotorstab.analysis.stability import significant_modes

        return significant_modes(self.eigenvalues)

    def max_real_part(self) -> np.ndarray:
        """max Re λ over the modes at each rotor speed, 1/s (degenerate neutral modes excluded;
        NaN where an eigenvalue is NaN: unknown, never stable)."""
        from rotorstab.analysis.stability import max_growth_rate

        return max_growth_rate(self.eigenvalues)

    # -- stability --------------------------------------------------------
    def unstable_ranges(self, unit: str = "rpm") -> list[list[float]]:
        """Rotor-speed intervals with a growing mode, ``[[low, high], …]`` in rpm (or rad/s).

        Uses the root-found boundaries stored by the analysis when present,
        otherwise interpolates between grid points.
        """
        if "unstable_ranges_rad_s" in self._attrs:
            ranges = json.loads(self._attrs["unstable_ranges_rad_s"])
        else:
            ranges = instability_ranges(self.rotor_speed, self.max_real_part(),
                                        threshold=growth_threshold(self.eigenvalues))
        if unit == "rpm":
            return [[float(rad_per_s_to_rpm(a)), float(rad_per_s_to_rpm(b))] for a, b in ranges]
        return [[float(a), float(b)] for a, b in ranges]

    def least_damped(self, labels: Optional[Sequence[str]] = None) -> dict:
        """The least-damped coupled mode over the sweep.

        Modes whose label is in ``labels`` (default: the coupled labels of the
        model, hub and cyclic lag), growing modes, and Floquet modes with
        participation < 0.9 (whose label rests on one harmonic) are considered;
        degenerate neutral modes and decaying real (non-oscillating, ζ = 1) roots
        are not: an overdamped root is never "least damped".

        Returns
        -------
        dict with ``rotor_speed_rpm``, ``real_part_per_s``, ``frequency_hz``,
        ``damping_ratio``, ``log_decrement``, ``label``, ``mode``.
        """
        labels = list(labels) if labels is not None else self.coupled_labels
        names = self.labels
        real = self._values("real_part")
        # A growing mode is always of interest, and so is a mode whose frequency is
        # ambiguous (Floquet participation < 0.9: dissimilar blades, N = 2), since its
        # label comes from one harmonic only. Slow overdamped lag roots never are.
        ambiguous = self._values("participation") < 0.9
        growing = real > growth_threshold(self.eigenvalues)
        overdamped = ((np.char.find(names.astype(str), "(overdamped)") >= 0)
                      | (self._values("frequency") <= 1e-9 * np.maximum(np.abs(real), 1.0)))
        significant = self._significant() & np.isfinite(real)
        eligible = significant & ((~overdamped & (np.isin(names, labels) | ambiguous)) | growing)
        if not eligible.any():
            eligible = significant & ~overdamped
        if not eligible.any():
            eligible = significant
        re = np.where(eligible, real, -np.inf)
        j, k = np.unravel_index(np.argmax(re), re.shape)
        logdec = self.log_decrement[j, k]
        return {
            "rotor_speed_rpm": float(self.rotor_speed_rpm[j]),
            "real_part_per_s": float(re[j, k]),
            "frequency_hz": float(self.frequency_hz[j, k]),
            "damping_ratio": float(self.damping_ratio[j, k]),
            "log_decrement": None if not np.isfinite(logdec) else float(logdec),
            "label": str(self.labels[j, k]),
            "mode": int(k),
        }

    def verdict(self, requirement=None) -> dict:
        """Pass/fail against a :class:`~rotorstab.requirements.Requirement` (default: stable
        over the sweep); see :func:`rotorstab.requirements.evaluate`."""
        from rotorstab.requirements import evaluate

        return evaluate(self, requirement)

    # -- presentation -------------------------------------------------------
    def __repr__(self) -> str:
        rpm = self.rotor_speed_rpm
        ranges = [[round(a, 1), round(b, 1)] for a, b in self.unstable_ranges()]
        return (f"<ModalResults method={self.method}: {rpm.size} rotor speeds "
                f"({rpm[0]:.1f}–{rpm[-1]:.1f} rpm) × {self.eigenvalues.shape[1]} modes; "
                f"unstable: {ranges if ranges else 'none'} rpm>")

    def _repr_html_(self) -> str:
        """Summary table for Jupyter: sweep, method, verdict, least-damped mode."""
        import html

        rpm = self.rotor_speed_rpm
        ranges = self.unstable_ranges()
        ld = self.least_damped()
        rows = [("method", self.method), ("rotor speeds", f"{rpm.size} from {rpm[0]:.1f} to {rpm[-1]:.1f} rpm"),
                ("modes", self.eigenvalues.shape[1]),
                ("unstable ranges", ", ".join(f"{a:.1f}–{b:.1f} rpm" for a, b in ranges) if ranges else "none"),
                ("least-damped coupled mode", f"{ld['label']}: Re λ = {ld['real_part_per_s']:.4g} 1/s, "
                 f"ζ = {ld['damping_ratio']:.4g}, {ld['frequency_hz']:.4g} Hz at {ld['rotor_speed_rpm']:.1f} rpm")]
        body = "".join(f"<tr><th style='text-align:left'>{html.escape(str(k))}</th><td style='text-align:left'>"
                       f"{html.escape(str(v))}</td></tr>" for k, v in rows)
        return f"<table><caption>ModalResults</caption>{body}</table>"

    def sel_rpm(self, rpm) -> "ModalResults":
        """Results at the sweep speed nearest ``rpm`` (a number), or over ``slice(low, high)`` in rpm.

        The rotor_speed dimension is kept, so every method still works.

        >>> import rotorstab as rs, numpy as np
        >>> res = rs.analyze(rs.load_example("hammond"), np.linspace(10, 42, 33))
        >>> one = res.sel_rpm(250)
        >>> one.rotor_speed_rpm.round(1).tolist(), one.dataset.sizes["mode"]
        ([248.3], 6)
        >>> res.sel_rpm(slice(200, 300)).rotor_speed_rpm.size
        11
        """
        from rotorstab.units import rpm_to_rad_per_s

        if isinstance(rpm, slice):
            low = -np.inf if rpm.start is None else float(rpm_to_rad_per_s(rpm.start))
            high = np.inf if rpm.stop is None else float(rpm_to_rad_per_s(rpm.stop))
            keep = (self.rotor_speed >= low - 1e-12) & (self.rotor_speed <= high + 1e-12)
            if not keep.any():
                raise ValueError(f"no rotor speed in {rpm.start}–{rpm.stop} rpm")
            ds = self.dataset.isel(rotor_speed=np.flatnonzero(keep))
        else:
            ds = self.dataset.isel(rotor_speed=[int(np.argmin(np.abs(self.rotor_speed_rpm - float(rpm))))])
        ds = ds.copy()
        if "unstable_ranges_rad_s" in ds.attrs:        # clip the refined ranges to the selection
            w0, w1 = float(ds["rotor_speed"].values[0]), float(ds["rotor_speed"].values[-1])
            ranges = [[max(a, w0), min(b, w1)] for a, b in json.loads(ds.attrs["unstable_ranges_rad_s"]) if b >= w0 and a <= w1]
            ds.attrs["unstable_ranges_rad_s"] = json.dumps(ranges)
        return type(self)(ds)

    def to_dataframe(self):
        """One row per rotor speed and mode (the ``modes.csv`` table)."""
        import pandas as pd

        m, modes = self.eigenvalues.shape
        return pd.DataFrame({
            "rotor_speed_rpm": np.repeat(self.rotor_speed_rpm, modes),
            "mode": np.tile(np.arange(modes), m),
            "label": self.labels.ravel(),
            "frequency_hz": self.frequency_hz.ravel(),
            "real_part_per_s": self._values("real_part").ravel(),
            "damping_ratio": self.damping_ratio.ravel(),
            "log_decrement": self.log_decrement.ravel(),
            "participation": self._values("participation").ravel(),
        })

    def to_csv(self, path) -> Path:
        """Write ``modes.csv`` atomically; returns the path."""
        with atomic_path(path) as tmp:
            self.to_dataframe().to_csv(tmp, index=False, float_format="%.10g")
        return Path(path)

    def to_netcdf(self, path) -> Path:
        """Write the dataset as NetCDF atomically; returns the path."""
        with atomic_path(path) as tmp:
            self.dataset.to_netcdf(tmp)
        return Path(path)

    def branch_colours(self) -> list:
        """One colour per tracked branch: its majority label's colour, or the next free colour
        of :data:`EXTRA_COLOURS` when another branch already has it (every branch distinct)."""
        used, out = set(), []
        spare = iter(EXTRA_COLOURS)
        for name in self.branch_labels:
            colour = LABEL_COLOURS.get(name.replace(" (overdamped)", ""))
            while colour is None or colour in used:
                colour = next(spare, "0.3")
                if colour == "0.3":
                    break
            used.add(colour)
            out.append(colour)
        return out

    def branch_names(self) -> list[str]:
        """Legend name of each tracked branch: its most frequent label, with `` …`` when it has
        lasting others (named on the plot), and a number where two branches share that name."""
        names = []
        for k, majority in enumerate(self.branch_labels):
            runs = _lasting_runs(np.char.replace(self.labels[:, k].astype(str), " (overdamped)", ""))
            names.append(majority.replace(" (overdamped)", "") + (" …" if len({r[2] for r in runs}) > 1 else ""))
        count: dict = {}
        out = []
        for name in names:
            count[name] = count.get(name, 0) + 1
            out.append(name if names.count(name) == 1 else f"{name} ({count[name]})")
        return out

    def _plot_branches(self, ax, values, break_jumps: bool = False):
        """Each tracked branch as one :class:`~matplotlib.collections.LineCollection`, in the
        branch's own colour; where its label changes for good (the new label lasts at least
        :data:`LASTING` of the sweep), a small marker and a text annotation name the new label.
        Segments on an overdamped lag root are thin and dotted.

        With ``break_jumps`` (frequencies) a branch is not joined across a jump of more
        than Ω/4 between neighbouring speeds: a Floquet frequency that changes
        harmonic is not drawn as if it moved continuously.
        """
        from matplotlib.collections import LineCollection

        rpm = self.rotor_speed_rpm
        labels = self.labels
        values = np.array(values, dtype=float)
        broken = np.zeros((max(rpm.size - 1, 0), labels.shape[1]), dtype=bool)
        if break_jumps and rpm.size > 1:
            with np.errstate(invalid="ignore"):
                broken = np.abs(np.diff(values, axis=0)) > 0.25 * (rpm[1:, None] / 60.0)
        overdamped = np.char.find(labels.astype(str), "(overdamped)") >= 0
        colours = self.branch_colours()
        names = self.branch_names()
        any_change = False
        notes = []                                  # (rpm, value, text, colour) of each label change
        for k in range(labels.shape[1]):
            keep = ~broken[:, k] & np.isfinite(values[:-1, k]) & np.isfinite(values[1:, k])
            points = np.stack([rpm, values[:, k]], axis=-1)
            segments = np.stack([points[:-1], points[1:]], axis=1)[keep]
            dotted = (overdamped[:-1, k] & overdamped[1:, k])[keep]
            lines = LineCollection(segments, colors=colours[k], linewidths=np.where(dotted, 0.8, 1.6),
                                   linestyles=[":" if d else "-" for d in dotted])
            ax.add_collection(lines, autolim=True)
            runs = _lasting_runs(np.char.replace(labels[:, k].astype(str), " (overdamped)", ""))
            change = [start for i, (start, _, name) in enumerate(runs) if i > 0 and name != runs[i - 1][2]]
            if change:
                any_change = True
                change = np.array(change)
                ax.plot(rpm[change], values[change, k], ls="none", marker="|", ms=7, mew=1.2, color=colours[k])
                notes.extend((rpm[j], values[j, k], str(labels[j, k]).replace(" (overdamped)", ""), colours[k])
                             for j in change[:4])
            ax.plot([], [], color=colours[k], lw=1.6, label=names[k])
        if overdamped.any():
            ax.plot([], [], color="0.3", lw=0.8, ls=":", label="overdamped lag root")
        if any_change:
            ax.plot([], [], ls="none", marker="|", ms=7, color="0.3", label="label changes (… : see annotations)")
        ax.autoscale_view()
        _place_notes(ax, notes)

    def _shade_unstable(self, ax):
        for low, high in self.unstable_ranges():
            ax.axvspan(low, high, color="red", alpha=0.12, lw=0)

    def _markers(self, ax):
        for i, (name, rpm) in enumerate(json.loads(self.attrs.get("markers_rpm", "{}")).items()):
            if rpm is not None and np.isfinite(rpm) and self.rotor_speed_rpm[0] <= rpm <= self.rotor_speed_rpm[-1]:
                ax.axvline(rpm, color="k", ls=":", lw=1)
                ax.annotate(name, (rpm, 0.98 - 0.06 * i), xycoords=("data", "axes fraction"),
                            rotation=90, va="top", ha="right", fontsize=7)

    def plot_coleman(self, ax=None):
        """Coleman diagram: fixed-frame frequency (Hz) against rotor speed (rpm).

        Coupled branches are coloured by label, uncoupled lines dashed,
        unstable ranges shaded. Returns the figure.
        """
        fig, ax = _axes(ax)
        rpm = self.rotor_speed_rpm
        self._plot_branches(ax, self.frequency_hz, break_jumps=True)
        if self.has_variable("reference_frequency"):     # plain arrays: the figures need no xarray (~0.6 s)
            ref = self.values("reference_frequency")      # (rotor_speed, reference_line), rad/s
            for line in range(ref.shape[1]):
                ax.plot(rpm, ref[:, line] / (2 * np.pi), "--", color="0.5", lw=0.9)
            ax.plot([], [], "--", color="0.5", lw=0.9, label="uncoupled")
        participation = self.values("participation")
        if np.any(participation < 0.9):
            # mark ambiguous frequencies, at most ~60 marks per branch so the lines stay visible
            low = participation < 0.9
            low[np.arange(rpm.size) % max(1, rpm.size // 60) != 0] = False
            ax.scatter(np.broadcast_to(rpm[:, None], low.shape)[low], self.frequency_hz[low], s=9,
                       facecolors="none", edgecolors="k", lw=0.5, alpha=0.7,
                       label="participation < 0.9 (frequency ambiguous)")
        self._shade_unstable(ax)
        self._markers(ax)
        ax.set_xlabel("rotor speed [rpm]")
        ax.set_ylabel("fixed-frame frequency [Hz]")
        ax.set_title(f"Coleman diagram ({self.method})")
        ax.set_xlim(rpm[0], rpm[-1])
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)   # off the data
        ax.grid(alpha=0.3)
        return fig

    def plot_damping(self, ax=None, quantity: str = "real_part"):
        """Modal damping against rotor speed: ``real_part`` (1/s) or ``damping_ratio``."""
        fig, ax = _axes(ax)
        rpm = self.rotor_speed_rpm
        values = self.values("real_part") if quantity == "real_part" else self.damping_ratio
        self._plot_branches(ax, values)
        ax.axhline(0.0, color="k", lw=0.8)
        self._shade_unstable(ax)
        self._markers(ax)
        notes = json.loads(self.attrs.get("notes", "[]"))
        if notes:
            ax.text(0.01, 0.02, "\n".join(notes), transform=ax.transAxes, fontsize=7, va="bottom")
        ax.set_xlabel("rotor speed [rpm]")
        ax.set_ylabel("real part of eigenvalue [1/s]" if quantity == "real_part" else "damping ratio [-]")
        ax.set_title(f"Modal damping ({self.method})")
        ax.set_xlim(rpm[0], rpm[-1])
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)   # off the data
        ax.grid(alpha=0.3)
        return fig

    def plot_max_real(self, ax=None, label: Optional[str] = None, **style):
        """max Re λ against rotor speed (for comparing methods)."""
        fig, ax = _axes(ax)
        ax.plot(self.rotor_speed_rpm, self.max_real_part(), label=label or self.method, **style)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlabel("rotor speed [rpm]")
        ax.set_ylabel("max real part [1/s]")
        ax.grid(alpha=0.3)
        return fig


#: Font size (points) of the label-change notes on the branch plots.
NOTE_SIZE = 6


def _note_offsets(points, texts, size: float = NOTE_SIZE, tries: int = 8, height: float = float("inf")):
    """Offsets (points) that keep the notes of a plot apart: each note's box (text width
    ≈ 0.65 em per character, one line high) starts at (3, 3) points from its point, and
    is moved up, then down, a line at a time until it clears the boxes already placed
    (notes placed from left to right) and stays within ``height`` points of the axes'
    bottom; after ``tries`` lines each way it takes the least-covered place.
    ``points``: the notes' points in points from the axes' lower left corner.

    >>> _note_offsets([(0.0, 0.0), (5.0, 1.0), (200.0, 0.0)], ["body pitch", "regressing lag", "x"])
    [(3.0, 3.0), (3.0, 10.5), (3.0, 3.0)]
    """
    line = 1.25 * size
    placed, offsets = [], [None] * len(texts)
    for i in sorted(range(len(texts)), key=lambda i: (points[i][0], points[i][1])):
        x, y = points[i]
        width = 0.65 * size * len(texts[i])
        best = None
        for lift in [0] + [s * k for k in range(1, tries + 1) for s in (1, -1)]:
            dy = 3.0 + lift * line
            if lift and not (line <= y + dy and y + dy + line <= height):
                continue
            box = (x + 3.0, y + dy, x + 3.0 + width, y + dy + line)
            covered = sum(max(0.0, min(box[2], b[2]) - max(box[0], b[0])) * max(0.0, min(box[3], b[3]) - max(box[1], b[1]))
                          for b in placed)
            if best is None or covered < best[0]:
                best = (covered, dy, box)
            if covered == 0.0:
                break
        placed.append(best[2])
        offsets[i] = (3.0, best[1])
    return offsets


def _place_notes(ax, notes) -> None:
    """Annotate ``notes`` (rpm, value, text, colour) on ``ax`` without overlaps: an artist that
    places them when the figure is drawn (:func:`_note_offsets`, on the axes' final limits and
    size, so later ``set_ylim`` calls and the layout are taken into account)."""
    from matplotlib.artist import Artist
    from matplotlib.text import Annotation

    notes = [n for n in notes if np.isfinite(n[0]) and np.isfinite(n[1])]
    if not notes:
        return

    class LabelNotes(Artist):
        """The label-change notes of one branch plot; ``annotations`` are those of the last draw."""

        def __init__(self):
            super().__init__()
            self.annotations = []
            self.set_zorder(3)
            self.set_in_layout(False)

        def draw(self, renderer):
            if not self.get_visible():
                return
            axes = self.axes
            scale = 72.0 / self.figure.dpi
            corner = np.array(axes.bbox.p0)
            xy = axes.transData.transform([(x, y) for x, y, _, _ in notes])
            points = [tuple((p - corner) * scale) for p in xy]
            offsets = _note_offsets(points, [n[2] for n in notes], height=axes.bbox.height * scale)
            self.annotations = []
            for (x, y, text, colour), offset in zip(notes, offsets):
                leader = (dict(arrowstyle="-", color=colour, lw=0.5, alpha=0.6, shrinkA=0, shrinkB=0)
                          if offset != (3.0, 3.0) else None)      # a moved note keeps a thin leader to its point
                note = Annotation(text, (x, y), xycoords="data", textcoords="offset points", xytext=offset,
                                  fontsize=NOTE_SIZE, color=colour, va="bottom", arrowprops=leader)
                note.axes = axes
                note.set_figure(self.figure)
                note.draw(renderer)
                self.annotations.append(note)

    ax.add_artist(LabelNotes())


#: A label change is drawn only where the new label then lasts this fraction of the sweep (at least
#: 3 speeds): near-degenerate modes (e.g. the decoupled lag modes of an 8-bladed rotor) trade their
#: names back and forth, which is no change of the branch.
LASTING = 0.02


def _lasting_runs(names: np.ndarray):
    """Runs ``(start, stop, name)`` of equal labels, shorter runs absorbed by the run before them."""
    names = np.asarray(names, dtype=str)
    if names.size == 0:
        return []
    minimum = max(3, int(np.ceil(LASTING * names.size)))
    edges = np.flatnonzero(names[1:] != names[:-1]) + 1
    starts = np.concatenate([[0], edges])
    stops = np.concatenate([edges, [names.size]])
    runs = []
    for a, b in zip(starts, stops):
        name = str(names[a])
        if runs and (b - a < minimum or runs[-1][2] == name):
            runs[-1] = (runs[-1][0], int(b), runs[-1][2])
        else:
            runs.append((int(a), int(b), name))
    if len(runs) > 1 and runs[0][1] - runs[0][0] < minimum:          # a short first run joins the next
        runs[1] = (0, runs[1][1], runs[1][2])
        runs.pop(0)
    return runs


def _axes(ax):
    if ax is None:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(9.5, 5))
        fig.set_layout_engine(_single_axes_layout())
        return fig, fig.add_subplot()
    return ax.figure, ax


def _single_axes_layout():
    """A one-pass layout engine for the figures built here (one axes, legend outside on the right).

    Same placement as matplotlib's constrained layout for these figures, but it measures only
    the tick labels, axis labels, title and legend once at draw time (constrained layout
    measures every artist in several passes: ~0.15 s of text layout per 391-speed figure,
    ``benchmarks/bench_outputs.py``).
    """
    from matplotlib.layout_engine import LayoutEngine

    class SingleAxesLayout(LayoutEngine):
        _adjust_compatible = True
        _colorbar_gridspec = True
        _one_pass = True

        def execute(self, fig):
            if len(fig.axes) != 1:
                return
            ax = fig.axes[0]
            renderer = fig._get_renderer()
            width, height = fig.bbox.width, fig.bbox.height
            pad = 4.0 / 72.0 * fig.dpi                      # 4 pt, as constrained layout's default
            fig.subplots_adjust(left=0.08, right=0.97, bottom=0.1, top=0.92)
            box = ax.get_window_extent(renderer)
            parts = [ax.yaxis.get_tightbbox(renderer), ax.xaxis.get_tightbbox(renderer)]
            if ax.get_title():
                parts.append(ax.title.get_window_extent(renderer))
            legend = ax.get_legend()
            if legend is not None:
                parts.append(legend.get_window_extent(renderer))
            parts = [b for b in parts if b is not None and b.width > 0]
            x0 = min([box.x0] + [b.x0 for b in parts])
            x1 = max([box.x1] + [b.x1 for b in parts])
            y0 = min([box.y0] + [b.y0 for b in parts])
            y1 = max([box.y1] + [b.y1 for b in parts])
            left = (box.x0 - x0 + pad) / width
            right = 1.0 - (x1 - box.x1 + pad) / width
            bottom = (box.y0 - y0 + pad) / height
            top = 1.0 - (y1 - box.y1 + pad) / height
            if left < right and bottom < top:
                fig.subplots_adjust(left=left, right=right, bottom=bottom, top=top)

    return SingleAxesLayout()


def save_figure(fig, path, fmt: Optional[str] = None) -> Path:
    """Save a figure atomically (format from ``fmt`` or the suffix)."""
    path = Path(path)
    with atomic_path(path) as tmp:
        fmt = fmt or path.suffix.lstrip(".")
        # zlib level 1: a few % larger PNG files, PNG encoding ~3x faster
        options = {"pil_kwargs": {"compress_level": 1}} if fmt == "png" else {}
        engine = fig.get_layout_engine()
        from matplotlib.layout_engine import ConstrainedLayoutEngine

        if getattr(engine, "_one_pass", False) or isinstance(engine, ConstrainedLayoutEngine):
            # lay out once here: with a layout engine set, savefig draws the figure twice
            # (a draw without rendering for the layout, then the real one)
            fig.dpi = 130
            engine.execute(fig)
            fig.set_layout_engine(None)
        fig.savefig(tmp, format=fmt, dpi=130, **options)
    return path
