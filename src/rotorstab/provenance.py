"""What was run, on what, with which version: the provenance of a result.

``summary.json`` and ``report.md`` carry a ``provenance`` block so that an
answer can go into a certification memo:

* rotorstab version and the git commit of the source tree when there is one;
* the UTC time of the run;
* the deck's SHA-256 (of the file bytes) and the full input echoed in SI;
* the method and its numerical self-checks (Liouville, step doubling,
  participation for Floquet; none needed for constant-coefficient MBC).

Examples
--------
>>> p = provenance(inputs={"hub_mass_x": 1.0}, method="mbc")
>>> sorted(p)[:4]
['checks', 'deck', 'deck_sha256', 'git_commit']
>>> p["utc_time"].endswith("Z")
True
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import hashlib
import json
import math
import subprocess
from pathlib import Path
from typing import Optional


def deck_sha256(path) -> Optional[str]:
    """SHA-256 of the deck file's bytes (None when there is no file)."""
    if path is None:
        return None
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def git_commit() -> Optional[str]:
    """The commit of the source tree rotorstab is imported from, if it is a git checkout
    (with ``+dirty`` when it has uncommitted changes); None otherwise."""
    here = Path(__file__).resolve().parent
    try:
        commit = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True,
                                timeout=5)
        if commit.returncode != 0:
            return None
        dirty = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no", "."],
                               capture_output=True, text=True, timeout=5)
        return commit.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return None


def version() -> str:
    try:
        from importlib.metadata import version as _v

        return _v("rotorstab")
    except Exception:
        from rotorstab import __version__

        return str(__version__)


def inputs_si(parameters) -> dict:
    """The validated parameters as plain JSON values, SI units (dataclasses are expanded)."""
    if dataclasses.is_dataclass(parameters) and not isinstance(parameters, type):
        data = dataclasses.asdict(parameters)
    elif isinstance(parameters, dict):
        data = dict(parameters)
    else:
        return {"repr": repr(parameters)}
    return json.loads(json.dumps(data, default=_plain))


def _plain(value):
    try:
        import numpy as np

        if isinstance(value, np.ndarray):
            return value.tolist()
        if isinstance(value, np.generic):
            return value.item()
    except ImportError:
        pass
    return repr(value)


def provenance(*, deck_path=None, inputs=None, method: str = "", checks: Optional[dict] = None,
               options: Optional[dict] = None) -> dict:
    """The ``provenance`` block (see the module docstring)."""
    return {
        "rotorstab_version": version(),
        "git_commit": git_commit(),
        "utc_time": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "deck": None if deck_path is None else str(deck_path),
        "deck_sha256": deck_sha256(deck_path),
        "inputs_si": inputs_si(inputs) if inputs is not None else None,
        "method": method,
        "options": options or {},
        "checks": {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                   for k, v in (checks or {}).items()},
    }


def method_checks(results) -> dict:
    """The numerical self-checks a results object carries, with what each one means."""
    extra = json.loads(results.attrs.get("extra", "{}"))
    out = {}
    if results.method == "floquet" or "liouville_error_max" in extra:
        out["liouville_error_max"] = extra.get("liouville_error_max")
        out["step_error_max"] = extra.get("step_error_max")
        part = results.values("participation")
        out["participation_min"] = float(part.min()) if part.size else None
        out["meaning"] = ("Liouville: |ln det Φ(T) − ∫ tr A dt|; step doubling: relative change of Φ(T) "
                          "when the step is halved; participation: energy share of the reported harmonic")
    else:
        out["meaning"] = "constant-coefficient eigenvalues (multiblade coordinates): no integration error"
    return out


def deutsch_note(summary: dict, parameters, damper_inoperative=()) -> Optional[str]:
    """A sentence for the report when the lag dampers exceed Deutsch's minimum and the rotor is
    still unstable, and why that can happen; None otherwise.

    ``damper_inoperative`` (1-based blades) are the dampers out in this run: they count as 0,
    so a damper-out rotor is said to have dissimilar blades."""
    values = [v.get("value") for v in summary.get("deutsch_min_lag_damping", {}).values()]
    values = [v for v in values if v is not None]
    if not values or not summary.get("unstable_ranges_rpm"):
        return None
    blades = getattr(parameters, "blades", None)
    if not blades:
        return None
    out = {int(i) for i in damper_inoperative}
    dampers = [0.0 if i + 1 in out else b.lag_damper for i, b in enumerate(blades)]
    operative = [c for c in dampers if c > 0]
    need = max(values)
    if not operative or min(operative) < need:
        return None
    why = []
    if len(set(dampers)) > 1:
        why.append("the blades are dissimilar (a lag damper differs or is inoperative), so the multiblade "
                   "equations keep periodic terms and the regressing lag mode is no longer damped by the "
                   "mean of the dampers alone")
    if getattr(parameters, "hub_mass_x", None) != getattr(parameters, "hub_mass_y", None) or \
            getattr(parameters, "hub_stiffness_x", None) != getattr(parameters, "hub_stiffness_y", None):
        why.append("the hub is anisotropic, so the x and y hub modes couple through the rotor and Deutsch's "
                   "one-direction criterion does not bound the coupled system")
    if not why:
        why.append("Deutsch's criterion is a product condition on one hub direction with identical blades; "
                   "the full model includes coupling it leaves out")
    return (f"The operative lag dampers ({min(operative):.4g} N·m·s/rad and up) exceed the classical Deutsch "
            f"minimum ({need:.4g} N·m·s/rad), yet the rotor is unstable: " + "; ".join(why) + ".")


def verdict_lines(verdict: dict) -> list[str]:
    """The report's opening lines: the verdict first.

    >>> verdict_lines({"pass": False, "requirement": {"statement": "no growing mode"},
    ...                "reasons": ["unstable"], "worst": None})[0]
    '**Verdict: FAIL** — requirement: no growing mode'
    """
    lines = [f"**Verdict: {'PASS' if verdict['pass'] else 'FAIL'}** — requirement: "
             f"{verdict['requirement']['statement']}", ""]
    for reason in verdict.get("reasons", []):
        lines.append(f"- {reason}")
    w = verdict.get("worst")
    if w:
        lines.append(f"- deciding mode: {w['mode']} at {w['rpm']:.1f} rpm: σ = {w['sigma']:.4g} 1/s, "
                     f"ζ = {w['zeta']:.4g}, {w['frequency']:.4g} Hz (damped)")
    return lines + [""]


def provenance_lines(p: dict) -> list[str]:
    """Markdown lines of the provenance block for ``report.md``."""
    lines = ["## Provenance", "",
             f"- rotorstab {p['rotorstab_version']}" + (f", git commit {p['git_commit']}" if p.get("git_commit")
                                                          else ""),
             f"- run at {p['utc_time']} (UTC)",
             f"- deck: {p.get('deck') or 'n/a'}" + (f", SHA-256 `{p['deck_sha256']}`" if p.get("deck_sha256") else ""),
             f"- method: {p.get('method')}"]
    for k, v in (p.get("checks") or {}).items():
        lines.append(f"- check {k}: {v}")
    if p.get("inputs_si") is not None:
        lines += ["", "Input echoed in SI units:", "", "```json", json.dumps(p["inputs_si"], indent=1), "```"]
    return lines + [""]
