"""Refractive index from a prism at minimum deviation (the spectrometer method).

Model (Snell's law at both faces, docs/chapter-formulas.md §11, air index 1): a prism of
apex angle A deviates a ray least when it crosses symmetrically, inside parallel to the
base; then

    ``n = sin((A + D)/2) / sin(A/2)``,  equivalently  ``D(n) = 2 asin(n sin(A/2)) − A``.

Method: as for the Snell fit (:mod:`.snell`), weighted least squares on the measured
deviations with errors in both variables by the iterated effective variance
``σ_eff² = σ_D² + (∂D/∂A)² σ_A²`` with ``∂D/∂A = n cos(A/2)/√(1 − n² sin²(A/2)) − 1``
(:func:`.fitting.wls_fit`, :func:`scipy.optimize.least_squares`). ``σ(n)`` is not scaled by
``sqrt(χ²_red)`` when the file gives uncertainties (a missing one of the two columns counts
as 0); with neither, both readings are taken as equally uncertain and that σ is estimated
from the scatter (1° nominal, scaled by ``sqrt(χ²/dof)``; ``χ²_red`` reported as None).
Each row also gives ``n_k`` by the formula above with ``σ(n_k)`` from
``∂n/∂D = cos((A + D)/2)/(2 sin(A/2))`` and ``∂n/∂A = −sin(D/2)/(2 sin²(A/2))``. A row is an
``outlier`` when ``|D − D(n)| > 3 σ_eff``.

With a ``wavelength_nm`` column, n is fitted per wavelength (the index disperses), and
with three or more wavelengths Cauchy's ``n(λ) = B + C/λ²`` is fitted to those indices with
:func:`scipy.optimize.curve_fit`.

``--simulate`` traces the bench through an implementation's ``refract`` capability (the
reference adapter by default): for each row, a ray at the symmetric incidence
``(A + D(n))/2`` on the first face, refracted into the prism and out of the second; the
traced deviation must equal ``D(n)`` and the inner ray be parallel to the base, to
:data:`SIM_TOL` rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..protocol import Subject, load_implementation
from .data import Column, LabDataError, read_table
from .fitting import uncertainty_scale, wls_fit
from .simulate import SimulationMismatch
from .snell import NOMINAL_SIGMA_DEG, OUTLIER_PULL

#: Largest accepted |traced − predicted| deviation and inner-ray slope, radians.
SIM_TOL = 1e-9

PRISM_COLUMNS = [
    Column("apex_deg", "number", lo=0.0, hi=180.0, lo_open=True),
    Column("min_deviation_deg", "number", lo=0.0, hi=180.0, lo_open=True),
    Column("apex_err_deg", "error", required=False),
    Column("deviation_err_deg", "error", required=False),
    Column("wavelength_nm", "number", required=False, lo=0.0, hi=1e6, lo_open=True,
           empty_ok=True),
]


@dataclass(frozen=True)
class PrismRow:
    """One reading in radians (``wavelength`` in nm or None)."""

    row: int
    line: int
    apex: float
    deviation: float
    sigma_apex: float
    sigma_dev: float
    wavelength: float | None


@dataclass
class PrismFit:
    """The fit of one wavelength (or of all rows when none is given)."""

    wavelength_nm: float | None
    n: float
    n_sigma: float | None
    fitted: bool
    chi2: float
    dof: int
    chi2_reduced: float | None
    reading_sigma_deg: float | None
    rows: list[dict] = field(default_factory=list)


@dataclass
class PrismResult:
    """All fits; the top-level fields are those of the single fit (None with several)."""

    path: str
    fits: list[PrismFit]
    sigma_scaled: bool
    cauchy: dict | None = None

    def _one(self, name):
        return getattr(self.fits[0], name) if len(self.fits) == 1 else None

    n = property(lambda self: self._one("n"))
    n_sigma = property(lambda self: self._one("n_sigma"))
    fitted = property(lambda self: self.fits[0].fitted)
    chi2 = property(lambda self: self._one("chi2"))
    dof = property(lambda self: self._one("dof"))
    chi2_reduced = property(lambda self: self._one("chi2_reduced"))
    reading_sigma_deg = property(lambda self: self._one("reading_sigma_deg"))

    @property
    def rows(self) -> list[dict]:
        return sorted((r for f in self.fits for r in f.rows), key=lambda r: r["row"])

    @property
    def outliers(self) -> list[int]:
        return [r["row"] for r in self.rows if r["flag"] != "ok"]


def read_prism(path) -> tuple[list[PrismRow], bool]:
    """Rows and whether uncertainties were given; a row with ``A + D ≥ 180°`` is an error
    (no ray has that minimum deviation)."""
    table = read_table(path, PRISM_COLUMNS, min_rows=1)
    given = bool({"apex_err_deg", "deviation_err_deg"} & set(table.columns))
    rows = []
    for k, r in enumerate(table.rows):
        a, d = r["apex_deg"], r["min_deviation_deg"]
        if a + d >= 180.0:
            raise LabDataError(f"{table.where(k)}: apex_deg + min_deviation_deg = {a + d:g} "
                               "must be < 180 (no ray deviates that much at minimum)")
        if given:
            sa, sd = (r["apex_err_deg"] or 0.0), (r["deviation_err_deg"] or 0.0)
        else:
            sa, sd = 0.0, NOMINAL_SIGMA_DEG
        rows.append(PrismRow(k + 1, table.lines[k], math.radians(a), math.radians(d),
                             math.radians(sa), math.radians(sd), r["wavelength_nm"]))
    return rows, given


def deviation(n: float | np.ndarray, apex: np.ndarray) -> np.ndarray:
    """Minimum deviation ``D = 2 asin(n sin(A/2)) − A`` (radians)."""
    return 2.0 * np.arcsin(n * np.sin(apex / 2.0)) - apex


def index_of(apex: float, dev: float) -> float:
    """``n = sin((A + D)/2) / sin(A/2)`` (docs/chapter-formulas.md §11)."""
    return math.sin((apex + dev) / 2.0) / math.sin(apex / 2.0)


def _fit_group(rows: list[PrismRow], given: bool, n_given: float | None, wl) -> PrismFit:
    a = np.array([r.apex for r in rows])
    y = np.array([r.deviation for r in rows])
    sa = np.array([r.sigma_apex for r in rows])
    sd = np.array([r.sigma_dev for r in rows])
    n_max = 1.0 / float(np.max(np.sin(a / 2.0)))

    def root(n):
        return np.sqrt(np.maximum(1.0 - (n * np.sin(a / 2.0)) ** 2, 1e-300))

    def d_n(n):
        return 2.0 * np.sin(a / 2.0) / root(n)

    def sigma_eff(n):
        dd_da = n * np.cos(a / 2.0) / root(n) - 1.0
        return np.sqrt(sd * sd + dd_da * dd_da * sa * sa)

    if n_given is not None:
        if not n_given < n_max:
            raise LabDataError(f"--n {n_given:g}: a prism of apex {math.degrees(a.max()):g} deg "
                               f"has no minimum deviation for n >= {n_max:.6g}")
        n, n_sigma = float(n_given), None
        chi2 = float(np.sum(((y - deviation(n, a)) / sigma_eff(n)) ** 2))
        dof = len(rows)
    else:
        n0 = float(np.median([index_of(r.apex, r.deviation) for r in rows]))
        lo, hi = 1e-6, n_max * (1.0 - 1e-12)
        fit = wls_fit(y, lambda n: deviation(n, a), d_n, sigma_eff,
                      min(max(n0, lo * 2), hi * (1 - 1e-9)), lo, hi)
        n, n_sigma, chi2 = fit.n, fit.sigma, fit.chi2
        dof = len(rows) - 1
    scale, chi2_red, reading = uncertainty_scale(chi2, dof, given, NOMINAL_SIGMA_DEG)
    if n_sigma is not None:
        n_sigma *= scale
    out = []
    s_eff = sigma_eff(n) * scale
    pred = deviation(n, a)
    for k, r in enumerate(rows):
        res = r.deviation - pred[k]
        half = r.apex / 2.0
        dn_dd = math.cos((r.apex + r.deviation) / 2.0) / (2.0 * math.sin(half))
        dn_da = -math.sin(r.deviation / 2.0) / (2.0 * math.sin(half) ** 2)
        sig_n = math.hypot(dn_dd * r.sigma_dev * scale, dn_da * r.sigma_apex * scale)
        out.append({"row": r.row, "line": r.line, "apex_deg": math.degrees(r.apex),
                    "min_deviation_deg": math.degrees(r.deviation), "wavelength_nm": r.wavelength,
                    "predicted_deg": math.degrees(pred[k]), "residual_deg": math.degrees(res),
                    "sigma_eff_deg": math.degrees(s_eff[k]), "pull": res / s_eff[k],
                    "n_row": index_of(r.apex, r.deviation), "n_row_sigma": sig_n,
                    "flag": "outlier" if abs(res) > OUTLIER_PULL * s_eff[k] else "ok"})
    return PrismFit(wl, n, n_sigma, n_given is None, chi2, dof, chi2_red, reading, out)


def fit_prism(rows: list[PrismRow], uncertainties_given: bool, n_given: float | None = None,
              path: str = "<data>") -> PrismResult:
    """Fit ``n`` per wavelength (or to all rows) and Cauchy's law over ≥ 3 wavelengths.

    Raises
    ------
    LabDataError
        Too few rows in a wavelength group to fit (1 when uncertainties are given, 2 when
        the scatter is estimated too), or an impossible ``--n``.
    """
    groups: dict[float | None, list[PrismRow]] = {}
    for r in rows:
        groups.setdefault(r.wavelength, []).append(r)
    if None in groups and len(groups) > 1:
        r = groups[None][0]
        raise LabDataError(f"{path} row {r.row} (line {r.line}): wavelength_nm is empty while "
                           "other rows give one")
    need = (0 if n_given is not None else 1) + (0 if uncertainties_given else 1)
    fits = []
    for wl, grp in sorted(groups.items(), key=lambda kv: kv[0] or 0.0):
        if len(grp) < max(need, 1):
            what = "fit n" if uncertainties_given else "fit n and estimate the scatter"
            at = "" if wl is None else f" at {wl:g} nm"
            raise LabDataError(f"{path}: {len(grp)} row{'s' if len(grp) != 1 else ''}{at}, "
                               f"need at least {need} to {what}")
        fits.append(_fit_group(grp, uncertainties_given, n_given, wl))
    cauchy = _cauchy(fits) if len(fits) >= 3 and n_given is None else None
    return PrismResult(path, fits, not uncertainties_given, cauchy)


def _cauchy(fits: list[PrismFit]) -> dict:
    """``n(λ) = B + C/λ²`` (λ in µm) fitted to the per-wavelength indices."""
    from scipy.optimize import curve_fit

    lam = np.array([f.wavelength_nm for f in fits]) / 1000.0
    n = np.array([f.n for f in fits])
    sig = np.array([f.n_sigma or 0.0 for f in fits])
    absolute = bool(np.all(sig > 0))
    p, cov = curve_fit(lambda x, b, c: b + c / x**2, lam, n, p0=[n.mean(), 0.0],
                       sigma=sig if absolute else None, absolute_sigma=absolute)
    resid = n - (p[0] + p[1] / lam**2)
    chi2 = float(np.sum((resid / sig) ** 2)) if absolute else None
    return {"B": float(p[0]), "C_um2": float(p[1]), "B_sigma": float(math.sqrt(cov[0, 0])),
            "C_sigma_um2": float(math.sqrt(cov[1, 1])), "chi2": chi2, "dof": len(fits) - 2,
            "sigma_from_fits": absolute}


# The bench traced through an implementation's refract capability ---------------------

@dataclass
class PrismSimulation:
    """Per-row traced deviations and the worst disagreement."""

    n: float
    implementation: str
    rows: list[dict] = field(default_factory=list)
    worst_rad: float = 0.0
    worst_row: int | None = None


def simulate_prism(result: PrismResult, subject: Subject | str | None = None
                   ) -> PrismSimulation:
    """Trace each row's prism at minimum deviation with the ``refract`` of ``subject``
    (a :class:`~optics_checks.protocol.Subject`, an ``--impl`` spec, default the reference).

    Raises
    ------
    SimulationMismatch
        The traced deviation differs from ``D(n)`` by more than :data:`SIM_TOL`, the inner
        ray is not parallel to the base, or the implementation reports TIR.
    """
    if not isinstance(subject, Subject):
        subject = Subject(load_implementation(subject or "reference"))
    if "refract" not in subject.capabilities:
        raise SimulationMismatch(f"implementation {subject.name!r} has no refract capability")
    by_wl = {f.wavelength_nm: f.n for f in result.fits}
    sim = PrismSimulation(result.fits[0].n, subject.name)
    for r in result.rows:
        n = by_wl[r["wavelength_nm"]]
        a = math.radians(r["apex_deg"])
        d_pred = float(deviation(n, np.array(a)))
        theta1 = (a + d_pred) / 2.0
        half = a / 2.0
        # apex up (+y), faces at ±A/2 from the vertical; outward normals:
        n_left = np.array([[-math.cos(half), math.sin(half), 0.0]])
        n_right = np.array([[math.cos(half), math.sin(half), 0.0]])
        d_in = np.array([[math.cos(theta1 - half), math.sin(theta1 - half), 0.0]])
        t1, tir1 = subject.refract(d_in, n_left, 1.0 / n)
        t1 = t1 / np.linalg.norm(t1)
        t2, tir2 = subject.refract(t1, -n_right, n)
        where = f"row {r['row']} (apex {r['apex_deg']:.6g} deg, n = {n:.9g})"
        if tir1[0] or tir2[0]:
            raise SimulationMismatch(f"{where}: {subject.name} reports total internal "
                                     "reflection at minimum deviation")
        t2 = t2[0] / np.linalg.norm(t2[0])
        traced = math.atan2(float(np.linalg.norm(np.cross(d_in[0], t2))), float(d_in[0] @ t2))
        slope = abs(math.atan2(float(t1[0, 1]), float(t1[0, 0])))
        diff = abs(traced - d_pred)
        if diff > SIM_TOL or slope > SIM_TOL:
            raise SimulationMismatch(f"{where}: traced deviation {math.degrees(traced):.9f} deg "
                                     f"vs D(n) = {math.degrees(d_pred):.9f} deg, inner ray "
                                     f"{slope:.2e} rad off the base (tolerance {SIM_TOL:g} rad)")
        sim.rows.append({"row": r["row"], "apex_deg": r["apex_deg"],
                         "measured_deg": r["min_deviation_deg"],
                         "predicted_deg": math.degrees(d_pred), "traced_deg": math.degrees(traced),
                         "diff_rad": diff, "inner_slope_rad": slope})
        if diff >= sim.worst_rad:
            sim.worst_rad, sim.worst_row = diff, r["row"]
    return sim


# Output --------------------------------------------------------------------------------

def payload(res: PrismResult, sim: PrismSimulation | None) -> dict:
    """The ``--json`` report: the keys of the other fits, plus per-wavelength fits."""
    out = {"command": "prism", "file": res.path, "n": res.n, "n_sigma": res.n_sigma,
           "fitted": res.fitted, "chi2": res.chi2, "dof": res.dof,
           "chi2_reduced": res.chi2_reduced, "sigma_scaled": res.sigma_scaled,
           "reading_sigma_deg": res.reading_sigma_deg, "flagged": res.outliers,
           "rows": res.rows}
    if any(f.wavelength_nm is not None for f in res.fits):
        out["wavelengths"] = [{"wavelength_nm": f.wavelength_nm, "n": f.n, "n_sigma": f.n_sigma,
                               "chi2": f.chi2, "dof": f.dof, "chi2_reduced": f.chi2_reduced,
                               "reading_sigma_deg": f.reading_sigma_deg} for f in res.fits]
        out["cauchy"] = res.cauchy
    if sim is not None:
        out["simulation"] = {"n": sim.n, "implementation": sim.implementation,
                             "worst_rad": sim.worst_rad, "worst_row": sim.worst_row,
                             "rows": sim.rows}
    return out


def text(res: PrismResult, sim: PrismSimulation | None, table) -> str:
    """The human-readable report (``table`` formats aligned columns)."""
    lines = [f"{res.path}: {len(res.rows)} minimum-deviation readings"]
    scaled = ("sigma scaled by sqrt(chi2_red): no uncertainties given" if res.sigma_scaled
              else "sigma from the given uncertainties, not scaled")
    for f in res.fits:
        at = "" if f.wavelength_nm is None else f" at {f.wavelength_nm:g} nm"
        if f.fitted:
            lines.append(f"n{at} = {f.n:.5f} +/- {f.n_sigma:.5f}   (weighted least squares on "
                         f"D = 2 asin(n sin(A/2)) - A; {scaled})")
        else:
            lines.append(f"n{at} = {f.n:.6g} (given with --n, not fitted)")
        if f.chi2_reduced is not None:
            lines.append(f"  chi2_red = {f.chi2_reduced:.3f}   (chi2 = {f.chi2:.2f}, "
                         f"dof {f.dof})")
        elif f.reading_sigma_deg is not None:
            lines.append(f"  chi2_red: n/a (reading error estimated from the scatter: "
                         f"{f.reading_sigma_deg:.3f} deg, dof {f.dof})")
    if res.cauchy:
        c = res.cauchy
        lines.append(f"Cauchy n = B + C/lambda^2: B = {c['B']:.5f} +/- {c['B_sigma']:.5f}, "
                     f"C = {c['C_um2']:.5f} +/- {c['C_sigma_um2']:.5f} um^2")
    lines.append("")
    fmt = lambda x, f="{:.3f}": "-" if x is None else f.format(x)  # noqa: E731
    body = [[str(r["row"]), fmt(r["apex_deg"]), fmt(r["min_deviation_deg"]),
             fmt(r["wavelength_nm"], "{:g}"), fmt(r["predicted_deg"]),
             fmt(r["residual_deg"], "{:+.3f}"), fmt(r["sigma_eff_deg"]),
             fmt(r["n_row"], "{:.5f}"), fmt(r["n_row_sigma"], "{:.5f}"),
             fmt(r["pull"], "{:+.2f}"), r["flag"]] for r in res.rows]
    lines.append(table(["row", "apex", "min_dev", "lambda_nm", "predicted", "residual",
                        "sigma_eff", "n_row", "sigma_n", "pull", "flag"], body))
    lines.append("(degrees; residual = measured - predicted minimum deviation)")
    lines.append("flagged rows: " + (", ".join(map(str, res.outliers)) or "none")
                 + "  (outlier: |residual| > 3 sigma_eff)")
    if sim is not None:
        lines += ["", f"simulation: {sim.implementation} refracting at both faces, ray at the "
                  "symmetric incidence (A + D(n))/2"]
        body = [[str(r["row"]), fmt(r["apex_deg"]), fmt(r["measured_deg"]),
                 f"{r['predicted_deg']:.9f}", f"{r['traced_deg']:.9f}", f"{r['diff_rad']:.1e}"]
                for r in sim.rows]
        lines.append(table(["row", "apex", "measured", "D(n)", "traced", "|traced-D| rad"],
                           body))
        lines.append(f"worst |traced - D(n)| = {sim.worst_rad:.2e} rad (row {sim.worst_row}); "
                     f"tolerance {SIM_TOL:g} rad: OK")
    return "\n".join(lines)


def figure(res: PrismResult, simulation=None):
    """Each reading's n with its error bar, against the row (coloured by wavelength)."""
    from .plots import _figure

    fig, (ax,) = _figure(1, 4.0)
    for k, f in enumerate(res.fits):
        lab = "n per reading" if f.wavelength_nm is None else f"{f.wavelength_nm:g} nm"
        ax.errorbar([r["row"] for r in f.rows], [r["n_row"] for r in f.rows],
                    yerr=[r["n_row_sigma"] for r in f.rows], fmt="o", capsize=3,
                    color=f"C{k}", label=lab)
        ax.axhline(f.n, color=f"C{k}", lw=1.0)
        if f.n_sigma:
            ax.axhspan(f.n - f.n_sigma, f.n + f.n_sigma, color=f"C{k}", alpha=0.15)
    ax.set_xlabel("data row")
    ax.set_ylabel("refractive index")
    ax.set_title("prism at minimum deviation: n = sin((A + D)/2) / sin(A/2)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig
