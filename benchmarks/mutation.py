"""Mutation testing of the suite itself: mutate whole tracer files, let one killer command
(``optics-checks run --impl reference`` by default) kill the mutants.

Why an AST mutator and not mutmut or cosmic-ray (both install from PyPI): mutmut 3 only
drives pytest (its trampolines need the test runner), and the killer here must be the
``optics-checks`` command alone; cosmic-ray takes any test command but mutates the files
in place and cannot sample by file. This engine:

* **scope**: whole files (:class:`Profile`), module constants, class bodies, shortcuts
  such as the torus's ``occludes``/``clears`` included; only docstrings are skipped. The
  default profile :data:`FUNCTIONS` covers ``optics.py``, ``roots.py``, ``sampling.py``,
  ``vec.py``, ``lights/attenuation.py`` and every shape module (``shapes/base.py``, the
  shared helpers, is not in it);
* **operators**, each applied at every position (every operator of a comparison chain
  ``a < b <= c`` separately): ``+``↔``−``, ``*``↔``/``, ``**``→``*``, ``&``↔``|``,
  augmented ``+=``↔``−=`` and ``*=``↔``/=``, ``<``↔``<=``, ``>``↔``>=``, ``==``↔``!=``,
  ``and``↔``or``, ``−x``→``x``, ``not x``→``x``, ``~x``→``x``, ``np.minimum``↔``np.maximum``,
  ``any``↔``all``, ``abs(x)``/``np.abs(x)``→``x``, ``np.where(c, a, b)``→``np.where(c, b, a)``,
  ``True``↔``False``, a numeric constant ``c``→``c + 1`` and ``2``→``1``;
* **no duplicate points**: the module is walked once (a nested function is not visited
  twice) and mutants whose mutated source is identical to an earlier one's (or to the
  original) are dropped;
* **stratified sampling**: ``--max N`` draws from every file in proportion to its number
  of points (largest remainders), seeded, each file from its own stream (seed and path),
  so editing one file re-draws only that file's mutants (``--shared-stream``: the
  earlier sampler, one stream for all files);
* each mutant is one change written into a temporary copy of the package put first on
  ``PYTHONPATH`` with a snapshot of ``optics_checks`` (the worktree is never modified), and
  judged by one fresh killer process: killed when it exits non-zero (a failing or erroring
  check, or a crash of the checks' child, which the run reports as an error) or when the
  whole killer exceeds ``--timeout`` (a mutant that hangs the suite is caught by it);
* **cheap kills, exact answers**: the default killer runs with ``--fail-fast`` (it stops
  at the first failing check) and ``--first`` (the checks likeliest to kill a mutant of
  that file run first: :attr:`Profile.first`, plus the checks that killed earlier mutants
  of the same file in this run). Neither changes which checks a survivor must pass — a
  survivor still runs all of them — so killed/survived is the answer of the whole run;
  ``killed_by`` names only the first failing check;
* **verdicts**: a survivor is *live* unless :data:`VERDICTS` classifies it, by a stable
  key, as ``equivalent`` (argued exact: the same values on every input) or
  ``accuracy`` (an accuracy-only change inside the suite's bound, with its measured size).
  The score is killed / (sampled − equivalent); accuracy-only survivors stay in the
  denominator and are reported as their own class. A binomial (Clopper–Pearson) 95 %
  interval from ``scipy.stats`` goes with it.

Other profiles build a :class:`Profile` and call :func:`run_profile`, or, as
``benchmarks/mutation_render.py`` (which first skips the lines its killer never runs),
their own loop over the building blocks: :func:`enumerate_mutants`,
:func:`stratified_sample`, :func:`mutated_source`, :func:`run_killer` and :func:`score`.

Usage::

    nice -n 10 python benchmarks/mutation.py [--max 150] [--seed 13] [--timeout 180]
                                             [--only optics,roots] [--json out.json]
                                             [--list] [--ids 3,17] [--jobs 2]
                                             [--checks NAMES] [--merge A.jsonl,B.jsonl]
                                             [--select coverage] [--resume F] [--by-file]
                                             [--stale A.jsonl,B.jsonl] [--register]
                                             [--impl NAME]

``--checks`` runs a killer of only the named checks (the delta run of checks added after
a whole run: a mutant the earlier run's checks did not kill is killed by the whole suite
exactly when it fails one of the added ones); ``--merge`` combines such runs.

``--impl NAME`` runs the killer on another implementation (``optics-checks run --impl
NAME``, ``reference`` replaced; :func:`with_impl`): ``povray`` judges the shapes' SDL
exporters (``povray()``), which only the POV-Ray adapter calls. The unmutated copy must
pass the killer as for the default (a failing check of the baseline would kill every
mutant: restrict the killer with ``--checks`` to the checks it passes) and pass at least
one check (a renderer skips every function-level check; a killer that skips everything,
e.g. without ``povray`` installed, could kill nothing). Every row records ``impl``, and
``--merge`` names the mutants another implementation's killer killed; ``--resume`` keeps
only the rows of the same implementation. Not with ``--select coverage``: the coverage
map is measured on the default implementation.

Ids and keys (:meth:`Mutant.key`) are frozen by the profile's registry
(:mod:`benchmarks.mutation_ids`): an edit of a tracer file renumbers and renames no
mutant. ``--merge`` leaves **stale** rows (their function changed since they ran) and
those of retired mutants out of the score and lists them with the command that re-runs
them; ``--stale FILES`` selects exactly those mutants; ``--register`` appends today's new
points to the registry.

``--select coverage`` runs on each mutant only the checks that execute its site
(:mod:`benchmarks.mutation_coverage`: the same killed/survived answer, a survivor costs a
quarter; a mutant no check executes is recorded ``not covered``, a survivor).
``--resume FILE`` keeps the rows of a stopped run and runs the rest; ``--by-file`` runs
file by file (a stopped whole-set run has whole files done), and with ``--merge`` prints
the census by file. The whole set::

    nice -n 10 python benchmarks/mutation.py --ids $(seq -s, 0 1922) --select coverage \
        --by-file --jobs 1 --json census.json [--resume census.jsonl]
    python benchmarks/mutation.py --merge census.jsonl --by-file
"""

from __future__ import annotations

import argparse
import ast
import contextlib
import dataclasses
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator, Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script, or loaded from its path by the tests
    sys.path.insert(0, str(ROOT))

from benchmarks import mutation_ids  # noqa: E402

PACKAGE = ROOT / "reference_tracer"
#: The implementation the default killer checks (the value of its ``--impl``).
DEFAULT_IMPL = "reference"
KILLER = ("-m", "optics_checks", "run", "--impl", DEFAULT_IMPL)


def _impl_at(killer: Sequence[str]) -> list[int]:
    """Positions of the killer's ``--impl`` options (each followed by its value)."""
    return [i for i, a in enumerate(killer[:-1]) if a == "--impl"]


def impl_of(killer: Sequence[str]) -> str | None:
    """The implementation an ``optics-checks run`` killer checks: the value of its last
    ``--impl`` (None for a killer without one, e.g. a pytest killer)."""
    at = _impl_at(killer)
    return killer[at[-1] + 1] if at else None


def with_impl(killer: Sequence[str], impl: str) -> tuple[str, ...]:
    """``killer`` checking ``impl`` instead (``--impl NAME``): the value of its ``--impl``
    replaced, everything else (``--fail-fast``, ``--only``, ``--first``) kept.

    Raises
    ------
    ValueError
        When ``killer`` has no ``--impl`` to replace.
    """
    at = _impl_at(killer)
    if not at:
        raise ValueError(f"the killer {' '.join(killer)!r} has no --impl to replace")
    out = list(killer)
    for i in at:
        out[i + 1] = impl
    return tuple(out)


@dataclasses.dataclass(frozen=True)
class Profile:
    """What to mutate and what judges it.

    Attributes
    ----------
    name : str
    package : Path
        The package directory copied (and mutated) per run.
    files : tuple of str
        Files, relative to ``package``, mutated as a whole.
    killer : tuple of str
        Arguments after ``python``; exit status 0 = the mutant survived.
    snapshot : tuple of Path
        Other packages copied beside it (a snapshot of the suite: editing the worktree
        during a run changes nothing).
    exclude : frozenset of str
        Names of functions (methods included) left out, with everything nested in them.
    first : tuple of (str, str)
        File prefix → checks run first on its mutants (:meth:`killer_for`).
    registry : Path or None
        The registry of ids and names (:mod:`benchmarks.mutation_ids`); None: ids in walk
        order and line-based keys.
    """

    name: str
    package: Path
    files: tuple[str, ...]
    killer: tuple[str, ...] = KILLER
    snapshot: tuple[Path, ...] = (ROOT / "optics_checks",)
    exclude: frozenset[str] = frozenset()
    first: tuple[tuple[str, str], ...] = ()
    registry: Path | None = None

    def killer_for(self, m: Mutant, learned: Sequence[str] = ()) -> tuple[str, ...]:
        """The killer of mutant ``m``: :attr:`killer`, plus ``--first`` naming the checks
        likeliest to kill it (:attr:`first` entries whose file prefix ``m.file`` starts
        with, and ``learned``: checks that killed earlier mutants of the same file). Only
        the order changes: the same checks run, so the answer is the same."""
        names = [n for prefix, ns in self.first if m.file.startswith(prefix)
                 for n in ns.split(",")] + list(learned)
        return (*self.killer, "--first", ",".join(dict.fromkeys(names))) if names \
            else self.killer


#: With ``--fail-fast`` a killed mutant costs the checks up to its first failure; the
#: checks likeliest to fail for each file run first (:attr:`Profile.first`). A survivor
#: still runs every check.
FAST_KILLER = (*KILLER, "--fail-fast")

_SHAPE_FIRST = "intersections,shadows,batch_intersect,stability_sphere," \
    "stability_cylinder_cone,stability_torus"

FUNCTIONS = Profile(
    "functions", PACKAGE,
    ("optics.py", "roots.py", "sampling.py", "vec.py", "lights/attenuation.py",
     *(f"shapes/{p.name}" for p in sorted((PACKAGE / "shapes").glob("*.py"))
       if p.name not in ("__init__.py", "base.py"))),
    killer=FAST_KILLER,
    first=(("optics.py", "reflection,snell,tir,energy,batch_reflect,batch_refract,"
                         "batch_fresnel,stability_refraction,stability_fresnel"),
           ("roots.py", "roots,stability_quadratic,stability_quartic,batch_solve_quadratic,"
                        "batch_solve_quartic"),
           ("sampling.py", "lights,sampling_jacobian,sampling_deterministic,"
                           "sampling_sensitive,batch_sample_sphere,sampling"),
           ("vec.py", "batch_normalize,stability_vectors,reflection"),
           ("lights/attenuation.py", "render_attenuation_mixed,render_attenuation_fit,"
                                     "render_attenuation_bounded,render_inverse_square_cosine"),
           ("shapes/", _SHAPE_FIRST)),
    registry=mutation_ids.registry_path("functions"))

#: Survivor verdicts, by :meth:`Mutant.key`: ("equivalent" | "accuracy", reason). Only
#: what was argued is here; everything else that survives is live.
#: The quartic families the roots.py accuracy-only verdicts of 2026-12-24 are measured on
#: (docs/function-checks.md §4 describes them; judged as roots_quartic_corpus).
_FAMILIES = ("on 3,344 quartics judged by roots_quartic_corpus's rule against the mpmath "
             "clusters (1,200 near-triple, 1,500 of the corpus's first kinds, 200 triple "
             "and 4-cluster, the 144 clustered corpus rows, 300 small roots beside one "
             "1e4..1e6 larger) it fails no row")

#: The common part of the argument of the flat certificates that cull fewer hits.
_FEWER_CULLS = (
    "the flat's roots then decide those hits' shadow rays, and the certificate is exact for "
    "the roots as computed (docs/architecture.md, 'Flat shapes behind their plane'): where "
    "the original culls, every root is <= 0, no crossing in (0, t_max), so the "
    "transmittance is the same bit for bit and only more shadow rays are tested "
    "(tests/benchmarks/test_mutation_flat_separation_r17.py: a subset on random and aimed "
    "inputs, the flat scenes rendered bit for bit)")

#: The flags' argument (Disk, Rectangle, Plane ``convex``/``flat``): the flags only decide
#: which shadow rays skip the shape's roots (World._skip_own_points, World._crossed_once,
#: shapes.base.clear_separated); False skips fewer.
_OWN_POINT_PROOF = (
    "the shape's roots then decide those rays, and they find no crossing: an own point p has "
    "a known side s (+1/-1: the lit side N faces, or the grid light's side by plane_side), "
    "its shadow rays start at the origin spawned to side s (rays.spawn: 256 eps max|p| along "
    "s n, far above refine's few-ulp error in n.(p - c), so the computed numerator n.(o - c) "
    "has sign s) and go toward light points on side s (n.d of sign s: a lit sample has "
    "N.L > 1e-10 and the grid's side has plane_side's margin, both far above the dot's "
    "rounding), so every root t = -n.(o - c)/n.d is < 0, never in (0, t_max): "
    "the same transmittance bit for bit, only more shadow rays tested "
    "(tests/benchmarks/test_mutation_flat_flags_r17.py: fifteen scenes with front- and "
    "back-lit flats, sampled and grid lights, rendered bit for bit; the rays kept counted)")
_NOT_CONVEX = (
    "World._skip_own_points no longer culls the flat's own points (the non-convex path asks "
    "supports(), None for a flat), and World._crossed_once still skips it (flat); "
    + _OWN_POINT_PROOF)
_NOT_FLAT = (
    "World._skip_own_points culls the flat's own points only on side +1 (convex, not flat), "
    "a subset, and clear_separated skips the shape (the separated certificates' cull, a "
    "subset: see the Disk/Rectangle.separated rows); "
    + _OWN_POINT_PROOF)
_SOLID_NOT_CONVEX = (
    "a closed convex solid taken as not convex loses two shortcuts, each exact for the roots "
    "as computed, so only more shadow rays are tested: World._skip_own_points no longer culls "
    "its own points leaving outward (supports() is None for it; from the origin spawned "
    "outward along a direction with N.L > 1e-10 the tangent plane keeps every root <= 0, the "
    "reintersect property the tracer's tests check), and World._crossed_once no longer marks "
    "the rays that leave it once (own points lit from inside, points strictly inside): their "
    "roots give the one crossing, and World.crossed_filters multiplies the same filters in "
    "transmittance's order, the same bits "
    "(tests/benchmarks/test_mutation_flat_flags_r17.py: the flat scenes and glass and opaque "
    "spheres, boxes and half-cylinders under lights outside and inside a glass ball, both "
    "filter modes, bit for bit; the own-point rays kept and the crossings traced counted)")

#: vecs24 (twelfth stop): set_cols' premise and _length's safe-range ties.
_SET_COLS_LAYOUT = (
    "set_cols: every caller passes a 1-D array or a 2-D batch (every call of the reference "
    "and reference32 runs is one), where both paths write the same elements whatever the "
    "layout (reshape(-1, shape[-1]) of a 2-D array is a view of it, of a 1-D one a (1, N) "
    "view); the mutant differs only on arrays of 3 or more dimensions "
    "(tests/benchmarks/test_mutation_vec_r18.py)")
_SAFE_TIE = (
    "_length's safe-range test at the tie %s: only a column whose squared length is exactly "
    "the bound changes between the direct sqrt(x²+y²+z²) and the rescaled length; measured "
    "on 2,000 such columns per end and precision, alone and beside an out-of-range column: "
    "length and unit vector move by at most 2.25u, inside stability_vectors' 8u and "
    "batch_normalize's 4u (tests/benchmarks/test_mutation_vec_r18.py)")
VERDICTS: dict[str, tuple[str, str]] = {
    "shapes/plane.py:54:43-54:46:constant:0.0->1.0#0": (
        "equivalent", "may_shadow's light-side test s_p >= 1 instead of >= 0: a cull made "
        "more conservative. With the light's sphere wholly at s > 0 and 0 <= s_p < 1 the "
        "segment to the light stays in s >= 0, so the traced test that now runs finds no "
        "crossing of the plane (s_p = 0 points spawn to the light's side): the same answer"),
    "shapes/cylinder.py:144:40-144:43:constant:1.0->2.0#0": (
        "equivalent", "refine: the placeholder of rho = 0 (1 → 2) only scales q_p, which "
        "is the zero vector exactly there: radius/1·0 = radius/2·0 = 0, every other row "
        "takes rho"),
    "shapes/torus.py:137:50-137:69:binop:Sub->Add#0": (
        "accuracy", "occludes: the 'certainly inside the tube' test uses minor + margin "
        "instead of minor − margin, so a segment crossing the axis plane up to "
        "margin = 1e-6·minor (+64 eps·scale) outside the tube counts as occluded: the "
        "shadow's silhouette grows by 2e-6 of the minor radius"),
    "shapes/torus.py:20:14-20:18:constant:1e-06->1.000001#0": (
        "accuracy", "_CULL_SLACK 1e-6 → 1.000001: the bounding-sphere cull radius doubles; "
        "as the 1.0 → 2.0 mutant of the same line, more misses reach the quartic"),
    "shapes/torus.py:100:43-100:75:binop:Mult->Div#0": (
        "accuracy", "cull radius bound/(1 + 1e-6) instead of bound·(1 + 1e-6): rays whose "
        "line passes within 2e-6 of the bounding radius of the outer equator are culled, a "
        "tangency band of 2e-6 relative"),
    "shapes/cone.py:83:29-83:38:compare:GtE->Gt#0": (
        "accuracy", "open cone: a wall crossing exactly at the base plane (zt == 0) is "
        "dropped; zero-width set of rays on the rim, where hit or miss is free within the "
        "edge band"),
    "shapes/disk.py:20:16-20:17:constant:1->2#0": (
        "equivalent", "Disk.max_roots 1 → 2: the declared row count of roots(), read by no "
        "code of reference_tracer or optics_checks (grep: only the pytest contract test "
        "compares it with roots().shape); roots() still returns one row, so every value "
        "the tracer computes is the same"),
    # triage of the whole-set census (eighth stop, written after the census ran)
    "shapes/sphere.py:26:16-26:17:constant:2->3#0": (
        "equivalent", "Sphere.max_roots 2 → 3: as Disk.max_roots, a declaration read by no "
        "code of reference_tracer or optics_checks; roots() still returns its two rows"),
    "shapes/sphere.py:26:16-26:17:constant:2->1#0": (
        "equivalent", "Sphere.max_roots 2 → 1: as Disk.max_roots, a declaration read by no "
        "code of reference_tracer or optics_checks; roots() still returns its two rows"),
    "shapes/rectangle.py:19:16-19:17:constant:1->2#0": (
        "equivalent", "Rectangle.max_roots 1 → 2: as Disk.max_roots, a declaration read by no "
        "code of reference_tracer or optics_checks; roots() still returns its one row"),
    **{f"shapes/{f}.py:{line}:16-{line}:17:constant:{a}->{b}#0": (
        "equivalent", f"{f}: max_roots {a} → {b}: as Disk.max_roots, a declaration read by no "
        "code of reference_tracer or optics_checks; roots() returns the rows it returns")
       for f, line, n in (("box", 20, 2), ("cone", 38, 2), ("cylinder", 62, 2),
                          ("half_cylinder", 57, 2), ("torus", 64, 4))
       for a, b in ((n, n + 1), (n, 1) if n == 2 else (n, n + 1))},
    "shapes/disk.py:40:55-40:58:constant:1.0->2.0#0": (
        "equivalent", "roots: the divisor placeholder where d·n == 0 (1 → 2) changes t only "
        "on rows not ok, where t feeds only off and inside, and the result is "
        "np.where(ok & inside, t, inf) = inf either way; t stays finite there (no new "
        "overflow); every ok row is unchanged"),
    "lights/attenuation.py:13:61-13:65:constant:True->False#0": (
        "equivalent", "read_attenuation's vector read with nonnegative=False: a negative "
        "coefficient c is nonzero and below 1e-12, so the range rule of the same function "
        "refuses it (and -0.0 passes both rules), so the same scenes are accepted and "
        "refused and every image is the same; only the refusal's wording changes "
        "(tests/optics_checks/checks/test_render_refuses_forbidden.py runs the mutated reader "
        "on negative, subnormal, zero-signed and legal vectors)"),
    "lights/attenuation.py:13:78-13:83:constant:False->True#0": (
        "equivalent", "read_attenuation's vector read with magnitudes=True: adds the "
        "generic [1e-30, 1e30] range test before the stricter [1e-12, 1e12] one of the "
        "same function, so the same scenes are accepted and refused (exit status 2 either "
        "way) and every image is the same; only the refusal's wording for a coefficient "
        "beyond 1e30 changes"),
    "shapes/torus.py:165:33-165:42:binop:Mult->Div#0": (
        "equivalent", "clears: sure = r / 1e-6 instead of r·1e-6, a margin of 1e6·r: the "
        "widened slab covers every segment near the torus, so the only segments still "
        "declared clear are those missing the widened slab, a subset of those the "
        "original clears; every other segment goes to the roots. The answers equal the "
        "original's wherever the original certificate is right, which shadow_segments "
        "checks against the exact segment (a certificate may only be more cautious)"),
    "shapes/torus.py:194:13-194:42:binop:Add->Sub#0": (
        "accuracy", "_pieces_clear: margin − 64ε·hi instead of + 64ε·hi: the rounding "
        "allowance of ρ at the far end is subtracted, so a segment whose (ρ, z) box passes "
        "within r + margin ± 128ε·t_max of the core point may be declared clear: a "
        "tangency band of 128ε·t_max (2.8e-14·t_max in float64), inside the 4096u·P band "
        "where shadow_segments leaves the answer free"),
    "shapes/half_cylinder.py:107:17-107:31:dropcall:abs(x)->x#0": (
        "accuracy", "_part: d_base = z + h/2 instead of |z + h/2|: differs only at points "
        "below the base plane (outside the solid), where the base cap is chosen even if "
        "another face is nearer; hit points are there only by rounding, so the choice "
        "changes only within a few ulps of the base rim, where both faces meet and either "
        "normal is the edge's (an edge band of the refined point's rounding, ~4ε·|p|)"),
    "shapes/box.py:20:16-20:17:constant:2->1#0": (
        "equivalent", "Box.max_roots 2 → 1: declared metadata no code reads (as "
        "disk.max_roots); roots() still returns two rows"),
    "shapes/cylinder.py:118:40-118:43:constant:0.0->1.0#0": (
        "equivalent", "open tube: the placeholder wall root of non-finite rows 0 → 1 only "
        "changes zt on rows that keep = finite & … drops anyway"),
    "shapes/torus.py:164:15-164:19:constant:64.0->65.0#0": (
        "equivalent", "clears: fuzz 64ε → 65ε: every margin of the certificate grows, so "
        "it clears a subset of what it cleared and the roots decide the rest (the "
        "certificate is only more cautious; shadow_segments checks the original's)"),
    "shapes/torus.py:164:15-164:25:binop:Mult->Div#0": (
        "equivalent", "clears: fuzz 64/ε instead of 64ε (astronomical): the widened slab "
        "holds every segment and every margin is huge, so nothing near the torus is "
        "cleared and the roots decide: a more cautious certificate"),
    "shapes/torus.py:200:22-200:29:binop:Sub->Add#0": (
        "equivalent", "_pieces_clear: pieces split lo + (hi + lo)·k/P: they cover "
        "[lo, hi + 2·lo] ⊇ [lo, hi] (lo ≥ 0), and each piece's (ρ, z) box bounds the "
        "segment over it (ρ convex, z affine), so a clear answer still implies the true "
        "stretch is clear: a more cautious certificate"),
    "optics.py:75:12-75:38:dropcall:abs(x)->x#0": (
        "accuracy", "fresnel without |cos θi|: identical on the protocol's domain "
        "cos θi ∈ [0, 1] (±0 give the same R); the tracer's one caller (photon tracing, "
        "cos = −d·n_face) is negative only by rounding at grazing, where R changes by O(ε)"),
    "shapes/cylinder.py:132:29-132:62:compare:Lt->LtE#0": (
        "accuracy", "_on_cap: a point exactly as near the cap as the wall takes the cap: "
        "a tie on the rim edge, zero width"),
    "shapes/cylinder.py:38:14-38:22:compare:GtE->Gt#0": (
        "accuracy", "slab: a ray parallel to the caps lying exactly in the base plane "
        "counts as outside: zero measure (the edge band)"),
    "roots.py:200:85-200:88:constant:0.0->1.0#0": (
        "accuracy", "cubic resolvent: u = 1 instead of 0 where big == 0 (p = q = 0 "
        "exactly, a triple root); zero-measure coefficients, and the quartic keeps the "
        "factorisation with the smaller backward error"),
    "shapes/torus.py:178:24-178:42:binop:Mult->Div#0": (
        "accuracy", "clears: the rounding margin of √(r² − z²) is 64ε/w0 instead of "
        "64ε·r²/w0 — a margin of rounding size either way (the band is 64ε·max(1, r²)/w0)"),
    "shapes/cone.py:67:37-67:52:binop:Sub->Add#0": (
        "accuracy", "cone: d_p = d + dz·û instead of d − dz·û; it only enters "
        "b_half = o_p·d_p, and o_p ⊥ û, so the two differ by 2·dz·(o_p·û), the rounding of "
        "o_p's axial part (~ε·|o|)"),
    "shapes/half_cylinder.py:69:11-69:43:compare:Gt->GtE#0": (
        "accuracy", "half-cylinder validation: |cos(flat_normal, axis)| = 1e-9 exactly is "
        "refused instead of accepted: one parameter value of a tolerance"),
    "shapes/half_cylinder.py:142:83-142:90:compare:Lt->LtE#0": (
        "accuracy", "half-cylinder contains(): a point exactly on the cut plane (y = 0) "
        "counts as inside: a boundary of zero width (contains is strict elsewhere too)"),
    # roots.py:203:37 constant 1.0 -> 2.0 (arccos's clip floor -1 -> -2) was accuracy-only
    # until 2026-12-24 (seventh stop) and is live now: its NaN rows go to the companion
    # eigenvalues, which lose the small roots beside a root 1e6..1e9 times larger; on 2,000
    # quartics "a double root c, a simple root, one 1e6..1e9 |c| away" it fails the corpus
    # rule (backward radius, mpmath) on 11 rows the reference passes. No check holds that
    # family: the reference itself fails ~1 row in 2,000-4,000 of it (docs/function-checks.md §4)
    "vec.py:40:39-40:41:unary:USub->drop#0": (
        "equivalent", "set_cols' row path broadcasts v to a.shape[:1] + idx.shape instead "
        "of a.shape[:-1] + idx.shape: the same tuple for a 2-D array, and every caller "
        "passes a 1-D array (handled before, fancy assignment) or a 2-D (k, N) batch "
        "(points, normals, transmittances, visibilities, the torus's roots, the media "
        "stack, light sums, caustics)"),
    "vec.py:129:43-129:46:constant:1.0->2.0#0": (
        "equivalent", "_divide: the divisor placeholder of zero-length columns 1 → 2: "
        "those columns are zero, and 0/2 = 0/1 = 0 (signs of zero kept)"),
    "roots.py:202:72-202:75:constant:1.0->2.0#0": (
        "equivalent", "cubic resolvent: the divisor placeholder where m == 0 (1 → 2) is "
        "never selected, the outer where gives 1.0 there"),
    "shapes/torus.py:206:49-206:59:call:minimum->maximum#0": (
        "accuracy", "_pieces_clear: min(ρc, max(ρa, ρb)) instead of min(ρc, min(ρa, ρb)); "
        "ρc is ρ at the nearest point of the piece, ≤ both ends in real arithmetic and "
        "bit-equal to an end's when clipped there, so only ρc's rounding (~ε·ρ) shows"),
    "shapes/half_cylinder.py:134:25-134:34:compare:Eq->NotEq#0": (
        "accuracy", "half-cylinder refine: x clipped to [−r, r] instead of scaled onto the "
        "radius on the wall and caps (and scaled on the flat face outside its rectangle): "
        "a hit point's x moves by its own rounding (the wall's x is within r already)"),
    "shapes/torus.py:221:16-221:50:binop:Mult->Div#0": (
        "accuracy", "supports: slack max(1e-9, 64ε)/R instead of ·R: the margin that keeps "
        "points near the crest (ρ ≈ R) from counting as supported shrinks for R > 1 and "
        "grows for R < 1, staying far above the rounding of ρ (64ε·|p|) for R < 1e5"),
    "roots.py:122:16-122:20:constant:16.0->17.0#0": (
        "accuracy", "_TANGENT_ULPS 16 → 17: the near-tangent band in which a negative "
        "reduced discriminant counts as a double root widens by 1/16 (17ε·scale)"),
    "vec.py:136:67-136:70:constant:1.0->2.0#0": (
        "equivalent", "_divide: the divisor placeholder of columns that are not huge "
        "(1 → 2) is never selected, the outer where keeps their quotient"),
    "shapes/cone.py:82:42-82:45:constant:0.0->1.0#0": (
        "equivalent", "open cone: the placeholder root of non-finite rows 0 → 1 only "
        "changes zt on rows that keep = finite & … drops anyway"),
    "shapes/cone.py:138:16-138:32:compare:Lt->LtE#0": (
        "accuracy", "capped cone contains(): a point exactly on the wall (ρ = k·z) counts "
        "as inside: a boundary of zero width"),
    "shapes/half_cylinder.py:57:16-57:17:constant:2->3#0": (
        "equivalent", "HalfCylinder.max_roots 2 → 3: declared metadata no code reads"),
    "shapes/torus.py:100:57-100:60:constant:1.0->2.0#0": (
        "accuracy", "torus cull radius (2 + slack)·bound instead of (1 + slack)·bound: rays "
        "passing between 1 and 2 bounding radii now reach the quartic, which reports them "
        "as misses up to its backward error; exact in real arithmetic, not bit for bit"),
    # third round (docs/function-checks.md §4): measured or argued survivors
    "roots.py:198:31-198:45:dropcall:abs(x)->x#0": (
        "accuracy", "cubic resolvent: cbrt(half_q + sq) without |half_q|, the other Cardano "
        "cube root (cancellation where q < 0): only the resolvent root's accuracy changes, "
        "and the backward-error test sends a poorer factorisation to the other pairings or "
        "the eigenvalues; measured on the fixed solver over the near-triple, corpus-kind, "
        "triple/4-cluster and spread families (3,200 quartics): it fails none, 188 rows "
        "change, by at most 1.8e-4 relative (triple clusters, radius ~(32u)^(1/3))"),
    # (vec.dot's and vec._length's single-3-vector branches, removed as dead code in the
    # seventh stop, had two verdicts here, "vec.py:60:19-60:30:binop:Mult->Div#0" and
    # "vec.py:94:11-94:22:compare:Eq->NotEq#0": line-based keys of the seed-13/29 trees that
    # were never registered, so they name no mutant; --merge leaves their rows out as
    # unknown whatever VERDICTS says. Removed, so that mutation_ids.py check passes.)
    "sampling.py:107:48-107:49:constant:2->3#0": (
        "equivalent", "in law, not bit for bit: the seed-naive sphere light draws "
        "rng.random((n, 3)) and uses its first two columns instead of rng.random((n, 2)): "
        "every point is still θ = πu1, φ = 2πu2 of independent uniform u, and every later "
        "draw is still independent uniform, so every image has the same distribution; "
        "the protocol promises determinism per seed, not a random stream, so no check "
        "can tell them apart (the one verdict that is not bit-exact)"),
    "shapes/torus.py:205:22-205:32:call:maximum->minimum#0": (
        "equivalent", "_pieces_clear: off_rho = min(0, X) instead of max(0, X), X the "
        "signed distance of a piece's rho range from R: a piece whose range misses R "
        "gets 0 (it can then clear only by height), one whose range holds R gets |X|. "
        "Every piece must clear. A piece clearing by height needs its lowest |z| above "
        "r + margin, but the stretch lies in the slab |z| <= r + sure + fuzz and margin "
        "= sure + fuzz + 64eps*hi covers the rounding of z(t): no piece of the slab "
        "clears by height unless the whole piece is above the tube. Pieces holding R "
        "with |X| > 0 need rho = R inside them; rho(t) is convex, so that is at most "
        "two pieces, and the other two must clear by height. So the mutant clears a "
        "stretch only if it is above the tube (truly clear) or by the rounding of rho "
        "at a piece boundary (|X| ~ eps*P, inside the free band): it never clears a "
        "blocked segment, and otherwise the roots decide, as for 1770"),
    # --- the sample of 2026-12-24 (per-file streams, the fixed quartic) ---
    "shapes/plane.py:16:16-16:17:constant:1->2#0": (
        "equivalent", "Plane.max_roots 1 → 2: declared metadata no code reads (as disk's and "
        "box's); roots() still returns one row"),
    "shapes/half_cylinder.py:115:40-115:43:constant:1.0->2.0#0": (
        "equivalent", "normal: the placeholder of rho = 0 (1 → 2) divides x = y = 0 there: "
        "0/1 = 0/2 = 0, every other row takes rho"),
    "shapes/cone.py:117:48-117:51:constant:1.0->2.0#0": (
        "equivalent", "normal: the placeholder of rho = 0 (1 → 2) divides q_p, the zero vector "
        "exactly there: 0/1 = 0/2 = 0, every other row takes rho"),
    "shapes/torus.py:178:24-178:34:binop:Mult->Div#0": (
        "equivalent", "clears: m0 = fuzz + 64/eps·r²/w0 (astronomical): the hole-side "
        "certificate's start and end tests never pass, so it clears nothing and the pieces "
        "or the roots decide: a more cautious certificate (as 1666/1673 of the earlier "
        "sample), the same answers wherever the original certificate is right, which "
        "shadow_segments checks"),
    "shapes/torus.py:135:16-135:35:unary:USub->drop#0": (
        "equivalent", "occludes: t = +z0/dz instead of the mid-plane crossing −z0/dz. The "
        "certificate still says blocked only when the point at some t in (0, t_max) is well "
        "inside the tube (core distance < r − margin) and the end well outside (> r + "
        "margin): the segment then leaves the solid between them, so it is blocked — true "
        "whatever t is; where the certificate stays silent the roots decide. The same "
        "answers"),
    "roots.py:431:64-431:74:dropcall:abs(x)->x#0": (
        "equivalent", "quartic: the tangent band 16 eps (bh² + be) instead of (bh² + |be|) "
        "differs only where be < 0, where the factor's discriminant bh² − be is computed as "
        "(fl(bh²) − be) + e1 with fl(bh²) − be ≥ |be| > |e1|: positive, so no row is flushed "
        "by either band"),
    "roots.py:174:34-174:37:constant:1.0->2.0#0": (
        "equivalent", "_newton_factor: the divisor placeholder where det == 0 (1 → 2): those "
        "rows' steps are multiplied by z = 0; a finite step halved stays finite (0·x = 0 "
        "either way) and an inf or NaN one stays inf or NaN (NaN either way)"),
    "shapes/half_cylinder.py:134:33-134:34:constant:0->1#0": (
        "accuracy", "refine: the wall (part 1) takes clip(x, −r, r) and the flat face "
        "(part 0) min(1, r/ρ)·x instead of the reverse: on the flat face y ≈ 0 so both are "
        "clip(x) up to rounding; on the wall x is within r already and only y is scaled. "
        "Measured on 60,000 random rays at scales 0.01, 1, 100: refined points move by ≤ "
        "1.8e-16 of the scene size, normals by ≤ 1e-15"),
    "shapes/half_cylinder.py:127:33-127:47:compare:LtE->Lt#0": (
        "accuracy", "refine: a flat-face point with |x| == r exactly takes the midpoint-frame "
        "rebuild instead of the plane projection: a tie of zero width on the flat face's "
        "edge; 0 change measured on 60,000 random rays"),
    "shapes/cylinder.py:131:55-131:64:dropcall:abs(x)->x#0": (
        "accuracy", "_on_cap: d_cap = z instead of |z| below mid-height: differs only for "
        "points below the base plane (outside the solid, there by rounding), which then take "
        "the base cap: within ulps of the rim (as 1335 of the earlier sample); 0 change "
        "measured on 120,000 random rays"),
    "shapes/box.py:53:14-53:22:compare:LtE->Lt#0": (
        "accuracy", "box: t0 < t1 instead of <=: a ray exactly through an edge or corner "
        "(entry = exit) misses, a tangency of zero width; 0 change on 60,000 random rays"),
    "shapes/rectangle.py:53:61-53:69:compare:GtE->Gt#0": (
        "accuracy", "rectangle: v > 0 instead of >= 0: a hit exactly on the edge v = 0 is "
        "dropped, a tie of zero width on the rim; 0 change on 60,000 random rays"),
    "shapes/half_cylinder.py:72:37-72:59:binop:Sub->Add#0": (
        "accuracy", "__init__: flat_normal = normalize(f + cos·axis) instead of f − cos·axis: "
        "the validation accepts |cos| ≤ 1e-9 only, so the flat normal is tilted by at most "
        "2e-9 rad off perpendicular instead of 0 (0 for an exactly perpendicular input, as "
        "every checked shape's; 0 change measured on 60,000 rays)"),
    "shapes/plane.py:54:71-54:81:compare:LtE->Lt#0": (
        "accuracy", "may_shadow: s_p < 0 instead of <= 0 on the light-below side: a point "
        "exactly on the plane (s_p = 0) is no longer culled and the traced test decides "
        "it: a tie of zero width (points on the plane are spawned off it)"),
    "shapes/torus.py:164:29-164:65:binop:Add->Sub#0": (
        "accuracy", "clears: fuzz 64 eps (|oc| + R − r) instead of + r: every rounding "
        "margin of the certificate shrinks by 128 eps·r, a tangency band of 2.8e-14·r in "
        "float64, inside the 4096u·P band where shadow_segments leaves the answer free (as "
        "1738 of the earlier sample)"),
    "shapes/cone.py:94:31-94:43:compare:Lt->LtE#0": (
        "accuracy", "cone: lin_lo with b_half <= 0 instead of < 0: one-root rows (a line "
        "parallel to a generator) with b_half exactly 0 change branch, a tie of zero width; "
        "0 change on 120,000 random rays"),
    "roots.py:396:77-396:86:dropcall:abs(x)->x#0": (
        "accuracy", "quartic: the power-of-two scale from sqrt(sqrt(d)) instead of "
        "sqrt(sqrt(|d|)): NaN for d < 0, so np.maximum.reduce gives NaN, frexp(NaN) an "
        "exponent 0, and those rows are solved unscaled (the scale only guards over- and "
        "underflow); measured " + _FAMILIES + ", 4 rows change, by at most 1.8e-5 relative (inside "
        "their cluster radii)"),
    "roots.py:245:15-245:18:constant:8.0->9.0#0": (
        "accuracy", "_FACTOR_ULPS 8 → 9: factorisations with a backward error between 8 and "
        "9 eps are kept instead of re-paired or sent to the eigenvalues; measured "
        + _FAMILIES + ", 7 rows change, by at most 3.2e-5 relative"),
    "roots.py:432:14-432:24:call:maximum->minimum#0": (
        "accuracy", "quartic: the factors' tangent band min(16 eps·(bh² + |be|), pair_tol²) "
        "instead of max: the caller's pair_tol (the torus's 2√ε) no longer widens the band, "
        "so some pairs within a few ulps of a double root come back complex: a tangency "
        "band. Measured on torus rays through the tangencies (3 scales, float64 and "
        "float32, 16 lines each, offsets k·u·(R + r), k = ±1..±2^23): lines in the plane of "
        "the tube's top at 0–0.95R from the axis change answer only for k = −4..64 "
        "(float64: only near misses k = 2..64 above the tube, which the reference counts "
        "as hits and the mutant, rightly, not; float32: k = −4..8), mid-plane lines at "
        "the outer equator only for k = −2..4; every change is inside the 4096u·P band "
        "where shadow_segments and the spawn checks leave a tangency free"),
    "roots.py:418:21-418:38:compare:Lt->LtE#0": (
        "accuracy", "quartic: another pairing is also taken when its backward error ties "
        "the first's exactly (a tie of zero width); measured " + _FAMILIES + ", no row changes"),
    "shapes/cone.py:38:16-38:17:constant:2->1#0": (
        "equivalent", "Cone.max_roots 2 → 1: declared metadata no code reads (as disk's and "
        "box's); roots() still returns two rows"),
    "sampling.py:72:59-72:62:constant:1.0->2.0#0": (
        "accuracy", "Fibonacci points: frac(i/φ) taken mod 2 before the shift's mod 1: the "
        "two differ by an integer, exactly, so only the rounding of (y + 1) + shift against "
        "y + shift differs; measured for n = 1..65,536 and 5 seeds: at most 2.2e-16 "
        "(circular), inside light_points_fibonacci's 64u(1 + n)"),
    "shapes/disk.py:43:17-43:59:compare:LtE->Lt#0": (
        "accuracy", "disk: |off|² < r² instead of <=: a hit exactly on the rim is dropped, "
        "a tie of zero width; 0 change on 60,000 random rays"),
    "shapes/torus.py:196:26-196:30:constant:64.0->65.0#0": (
        "equivalent", "_pieces_clear: the rounding allowance 65 eps·hi instead of 64: every "
        "piece's margin grows, so the certificate clears a subset of what it cleared and the "
        "roots decide the rest: a more cautious certificate (as 1667 of the earlier sample)"),
    "shapes/torus.py:221:26-221:30:constant:64.0->65.0#0": (
        "equivalent", "supports: max(1e-9, 65 eps)·R instead of max(1e-9, 64 eps)·R: in "
        "float64 both are 1e-9·R (64 and 65 eps are 1.4e-14), bit for bit; in float32 the "
        "slack grows by eps·R, so fewer points count as on the outer half and the quartic "
        "decides them: the shortcut only more cautious"),
    "roots.py:310:12-310:19:compare:Lt->LtE#0": (
        "accuracy", "_ferrari: the second way to (g, h) is also taken when its backward "
        "error ties the first's exactly, a tie of zero width; measured " + _FAMILIES
        + ", 44 rows change, by at most 1.3e-5 relative"),
    "roots.py:213:14-213:17:constant:3.0->4.0#0": (
        "accuracy", "_resolvent_newton: the derivative (4φ + 2r2)φ + r1 instead of "
        "(3φ + 2r2)φ + r1, so the polish takes wrong-sized steps, each kept only if it "
        "lowers |R(φ)|: only the resolvent root's accuracy changes, and the backward-error "
        "test sends a poorer factorisation to the other pairings or the eigenvalues; "
        "measured " + _FAMILIES + ", 1,075 rows change, by at most 1.4e-4 relative (a "
        "triple cluster, radius ~(32u)^(1/3))"),
    # roots.py:282:13 (_near_root's scale with −|b|x²) was accuracy-only until the seventh
    # stop of 2026-12-24 and is live now: on the wider families of mutation_sizes.py judge
    # it drops a real double root (spread-extreme row 1996, −1.9085e-3 twice beside
    # −1.26e4) that the reference reports: 1 row of 2,000; no check holds that family
    "roots.py:145:33-145:77:binop:Add->Sub#0": (
        "accuracy", "_factor_error: the first residual's denominator |al1| + |al2| + |a| − "
        "tiny instead of + tiny (tiny = the smallest normal, 2.2e-308 in float64): the "
        "residual changes by a factor 1 ± tiny/sum, below 2e-8 for any sum above 1e-300, "
        "and a sum of 0 gives −0 for 0 (the same comparisons); only sums below the "
        "smallest normal (coefficients scaled to |x| ≤ 1 with a and both α under 2.2e-308) "
        "change sign. Fails none of the 624 corpus rows nor the 24 named quartics"),
    "roots.py:145:8-145:29:dropcall:abs(x)->x#0": (
        "accuracy", "_factor_error: the first residual al1 + al2 − a signed instead of its "
        "magnitude, so a factorisation whose α sum falls short of a looks better than it is "
        "and may be kept over another; the residual is at rounding size on converged rows "
        "(α1 + α2 = a up to ulps by construction); measured on the near-triple, corpus-kind, "
        "triple/4-cluster and spread families (3,200 quartics) and the 624 corpus rows: it "
        "fails none, 202 rows change, by at most 1.7e-6 relative"),
    "roots.py:200:69-200:72:constant:0.0->1.0#0": (
        "equivalent", "cubic resolvent: the inner placeholder where(big != 1, big, 1): it "
        "differs from where(big != 0, big, 1) only where big is 0 (the divisor 0 instead of "
        "1, but the outer where(big != 0, …, 0) discards that quotient) or 1 (1 either way)"),
    "shapes/torus.py:181:64-181:68:constant:64.0->65.0#0": (
        "equivalent", "clears: the hole-side end test's rounding allowance 65 eps·|rise| "
        "instead of 64: the margin grows, so the certificate clears a subset of what it "
        "cleared and the pieces or roots decide the rest (a more cautious certificate)"),
    "roots.py:282:12-282:64:binop:Add->Sub#0": (
        "accuracy", "_near_root: the backward-error scale Σ|a_k||x|^k with −|c||x| "
        "(smaller, possibly negative), so fewer complex pairs count as a double root; "
        "measured on the near-triple, corpus-kind, triple/4-cluster and spread families "
        "(3,200 quartics): one row (a 4-cluster) reports its cluster fewer times, within "
        "the 1..m reports the rule accepts, no value changes"),
    "shapes/cylinder.py:138:48-138:51:constant:1.0->2.0#0": (
        "equivalent", "normal: the placeholder of rho = 0 (1 → 2) divides q_p, the zero "
        "vector exactly there: 0/1 = 0/2 = 0, every other row takes rho"),
    "shapes/cylinder.py:62:16-62:17:constant:2->1#0": (
        "equivalent", "Cylinder.max_roots 2 → 1: declared metadata no code reads (as disk's "
        "and box's); roots() still returns two rows"),
    "shapes/torus.py:133:12-133:44:binop:Add->Sub#0": (
        "accuracy", "occludes: the rounding margin 64 eps (|oc| − t_max) instead of "
        "(|oc| + t_max): the 'certainly inside, certainly outside' margins shrink by "
        "128 eps·t_max, a tangency band of 2.8e-14·t_max in float64, inside the 4096u·P "
        "band where shadow_segments leaves the answer free (as 1738 of the earlier sample)"),
    "roots.py:396:48-396:58:dropcall:abs(x)->x#0": (
        "accuracy", "quartic: the power-of-two scale from cbrt(c) instead of cbrt(|c|): "
        "negative for c < 0, so that term drops out of the max and a row may be scaled by "
        "a smaller power of two (the scale only guards over- and underflow); measured on "
        "the near-triple, corpus-kind, triple/4-cluster and spread families (3,200 "
        "quartics): no row changes"),
    "shapes/cylinder.py:111:60-111:67:unary:USub->drop#0": (
        "equivalent", "capped cylinder: a non-finite far wall root of a non-axial ray is "
        "replaced by +inf instead of −inf. Off the axial rows A is far from 0, so the "
        "wall's roots are both finite or both +inf (Δ < 0); then w0 = +inf, t0 = +inf, and "
        "a 'hit' (only where the slab is unbounded, dz = 0 inside it) returns t0 + t_c = "
        "+inf for both roots: no root either way"),
    # roots.py:202:28 (cos3 = 1 where 0 < m ≤ 1) was accuracy-only until the seventh stop
    # of 2026-12-24 and is live now: on mutation_sizes.py judge's wider families it fails
    # the corpus rule on 4 of the 50 changed rows judged (spread-extreme 1, double+huge 3;
    # the reference passes them); no check holds those families (as 319 above)
    # the fresh sample --max 120 --seed 29 (2026-12-24, sixth stop): argued or measured
    'roots.py:197:37-197:40:constant:0.0->1.0#0': (
        'equivalent',
        'cubic resolvent: the placeholder of sqrt where disc <= 0 (0 → 1) feeds only '
        'u_one, which np.where(one, u_one, u_three) discards on exactly those rows'),
    'roots.py:279:37-279:40:constant:0.0->1.0#0': (
        'equivalent',
        '_near_root: the placeholder of a non-finite candidate (0 → 1) is evaluated but'
        ' the result is and-ed with isfinite(x): False on those rows either way'),
    'roots.py:306:81-306:84:constant:1.0->2.0#0': (
        'equivalent',
        'Ferrari: the divisor placeholder where be1 == 0 (1 → 2) is never selected: the'
        ' outer where keeps be2 on exactly those rows (as 316)'),
    'roots.py:433:25-433:35:compare:Lt->LtE#0': (
        'equivalent',
        'quartic tangent band: disc <= 0 instead of < 0 also maps disc == 0 to 0.0 '
        '(only −0.0 → +0.0, whose square root gives the same roots −b ± 0)'),
    'vec.py:36:17-36:18:constant:1->2#0': (
        'equivalent',
        'set_cols: ndim == 2 instead of 1 picks the row loop for 2-D arrays and the '
        'fancy assignment for 1-D ones: both write v into the columns idx, the same '
        'elements and values'),
    'shapes/box.py:74:25-74:35:compare:Gt->GtE#0': (
        'equivalent',
        'box refine: side > 0 vs >= 0, but _face returns side = ±1.0, never 0'),
    'shapes/cone.py:126:40-126:43:constant:1.0->2.0#0': (
        'equivalent',
        'cone refine: the rho = 0 placeholder (1 → 2) only scales q_p, the zero vector '
        'there: rho_new/1·0 = rho_new/2·0 = 0 (as cylinder.py:144)'),
    'shapes/half_cylinder.py:57:16-57:17:constant:2->1#0': (
        'equivalent',
        'half_cylinder max_roots 2 → 1: the attribute is documentation, read by no code'
        " (grep: only base.py's docstring and default)"),
    'shapes/torus.py:39:10-39:11:constant:4->5#0': (
        'equivalent',
        "torus _PIECES 4 → 5: the pieces certificate stays sound (each piece's (ρ, z) "
        'box bounds it for any count), it only certifies other segments clear; the rest'
        ' go to the roots: the same answers (as 1772)'),
    'shapes/torus.py:165:15-165:43:binop:Mult->Div#0': (
        'equivalent',
        'clears: sure = r/max(1e-6, 1e4ε) (= 1e6 r) instead of r·…: every margin '
        'astronomical, nothing is certified clear, the roots decide (as 1772)'),
    'shapes/torus.py:183:40-183:46:unary:Invert->drop#0': (
        'equivalent',
        'clears: the pieces test runs on the rows already clear instead of the others: '
        'only fewer segments are certified clear, the roots decide the rest (a more '
        'cautious certificate, as 1772)'),
    'roots.py:64:17-64:23:binop:Sub->Add#0': (
        'accuracy',
        "_two_product's split a_hi = ca − (ca + a): the quadratic's discriminant loses "
        'its compensated low part. On 20,000 quadratics (half within 1e-16..1e-8 of a '
        'double root; benchmarks/mutation_sizes.py roots) 111 change their real-root '
        'count, and on another draw all 123 such rows lie within 5.3u·b² of the '
        'double root (exact rational discriminant): inside the 8-ulp box, where the '
        "count is free; roots change ≤ 1.9e-8 relative (the near-double's √ε "
        "conditioning); quartics: no count change, ≤ 1.0e-5 relative on the corpus's "
        'clusters, 2.8e-15 on torus rays'),
    'roots.py:145:47-145:58:dropcall:abs(x)->x#0': (
        'accuracy',
        '_factor_error: |al2| → al2 in the denominator: on 60,624 quartics (the 624 '
        'corpus rows, 20,000 torus-ray quartics at scales 1e-3..1e3, 20,000 products of'
        ' clustered real roots; benchmarks/mutation_sizes.py roots) no real-root count '
        'changes; 17 clustered rows change by ≤ 1.1e-8 relative'),
    'roots.py:215:43-215:71:where:where(c, a, b)->where(c, b, a)#0': (
        'accuracy',
        'resolvent Newton: the divisor placeholder swapped (f/1 where df != 0): the '
        'polish step is wrong, kept only if it lowers |R|, then verified: on 60,624 '
        'quartics (the 624 corpus rows, 20,000 torus-ray quartics at scales 1e-3..1e3, '
        '20,000 products of clustered real roots; benchmarks/mutation_sizes.py roots) no '
        "real-root count changes; ≤ 1.9e-5 relative on the corpus's clusters, 1.5e-15 "
        'on torus rays'),
    'roots.py:215:73-215:76:constant:0.0->1.0#0': (
        'accuracy',
        'resolvent Newton: a step of 1 instead of 0 where df == 0 exactly, kept only if'
        ' it lowers |R|: a zero-width set; on 60,624 quartics (the 624 corpus rows, '
        '20,000 torus-ray quartics at scales 1e-3..1e3, 20,000 products of clustered '
        'real roots; benchmarks/mutation_sizes.py roots) no real-root count changes, no '
        'row changes'),
    'roots.py:282:11-282:82:binop:Add->Sub#0': (
        'accuracy',
        '_near_root: Σ|a_k||x|^k − |d| instead of + |d| in the acceptance threshold: at'
        ' a double root x beside roots y, z, |c x| ≥ 2|d| − |x|³|y+z|, so the 8-eps '
        'tolerance at most halves; on 60,624 quartics (the 624 corpus rows, 20,000 '
        'torus-ray quartics at scales 1e-3..1e3, 20,000 products of clustered real '
        'roots; benchmarks/mutation_sizes.py roots) no real-root count changes, no row '
        'changes'),
    'roots.py:290:20-290:36:binop:Sub->Add#0': (
        'accuracy',
        'Ferrari d2 with + b: a wrong factorisation, rejected by the backward error '
        'test (other pairings, eigenvalues): on 60,624 quartics (the 624 corpus rows, '
        '20,000 torus-ray quartics at scales 1e-3..1e3, 20,000 products of clustered '
        'real roots; benchmarks/mutation_sizes.py roots) no real-root count changes; ≤ '
        "1.4e-4 relative on the corpus's clusters (judged passing), 2.4e-15 on torus "
        'rays'),
    'roots.py:292:20-292:36:binop:Mult->Div#0': (
        'accuracy',
        'Ferrari d0 = φ/φ/4 − d: a wrong factorisation, rejected and repaired: on '
        '60,624 quartics (the 624 corpus rows, 20,000 torus-ray quartics at scales '
        '1e-3..1e3, 20,000 products of clustered real roots; '
        'benchmarks/mutation_sizes.py roots) no real-root count changes; ≤ 8.7e-5 relative'
        " on the corpus's clusters, 1.5e-15 on torus rays"),
    'roots.py:297:35-297:78:binop:Div->Mult#0': (
        'accuracy',
        'Ferrari g_b = d1·2h instead of d1/2h: a wrong factorisation, rejected and '
        'repaired: on 60,624 quartics (the 624 corpus rows, 20,000 torus-ray quartics '
        'at scales 1e-3..1e3, 20,000 products of clustered real roots; '
        'benchmarks/mutation_sizes.py roots) no real-root count changes; ≤ 8.7e-5 relative'
        ' on clusters, 1.5e-15 on torus rays'),
    'roots.py:303:31-303:42:dropcall:abs(x)->x#0': (
        'accuracy',
        'Ferrari: |be1| < be2 (abs dropped) picks which β is recomputed by Vieta: on '
        '60,624 quartics (the 624 corpus rows, 20,000 torus-ray quartics at scales '
        '1e-3..1e3, 20,000 products of clustered real roots; '
        'benchmarks/mutation_sizes.py roots) no real-root count changes; ≤ 1.9e-6 relative'
        ' on clusters, 1.7e-16 on torus rays'),
    'roots.py:433:40-433:52:compare:GtE->Gt#0': (
        'accuracy',
        'quartic tangent band: disc > −tol instead of >= −tol: only disc == −tol '
        'exactly (a zero-width tie) changes; on 60,624 quartics (the 624 corpus rows, '
        '20,000 torus-ray quartics at scales 1e-3..1e3, 20,000 products of clustered '
        'real roots; benchmarks/mutation_sizes.py roots) no real-root count changes, no '
        'row changes'),
    'shapes/cone.py:83:43-83:50:compare:LtE->Lt#0': (
        'accuracy',
        'cone roots: zt < h instead of <= h drops a hit exactly on the base rim (zt == '
        'h): a zero-width tie'),
    'shapes/cone.py:113:30-113:62:compare:Lt->LtE#0': (
        'accuracy',
        'cone _on_cap: <= instead of < where |z − h| equals the distance to the wall '
        "exactly (the rim): a zero-width tie between the cap's and the wall's normal"),
    'shapes/sphere.py:57:15-57:50:compare:Lt->LtE#0': (
        'accuracy',
        'sphere contains: <= instead of <: only a point exactly on the sphere (a zero-'
        "width tie: an eye or a touching solid's point on the surface) changes"),
    'shapes/torus.py:111:36-111:65:binop:Mult->Div#0': (
        'accuracy',
        "torus roots k with (R−r)/(R+r) for (R−r)(R+r): in the frame's units R + r = 1 "
        'up to rounding, so k changes by ≤ 1 ulp; on 21,000 random rays at scales '
        '1e-3..1e3 no root changes (benchmarks/mutation_sizes.py torus)'),
    'shapes/torus.py:116:13-116:24:binop:Mult->Div#0': (
        'accuracy',
        "torus roots a1 = 4e/k instead of 4ek: the frame's origin is the line's point "
        'nearest the centre, so e = p·d is a rounding residue; on 21,000 rays no hit '
        'changes, t by ≤ 4.8e-14 (R + r)'),
    'shapes/torus.py:164:29-164:61:binop:Add->Sub#0': (
        'accuracy',
        'clears: fuzz with −R instead of +R: the margin shrinks by 128ε·R against its '
        "1e-6·r certainty term: only segments within that of the certificate's 1e-6·r "
        "band change, all far inside the checks' free band of 4096u·P"),
    # the fresh sample --max 120 --seed 31 (2026-12-24, seventh stop): argued or measured
    # after the run (docs/function-checks.md §4); 302 and 1040 had verdicts already
    'roots.py:34:37-34:40:constant:0.0->1.0#0': (
        'equivalent',
        'quadratic_half_b: the sqrt placeholder where disc < 0 (0 → 1) gives sq = 1 on rows '
        'whose roots np.where(hit, …, inf) discards'),
    'roots.py:35:28-35:41:compare:GtE->Gt#0': (
        'accuracy',
        'quadratic_half_b: b_half > 0 instead of >= 0 takes q = +√Δ at b_half == 0 exactly: '
        'the roots {√Δ, c/√Δ} for {−√Δ, −c/√Δ}, the same pair ±√(−c) up to the rounding of '
        'c/√Δ (≤ 1 ulp); benchmarks/mutation_sizes.py roots: no row changes'),
    'roots.py:175:29-175:36:binop:Mult->Div#0': (
        'accuracy',
        '_newton_factor: a wrong Newton update (× for ÷) of the first factor, kept only where'
        ' it lowers the backward error and verified after: no real-root count changes, ≤ '
        "3.4e-7 relative on the corpus's clusters, 3.7e-16 on torus rays "
        '(benchmarks/mutation_sizes.py roots); benchmarks/mutation_sizes.py judge: no failure'
        ' of the corpus rule on the changed rows of six wider families (2,000 quartics each)'),
    'roots.py:217:16-217:50:binop:Add->Sub#0': (
        'accuracy',
        '_resolvent_newton: the polish judged on a wrong f(new) (− for +), kept only if it '
        "lowers |R|, then verified by the backward error: ≤ 1.9e-5 relative on the corpus's "
        'clusters, 1.5e-15 on torus rays, no count changes (benchmarks/mutation_sizes.py '
        'roots); benchmarks/mutation_sizes.py judge: no failure of the corpus rule on the '
        'changed rows of six wider families (2,000 quartics each)'),
    'roots.py:217:16-217:45:binop:Mult->Div#0': (
        'accuracy',
        '_resolvent_newton: the polish judged on a wrong f(new) (÷ for ×), as 354: ≤ 1.9e-5 '
        "relative on the corpus's clusters, 1.5e-15 on torus rays, no count changes "
        '(benchmarks/mutation_sizes.py roots); benchmarks/mutation_sizes.py judge: no failure'
        ' of the corpus rule on the changed rows of six wider families (2,000 quartics each)'),
    'roots.py:282:55-282:64:dropcall:abs(x)->x#0': (
        'accuracy',
        '_near_root: the backward-error scale with c instead of |c| (smaller where c·x < 0), '
        'so fewer near-axis complex pairs count as a double root: 3 corpus rows and 1 of '
        '20,000 clustered quartics change their real-root count (benchmarks/mutation_sizes.py'
        ' roots), each within the 0..m reports the rule allows a cluster with no exactly real'
        ' member (the check passes); benchmarks/mutation_sizes.py judge: no failure of the '
        'corpus rule on the changed rows of six wider families (2,000 quartics each)'),
    'roots.py:292:20-292:40:binop:Sub->Add#0': (
        'accuracy',
        'Ferrari: d0 = φ²/4 + d instead of − d: a wrong factorisation, rejected by the '
        'backward error and repaired (other pairings, eigenvalues): ≤ 8.7e-5 relative on the '
        "corpus's clusters, 1.5e-15 on torus rays, no count changes "
        '(benchmarks/mutation_sizes.py roots); benchmarks/mutation_sizes.py judge: no failure'
        ' of the corpus rule on the changed rows of six wider families (2,000 quartics each)'),
    'roots.py:305:63-305:73:compare:NotEq->Eq#0': (
        'accuracy',
        'Ferrari: the be1 == 0 guard inverted (== for !=): β recomputed by Vieta from the '
        "other factor on the wrong rows, then verified: ≤ 1.4e-5 relative on the corpus's "
        'clusters, 1.1e-14 on torus rays, no count changes (benchmarks/mutation_sizes.py '
        'roots); benchmarks/mutation_sizes.py judge: no failure of the corpus rule on the '
        'changed rows of six wider families (2,000 quartics each)'),
    'roots.py:313:19-313:20:constant:2->1#0': (
        'accuracy',
        "Ferrari: the second pairing's factor with 1 for 2 (line 313), rejected by the "
        "backward error where it is wrong and repaired: ≤ 4.5e-7 relative on the corpus's "
        'clusters, 5.2e-16 on torus rays, no count changes (benchmarks/mutation_sizes.py '
        'roots); benchmarks/mutation_sizes.py judge: no failure of the corpus rule on the '
        'changed rows of six wider families (2,000 quartics each)'),
    'roots.py:317:17-317:30:compare:Lt->LtE#0': (
        'accuracy',
        'Ferrari: <= for < in the choice between two factorisations of equal backward error '
        "(a tie): ≤ 6.8e-9 relative on the corpus's clusters, 5.8e-16 on torus rays "
        '(benchmarks/mutation_sizes.py roots); benchmarks/mutation_sizes.py judge: no failure'
        ' of the corpus rule on the changed rows of six wider families (2,000 quartics each)'),
    'roots.py:426:64-426:69:unary:USub->drop#0': (
        'accuracy',
        "quartic: the caller's pair_tol scaled by 2^+expo instead of 2^−expo: only the torus "
        'passes one, whose frame (units of R + r) has expo ≈ 0..2, so its tangent band '
        'changes by a small power of two: a tangency band (as 628); no row of 20,000 torus-'
        'ray quartics changes (benchmarks/mutation_sizes.py roots)'),
    'shapes/cone.py:89:15-89:23:compare:Gt->GtE#0': (
        'accuracy',
        'capped cone: down = dz >= 0 instead of > 0 changes only rows with dz == 0 exactly, '
        'where A = |d⊥|² = 1 > 0, so the neg branch is empty and lin_lo/lin_hi need a root at'
        ' infinity (an overflowed quadratic): no finite row reads down; a zero-width tie'),
    'shapes/cone.py:91:52-91:55:constant:0.0->1.0#0': (
        'equivalent',
        'capped cone: the placeholder of mid where not pos (0 → 1) feeds only pos &= mid >= '
        '0, which is False on those rows either way'),
    'shapes/cone.py:112:17-112:65:binop:Div->Mult#0': (
        'accuracy',
        'cone _on_cap: the wall distance × hypot(1, k) instead of ÷: the cap-or-wall choice '
        'changes only where |z − h| lies between d_wall/(1+k²) and d_wall, i.e. for points '
        'within a few ulps of the rim (hit points are on a part to rounding, the other '
        'distance is finite): a rim band of rounding width'),
    'shapes/cylinder.py:22:9-22:15:constant:1e-150->1.0#0': (
        'equivalent',
        'cylinder _AXIAL 1e-150 → 1: the module constant is documentation, read by no code '
        '(_axial computes √tiny itself)'),
    'shapes/cylinder.py:36:35-36:38:constant:1.0->2.0#0': (
        'equivalent',
        'slab: the divisor placeholder where dz == 0 (1 → 2) only changes t_a, t_b on flat '
        'rows, which np.where(flat, …) replaces'),
    'shapes/cylinder.py:110:42-110:50:compare:LtE->Lt#0': (
        'accuracy',
        "capped cylinder: the axial ray's upper wall bound with c < 0 instead of <= 0: only c"
        ' == 0 exactly (an axial ray exactly on the wall, a tangency) changes: a zero-width '
        'tie'),
    'shapes/half_cylinder.py:127:52-127:67:compare:LtE->Lt#0': (
        'accuracy',
        'half-cylinder refine: |z| < h2 instead of <= for the flat-face projection: a point '
        "exactly on the flat face's edge with a cap is rebuilt from the midpoint frame "
        'instead of projected, moving by its rounding: a zero-width tie'),
    'shapes/plane.py:57:15-57:43:compare:Lt->LtE#0': (
        'accuracy',
        'plane contains: <= instead of <: only a point exactly on the plane changes (as '
        'sphere 1644): a zero-width tie'),
    'shapes/torus.py:86:12-86:33:binop:Div->Mult#0': (
        'accuracy',
        'torus POV-Ray export: u·|u| instead of u/|u|, where |u| = 1 up to an ulp '
        '(sdl.perpendicular returns a unit vector for a unit axis): the exported matrix '
        'changes by ≤ 1 ulp; the reference killer renders no POV-Ray scene, and the POV-Ray '
        'killer (--impl povray, r19) does not kill it'),
    **{f'shapes/{f}.py:{line}:35-{line}:39:constant:True->False#0': (
        'equivalent',
        f'{f.capitalize()}.povray: p.get("capped", False) for p.get("capped", True): the '
        "exporter's parameters are the scene loader's, {'shape': kind, **cls.read(table)}, "
        'and read evaluates every declared field with its default (flag(True)), so capped '
        'is always present and the default of get is never read: every scene exports to '
        'the same SDL (tests/benchmarks/test_mutation_exporters_r19.py; --impl povray '
        'survived, r19)')
       for f, line in (("cone", 56), ("cylinder", 80))},
    'shapes/torus.py:100:29-100:75:compare:LtE->Lt#0': (
        'accuracy',
        'torus cull: < instead of <= against the inflated bound (1 + 1e-6)(R + r): only a '
        'line exactly at that distance is culled, 1e-6 (R + r) outside the torus, where the '
        'quartic reports a miss too: a zero-width tie'),
    'shapes/torus.py:132:17-133:45:binop:Add->Sub#0': (
        'accuracy',
        'occludes: margin r·max(1e-6, 1e4ε) − 64ε·P instead of + 64ε·P: the certainty margin '
        'shrinks by 128ε·P = 256u·P, inside the 4096u·P band where shadow_segments leaves the'
        ' answer free (as 1775)'),
    'shapes/torus.py:180:35-180:53:compare:Lt->LtE#0': (
        'accuracy',
        'clears: norm(op) <= h0 − m0 instead of <: only a start exactly at the margin '
        "changes, still m0 inside the hole's side: a zero-width tie of a sound certificate"),
    'shapes/torus.py:199:23-199:24:constant:1->2#0': (
        'equivalent',
        '_pieces_clear: range(2, …) instead of range(1, …): the first two quarters are '
        "bounded as one piece; each piece's (ρ, z) box bounds it for any split (ρ along a "
        'line is convex: its max at an end, its min at the clipped nearest point), so the '
        'certificate stays sound and only clears fewer segments, the roots decide the rest '
        '(as 1651)'),
    # optics.py (twelfth stop): placeholders under total internal reflection
    "optics.py:49:34-49:37:constant:0.0->1.0#0": (
        "equivalent",
        "refract: the sqrt placeholder where tir (0 → 1) gives cos_t = 1 on TIR rows only, "
        "whose t np.where(tir, reflect(d, n), t) replaces (np.any(tir) holds whenever such a "
        "row exists); the other rows take k, sqrt(1) raises nothing, and 1.0 is as weak a "
        "scalar as 0.0 (float32 stays float32) (tests/benchmarks/test_mutation_optics_r17.py)"),
    "optics.py:63:33-63:36:constant:0.0->1.0#0": (
        "equivalent",
        "cos_transmitted: cos θt = 1 instead of 0 under TIR. Its one caller, fresnel, "
        "replaces every TIR row by R = 1 (np.where(tir, 1.0, r)) and then the η = 1 rows by "
        "0; the divisions on those rows raise nothing (errstate ignores them) and no other "
        "code or adapter calls it (tests/benchmarks/test_mutation_optics_r17.py)"),
    # vec.py (twelfth stop): placeholders and flags whose values no caller sees
    "vec.py:39:22-39:23:constant:1->2#0": (
        "equivalent",
        "set_cols' row view a.reshape(-2, N) for reshape(-1, N): numpy (2.4.6, the project's)"
        " takes any negative size as the one unknown dimension, without a warning: the same "
        "view (tests/benchmarks/test_mutation_vec_r17.py)"),
    "vec.py:40:80-40:81:constant:1->2#0": (
        "equivalent",
        "set_cols' values broadcast_to(…).reshape(rows, -2) for reshape(rows, -1): as 782, "
        "numpy takes any negative size as the unknown dimension: the same array "
        "(tests/benchmarks/test_mutation_vec_r17.py)"),
    "vec.py:48:30-48:31:constant:3->4#0": (
        "equivalent",
        "rgb: a.shape[0] == 4 for == 3: every caller (world.transmittance, World's crossed "
        "filters, shadows' ray sums and _scatter) passes a one-row batch, for which both "
        "tests are false and the rows are repeated alike "
        "(tests/benchmarks/test_mutation_vec_r17.py)"),
    "vec.py:77:38-77:41:constant:1.0->2.0#0": (
        "equivalent",
        "_scaled_norm: the divisor placeholder of zero columns (scale = 0; 1 → 2): a zero "
        "column's s is ±0 either way (−0/2 = −0), its length 0·√0 = 0; a NaN column has scale"
        " NaN and takes the placeholder in both, NaN either way "
        "(tests/benchmarks/test_mutation_vec_r17.py)"),
    "vec.py:91:18-91:22:constant:True->False#0": (
        "equivalent",
        "_length's safe flag False for True: unit_and_length then divides by _divide, whose a"
        " / where(length > 0, length, 1) is a / length on a safe batch (every length finite "
        "and > 0) and whose huge branch needs an infinite length: the same quotients; norm "
        "reads only the lengths (tests/benchmarks/test_mutation_vec_r17.py)"),
    "vec.py:135:63-135:66:constant:1.0->2.0#0": (
        "equivalent",
        "_divide: the placeholder of non-huge columns in the rescale (1 → 2): those columns "
        "of scaled, and their norms, are discarded by np.where(huge, …, out); a huge column's"
        " norm is its direct length either way (each column's length is decided alone). Only "
        "overflow warnings of discarded columns can differ, never a value "
        "(tests/benchmarks/test_mutation_vec_r17.py)"),
    "sampling.py:88:11-88:23:compare:LtE->Lt#0": (
        "equivalent",
        "povray_grid_weights: hi - lo < 1 for <= 1 splits a two-point region into two "
        "one-point regions, which add share/4 twice to each end instead of share/2 once; "
        "every share is a power of two and every weight a sum of at most log2(n) of them, "
        "so both sums are exact, the same bits for every grid size "
        "(tests/benchmarks/test_mutation_sampling_r17.py: n = 1 … 512 and up to 65,536)"),
    # Disk/Rectangle.separated (twelfth stop): certificates that cull a subset of the hits
    "shapes/disk.py:54:15-54:68:binop:BitOr->BitAnd#0": (
        "equivalent",
        "Disk.separated: the two sides joined by & instead of |: side > 0 and side < 0 at once "
        "never hold, so no hit is culled; "
        + _FEWER_CULLS),
    "shapes/disk.py:54:24-54:25:constant:0->1#0": (
        "equivalent",
        "Disk.separated: side > 1 for side > 0: plane_side is an int8 of -1, 0, +1, so the "
        "light-above side never culls (the light-below side as before): a subset; "
        + _FEWER_CULLS),
    "shapes/disk.py:54:30-54:38:compare:GtE->Gt#0": (
        "equivalent",
        "Disk.separated: h > 0 for h >= 0: an origin exactly in the plane is no longer culled: "
        "a subset; "
        + _FEWER_CULLS),
    "shapes/disk.py:54:35-54:38:constant:0.0->1.0#0": (
        "equivalent",
        "Disk.separated: h >= 1 for h >= 0: only origins a unit or more on the light's side are"
        " culled: a subset; "
        + _FEWER_CULLS),
    "shapes/disk.py:54:58-54:66:compare:LtE->Lt#0": (
        "equivalent",
        "Disk.separated: h < 0 for h <= 0: an origin exactly in the plane is no longer culled: "
        "a subset; "
        + _FEWER_CULLS),
    "shapes/rectangle.py:63:15-63:72:binop:BitOr->BitAnd#0": (
        "equivalent",
        "Rectangle.separated: the two sides joined by & instead of |: side > 0 and side < 0 at "
        "once never hold, so no hit is culled; "
        + _FEWER_CULLS),
    "shapes/rectangle.py:63:24-63:25:constant:0->1#0": (
        "equivalent",
        "Rectangle.separated: side > 1 for side > 0: plane_side is an int8 of -1, 0, +1, so "
        "that side never culls: a subset; "
        + _FEWER_CULLS),
    "shapes/rectangle.py:63:30-63:40:compare:LtE->Lt#0": (
        "equivalent",
        "Rectangle.separated: num < 0 for num <= 0: an origin exactly in the plane is no longer"
        " culled: a subset; "
        + _FEWER_CULLS),
    "shapes/rectangle.py:63:60-63:70:compare:GtE->Gt#0": (
        "equivalent",
        "Rectangle.separated: num > 0 for num >= 0: an origin exactly in the plane is no longer"
        " culled: a subset; "
        + _FEWER_CULLS),
    "shapes/rectangle.py:63:67-63:70:constant:0.0->1.0#0": (
        "equivalent",
        "Rectangle.separated: num >= 1 for num >= 0: only numerators of a unit or more are "
        "culled: a subset; "
        + _FEWER_CULLS),
    # Disk/Rectangle/Plane class flags (thirteenth stop): own points culled for fewer rays
    "shapes/disk.py:22:13-22:17:constant:True->False#0": (
        "equivalent", "Disk.convex False: " + _NOT_CONVEX),
    "shapes/disk.py:23:11-23:15:constant:True->False#0": (
        "equivalent", "Disk.flat False: " + _NOT_FLAT),
    "shapes/rectangle.py:21:13-21:17:constant:True->False#0": (
        "equivalent", "Rectangle.convex False: " + _NOT_CONVEX),
    "shapes/rectangle.py:22:11-22:15:constant:True->False#0": (
        "equivalent", "Rectangle.flat False: " + _NOT_FLAT),
    "shapes/plane.py:18:13-18:17:constant:True->False#0": (
        "equivalent", "Plane.convex False: " + _NOT_CONVEX),
    "shapes/plane.py:19:11-19:15:constant:True->False#0": (
        "equivalent", "Plane.flat False (Plane is closed, so World._crossed_once now admits "
        "it, but an unbounded shape has no bound and is skipped there): " + _NOT_FLAT),
    "shapes/box.py:22:13-22:17:constant:True->False#0": (
        "equivalent", "Box.convex False: " + _SOLID_NOT_CONVEX),
    "shapes/sphere.py:28:13-28:17:constant:True->False#0": (
        "equivalent", "Sphere.convex False: " + _SOLID_NOT_CONVEX),
    "shapes/half_cylinder.py:59:13-59:17:constant:True->False#0": (
        "equivalent", "HalfCylinder.convex False: " + _SOLID_NOT_CONVEX),
    # torus24 (twelfth stop): the torus's shadow shortcuts (tests/benchmarks/
    # test_mutation_torus_r18.py; docs/function-checks.md §4, "Twelfth stop: the torus
    # certificates")
    "shapes/torus.py:131:14-131:42:where:where(c, a, b)->where(c, b, a)#0": (
        "equivalent", "occludes: end = where(finite, 0, t_max): a finite segment's *start* "
        "must be well outside the tube (core distance > r + margin) instead of its end, and "
        "an unbounded one gets margin ∞ (never certified). A segment from a point a margin "
        "outside the tube to a mid-plane point a margin inside it crosses the surface between "
        "them, in (0, t_max), at least 1e-6·r from both: blocked, as the quartic says; what it "
        "no longer certifies goes to the quartic. The same answers (as 1736); tested on aimed "
        "and random segments"),
    "shapes/torus.py:135:16-135:55:binop:Div->Mult#0": (
        "equivalent", "occludes: t = −z0·dz instead of the mid-plane crossing −z0/dz: the "
        "certificate still says blocked only when the segment's point at some t in (0, t_max) "
        "is a margin inside the tube and its end a margin outside, so the segment leaves the "
        "solid between them (as 1736, t = +z0/dz); the rest go to the quartic. The same "
        "answers; tested on aimed and random segments"),
    "shapes/torus.py:170:17-170:73:where:where(c, a, b)->where(c, b, a)#0": (
        "equivalent", "clears: lo = 0 for every sloped segment (the slab entry only for flat "
        "ones, where it is 0 anyway): the stretch [0, hi] ⊇ [lo, hi], so 'lo > hi' clears a "
        "subset, the hole's-side rule is unchanged (a start outside the slab has w0 = 0, m0 = "
        "∞) and the pieces bound a longer stretch (each piece's (ρ, z) box bounds it for any "
        "split): a more cautious certificate, the quartic decides the rest. The same answers; "
        "tested on aimed and random segments"),
    "shapes/torus.py:170:37-170:47:call:maximum->minimum#0": (
        "equivalent", "clears: lo = min(ta, tb, 0) ≤ 0 instead of max(min(ta, tb), 0): a start "
        "in the slab gets the backward exit, so the hole's-side rule (lo == 0) stops firing "
        "and the pieces bound [lo, hi] ⊇ [0, hi]; a segment moving away from the slab is no "
        "longer cleared at once but only if the pieces clear its backward stretch (it is "
        "clear anyway). Only clear segments are certified, fewer of them; the quartic decides "
        "the rest. The same answers; tested on aimed and random segments"),
    "shapes/torus.py:176:57-176:60:constant:0.0->1.0#0": (
        "equivalent", "clears: w0 = √max(r² − z0², 1): where r² − z0² < 1 the hole's-side "
        "test uses the line L(z) = R − 1 + z0(z − z0) for the tangent of h(z) = R − √(r² − "
        "z²): with a = r² − z0² < 1, (1 − z0δ)² − (r² − (z0 + δ)²) = 1 − a + δ²(z0² + 1) ≥ 0 and "
        "1 − z0δ > 0 across the slab, so L ≤ h there: the start and end tests still put the "
        "whole stretch a margin on the hole's side (the start's test is stricter, R − 1 < R − "
        "w0). Elsewhere w0 is exact. Only clear segments are certified; the quartic decides "
        "the rest. The same answers; tested on aimed (scale 100 near the slab's edge, R > 1 > "
        "r) and random segments"),
    "shapes/torus.py:132:57-133:45:binop:Mult->Div#0": (
        "accuracy", "occludes: rounding allowance 64ε/(|oc|max + t_max) instead of 64ε·(…): "
        "the certainty margin r·1e-6 stays, the allowance for the coordinates' rounding "
        "shrinks by at most 64ε·P = 128u·P, inside the 4096u·P band where shadow_segments "
        "leaves an answer free (as 1725); a far start (1e9R) whose mid-plane point is that "
        "near the tube is a near tangency there, free; triage-shadow: no answer changes"),
    "shapes/torus.py:133:19-133:29:dropcall:abs(x)->x#0": (
        "accuracy", "occludes: max(oc) for max|oc|: t_max ≥ |oc| − (R + r) for a segment "
        "reaching the mid-plane near the torus, so the margin stays ≥ 1e-6·r − 64ε(R + r); only "
        "the rounding allowance shrinks, by ≤ 128ε·|oc|max = 256u·P, inside the 4096u·P free "
        "band (as 1732); triage-shadow: no answer changes"),
    "shapes/torus.py:164:15-164:66:binop:Mult->Div#0": (
        "accuracy", "clears: fuzz = 64ε/(|oc|max + R + r) instead of 64ε·(…): the slab stays "
        "≥ r + 1e-6·r and every margin keeps its 1e-6·r; only the coordinates' rounding "
        "allowance shrinks, by ≤ 64ε·P = 128u·P, inside the 4096u·P free band (as 1761, "
        "1762); the far chords from 1e9R (which kill 1763, 1768) still pass; triage-shadow: "
        "no answer changes"),
    "shapes/torus.py:196:26-196:41:binop:Mult->Div#0": (
        "accuracy", "_pieces_clear: margin + 64ε/hi instead of + 64ε·hi: for hi < 1 it grows "
        "(cautious), for hi > 1 the stretch-length allowance shrinks by ≤ 64ε·hi = 128u·P, "
        "and fuzz (64ε of the start's coordinates) still covers the rounding of ρ at t ≤ hi: "
        "the far chords (1e9R) still pass; triage-shadow: no answer changes"),
    "shapes/torus.py:181:52-181:89:binop:Add->Sub#0": (
        "accuracy", "clears: the hole's-side end margin sure − 64ε|rise| instead of + : the "
        "margin shrinks by 128ε·|rise| ≤ 256u·P, against its 1e-6·r certainty term, inside "
        "the 4096u·P free band; the wall-end cases (g·r = 1e-7·r past the wall) still pass"),
    "shapes/torus.py:181:64-181:89:binop:Mult->Div#0": (
        "accuracy", "clears: 64ε/|rise| instead of 64ε·|rise| in the end margin: larger where "
        "|rise| < 1 (∞ at rise = 0: cautious), smaller by ≤ 64ε·|rise| = 128u·P where it is "
        "larger, inside the 4096u·P free band (as 1818)"),
    "shapes/torus.py:181:77-181:89:dropcall:abs(x)->x#0": (
        "accuracy", "clears: 64ε·rise for 64ε·|rise|: where rise < 0 the end margin shrinks "
        "by 128ε·|rise| ≤ 256u·P, inside the 4096u·P free band (as 1818)"),
    "shapes/torus.py:178:24-178:47:binop:Div->Mult#0": (
        "accuracy", "clears: m0's √ allowance 64ε·r²·w0 instead of 64ε·r²/w0: the allowance "
        "for the rounding of w0 = √(r² − z0²) (≈ ε·r·P/w0 from z0's rounding) falls to "
        "rounding size at a start near the slab's edge, where the start's test then errs only "
        "for starts within ~ε·P of the tube's top (a ρ error δ near the crest is δ·w0/r of "
        "depth); a margin of rounding size either way (as 1801, 64ε/w0); triage-shadow: one "
        "more segment of 18,000 certified, no answer changes; no wrong answer in 600,000 "
        "aimed hole segments"),
    "shapes/torus.py:178:24-178:38:binop:Mult->Div#0": (
        "accuracy", "clears: m0 = fuzz + 64ε/r·r/w0 = fuzz + 64ε/w0 instead of 64ε·r²/w0: "
        "the √ allowance scaled by 1/r² (smaller for r > 1), a margin of rounding size either "
        "way (as 1801); triage-shadow: two more of 18,000 certified, no answer changes; no "
        "wrong answer in 600,000 aimed hole segments"),
    "shapes/torus.py:221:16-221:91:binop:Add->Sub#0": (
        "accuracy", "supports: slack 1e-9·R − 64ε·|p|max instead of + : in float64 the flag "
        "moves only for points within 128ε·|p| of ρ = R(1 + 1e-9), still on the outer half "
        "(ρ > R) for |p| < 3e4·R, where it is right (tested on crest points of six tori); "
        "the renders of the torus scenes are unchanged; in float32 (64ε > 1e-9) the slack "
        "shrinks by 128u·|p|: rounding size"),
    "shapes/torus.py:221:53-221:91:binop:Mult->Div#0": (
        "accuracy", "supports: slack 1e-9·R + 64ε/|p|max instead of 64ε·|p|max: the "
        "coordinates' rounding allowance changes by ≤ 64ε·max(|p|, 1/|p|) against the 1e-9·R "
        "term: the flag moves only for points with ρ > R (tested on crest points of six "
        "tori), rounding size"),
    "shapes/torus.py:221:73-221:82:dropcall:abs(x)->x#0": (
        "accuracy", "supports: max(p) for max|p|: the slack shrinks by ≤ 128ε·|p|max (as "
        "1892): in float64 the flag moves only for points with ρ > R (tested on crest points "
        "of six tori), rounding size"),
    "shapes/torus.py:221:20-221:24:constant:1e-09->1.000000001#0": (
        "equivalent", "supports: slack 1.000000001·R: ρ ≥ 2R is never met on a torus (ρ ≤ R + "
        "r < 2R), so no point is flagged and every own point's shadow ray goes to the "
        "certificates and the quartic, which find no crossing for a ray leaving the outer "
        "half (its tangent plane supports the solid): the same visibility (as 1896); the "
        "torus scenes render bit for bit in both precisions"),
    "shapes/torus.py:221:26-221:36:binop:Mult->Div#0": (
        "equivalent", "supports: max(1e-9, 64/ε)·R: a slack of 2.9e17·R, no point flagged: "
        "the quartic decides every own point (as 1894, 1896); the torus scenes render bit for "
        "bit in both precisions"),
    "shapes/torus.py:221:53-221:63:binop:Mult->Div#0": (
        "equivalent", "supports: 64/ε·|p|max: a slack of 2.9e17·|p|: no point is flagged but "
        "where p = 0 exactly (the origin on the surface), whose slack is then the original's "
        "1e-9·R + 0: the quartic decides every other own point (as 1894); the torus scenes "
        "render bit for bit in both precisions"),
    "shapes/torus.py:221:53-221:57:constant:64.0->65.0#0": (
        "equivalent", "supports: 65ε·|p|max instead of 64ε: the slack grows by ε·|p|, fewer "
        "points are flagged and the quartic decides them (as 1896); the torus scenes render "
        "bit for bit in both precisions"),
    "shapes/torus.py:222:15-222:40:compare:GtE->Gt#0": (
        "equivalent", "supports: ρ > R + slack for ≥: only ρ exactly R + slack loses the "
        "flag, which the quartic then decides (as 1896); the torus scenes render bit for bit "
        "in both precisions"),
    # vecs24 (twelfth stop)
    "vec.py:133:17-133:23:call:all->any#0": (
        "equivalent", "_divide's rescale test any(isfinite(a)) for all: a length is inf only "
        "where _scaled_norm overflowed with a finite scale (and subnormal only where every "
        "component is finite and tiny) (an inf or NaN component makes "
        "it NaN), so those columns' components are all finite and any = all there "
        "(tests/benchmarks/test_mutation_vec_r18.py)"),
    "vec.py:36:7-36:46:boolop:Or->And#0": (
        "equivalent", _SET_COLS_LAYOUT + "; 'and' sends a 1-D array down the row loop (a "
        "(1, N) view, the same writes)"),
    "vec.py:36:7-36:18:compare:Eq->NotEq#0": (
        "equivalent", _SET_COLS_LAYOUT + "; 'ndim != 1' sends 2-D arrays to the fancy "
        "assignment and 1-D ones down the row loop (a (1, N) view): the same writes"),
    "vec.py:36:22-36:46:unary:Not->drop#0": (
        "equivalent", _SET_COLS_LAYOUT + "; every caller's array then takes the fancy "
        "assignment: the same writes"),
    "vec.py:39:33-39:35:unary:USub->drop#0": (
        "equivalent", _SET_COLS_LAYOUT + "; reshape(-1, shape[1]) is reshape(-1, shape[-1]) "
        "for the 2-D arrays that reach the row loop"),
    "vec.py:90:19-90:42:compare:Gt->GtE#0": ("accuracy", _SAFE_TIE % "min == safe_lo"),
    "vec.py:90:47-90:70:compare:Lt->LtE#0": ("accuracy", _SAFE_TIE % "max == safe_hi"),
    "vec.py:92:13-92:30:compare:Gt->GtE#0": ("accuracy", _SAFE_TIE % "s2 == safe_lo"),
    "vec.py:92:35-92:52:compare:Lt->LtE#0": ("accuracy", _SAFE_TIE % "s2 == safe_hi"),
    "sampling.py:72:46-72:57:binop:Div->Mult#0": (
        "accuracy", "Fibonacci lattice y = frac(i·φ) for frac(i/φ), equal in exact arithmetic "
        "(i·φ = i + i/φ); measured for n = 1..2048 and up to 65,536: every point moves by at "
        "most 0.038 of light_points_fibonacci's step tolerance 64u(1 + n) "
        "(tests/benchmarks/test_mutation_sampling_r18.py)"),
    # lead (twelfth stop): the subnormal-length rescale of _divide
    "vec.py:132:46-132:93:compare:Lt->LtE#0": (
        "accuracy", "_divide: length <= smallest_normal for <: only a column whose computed "
        "length is exactly the smallest normal takes the rescale (v/max|v|)/|v/max|v|| "
        "instead of v/|v|; both are within a few u of the unit, and the two differ by at most "
        "2u on such columns (tests/benchmarks/test_mutation_vec_r18.py)"),
    # roots24 (twelfth stop)
    'roots.py:173:16-173:19:constant:0.0->1.0#0': (
        'accuracy',
        '_newton_factor: ok = det != 1 instead of != 0: at det == 0 the mutant divides by 0, '
        "every update is inf or NaN, and the step's backward error (NaN) is never below the "
        'kept one, so the factors stay as the original leaves them (z = 0); at det == 1.0 '
        'exactly one Newton update is skipped, a tie of zero width (the step is kept only '
        'where it lowers the backward error, which then sends an unconverged row to the other '
        "pairings or the eigenvalues); measured on the r18 hunt's 171,301 quartics "
        '(docs/function-checks.md §4, twelfth stop: roots), no row changes'),
    'roots.py:200:32-200:35:constant:0.0->1.0#0': (
        'accuracy',
        'cubic resolvent: u = 0 where big == 1 (and big − P/(3·1) where big == 0): under Δ > '
        '0, √Δ > 0 so big is never 0; at big == +1.0 exactly (Q < 0, ∛(|Q|/2 + √Δ) rounding to '
        '1) the closed-form root is lost and the two Newton steps, the backward error and the '
        'other pairings repair it. Measured on 300 quartics constructed at that tie (bisection '
        "on d, then ulp steps): 74 change, by at most 4.6e-16 of the row's largest root, all "
        '74 pass the corpus rule (worst 0.047 × the backward bound); measured on the r18 '
        "hunt's 171,301 quartics (docs/function-checks.md §4, twelfth stop: roots), none else"),
    'roots.py:215:34-215:37:constant:0.0->1.0#0': (
        'accuracy',
        '_resolvent_newton: step f/1 where df == 0 and 0 where df == 1.0: ties of zero width '
        'at an exact value of the derivative; the step is kept only if it lowers |R(φ)|, and '
        "the backward error verifies the factorisation after; measured on the r18 hunt's "
        '171,301 quartics (docs/function-checks.md §4, twelfth stop: roots), no row changes'),
    'roots.py:231:32-231:39:binop:Div->Mult#0': (
        'accuracy',
        '_other_resolvent_roots: the three-real test with (3p)³ for (p/3)³: with p < 0 the '
        'test holds on a superset (p ≥ 0 gives m = 0, three false either way), so on rows '
        'whose discriminant is positive but small the Viète values (cos3 clipped to ±1: the '
        "near-double root's value) replace the deflated quadratic's; a candidate is kept only "
        "where its backward error is lower. measured on the r18 hunt's 171,301 quartics "
        '(docs/function-checks.md §4, twelfth stop: roots): 497 rows change (496 of two double '
        "roots within 1e-8..1 of each other), by at most 9.9e-6 of the row's largest root, no "
        'count change, all 497 pass the corpus rule (worst 0.19 × the bound)'),
    'roots.py:231:57-231:64:compare:Gt->GtE#0': (
        'accuracy',
        '_other_resolvent_roots: m >= 0 (always) for m > 0: differs only where m = 0 and Q²/4 '
        '+ (P/3)³ <= 0, i.e. P = Q = 0 exactly (a triple resolvent root: a triple or quadruple '
        "root of the quartic), where the mutant's candidates are NaN (0/0) and the original's "
        "are the deflated quadratic's roots, the same triple root up to rounding: the other "
        "pairings are the first one, tried again; measured on the r18 hunt's 171,301 quartics "
        '(docs/function-checks.md §4, twelfth stop: roots) (with every integer-root quartic of '
        '{0, ±0.5, ±1..4}, triples included), no row changes'),
    'roots.py:265:32-265:56:compare:LtE->Lt#0': (
        'accuracy',
        "_companion_roots: |imag| < pair instead of <=: with pair = 0 (solve_quartic's "
        'default) |imag| <= 0 is imag == 0, already the first test, so the same bits; with the '
        "torus's pair_tol only an eigenvalue exactly at the tolerance changes, a tie of zero "
        "width; measured on the r18 hunt's 171,301 quartics (docs/function-checks.md §4, "
        'twelfth stop: roots) and 21,000 torus rays (mutation_sizes.py triage), no row changes'),
    'roots.py:283:29-283:82:compare:LtE->Lt#0': (
        'accuracy',
        '_near_root: |p| < η·S instead of <=: a tie of zero width, except x = 0 with d = 0 (S '
        '= 0): a pair over the exact root 0 is then never taken as a double root; the Taylor '
        'test of _pairs_as_double asks c_j = 0 there (η·S_0 = 0), i.e. an exact multiple root '
        '0, which the factor with β = 0 already reports, so the mutant reports it fewer times, '
        "within the 1..m the rule accepts; measured on the r18 hunt's 171,301 quartics "
        '(docs/function-checks.md §4, twelfth stop: roots), no row changes'),
    'roots.py:295:23-295:32:compare:Gt->GtE#0': (
        'accuracy',
        '_ferrari: h = d1/2 instead of √d0 where g = √d2 = 0 (d2 clamped): the first candidate '
        "(0, d1/2) is wrong, the second (d1/(2h), ±√d0) is the original's first up to rounding "
        '(exactly it where d1 = 0), and the smaller backward error is kept. measured on the '
        "r18 hunt's 171,301 quartics (docs/function-checks.md §4, twelfth stop: roots): 144 "
        'rows change (equal α in both factors, two close double roots), by at most 1.1e-4 of '
        "the row's largest root (two doubles: a 4-cluster's radius), no count change, all 144 "
        'pass the corpus rule (worst 0.27 × the bound)'),
    'roots.py:297:30-297:33:constant:0.0->1.0#0': (
        'accuracy',
        '_ferrari: g = d1/2 where h = 0 (d0 clamped) and g = √d2 where h == 1.0: at h = 0 the '
        "first candidate (√d2, d1/(2√d2)) is the original's second up to rounding; at h == 1 "
        'exactly g loses its sign and the first candidate decides; the smaller backward error '
        "is kept. measured on the r18 hunt's 171,301 quartics (docs/function-checks.md §4, "
        'twelfth stop: roots): 8 rows change (two close double roots), by at most 1.7e-4 of '
        "the row's largest root (a 4-cluster's radius), all 8 pass the corpus rule (worst 0.34 "
        '× the bound)'),
    'roots.py:303:17-303:42:compare:Lt->LtE#0': (
        'accuracy',
        '_ferrari: |β1| <= |β2| for <: at |β1| == |β2| exactly β1 is recomputed as d/β2 '
        'instead of β2 as d/β1, the same product either way (a tie of the two equal-magnitude '
        "constants: biquadratics, equal-α factors). measured on the r18 hunt's 171,301 "
        'quartics (docs/function-checks.md §4, twelfth stop: roots): 205 rows change, by at '
        "most 1.0e-4 of the row's largest root (biquadratics' double pairs, 4-clusters), no "
        'count change, all 205 pass the corpus rule (worst 0.35 × the bound)'),
    'roots.py:305:44-305:47:constant:0.0->1.0#0': (
        'accuracy',
        '_ferrari: β1 kept as φ/2 − h instead of d/β2 where β2 == 1.0 exactly (at β2 = 0 the '
        '|β1| < |β2| test is false either way); the cancellation-prone β1 is then repaired by '
        'the two Newton steps or the backward error. Measured on 20,000 factor pairs with β2 = '
        '1 exactly (y² + α1 y + β1)(y² + α2 y + 1), β1 in ±1e-300..1e-1, α dyadic, in both '
        "orders: 5 rows change, by at most 2.0e-17 of the row's largest root, all pass (worst "
        "0.025 × the bound); measured on the r18 hunt's 171,301 quartics "
        '(docs/function-checks.md §4, twelfth stop: roots), none else'),
    'roots.py:306:45-306:48:constant:0.0->1.0#0': (
        'accuracy',
        '_ferrari: β2 kept as φ/2 + h instead of d/β1 where β1 == 1.0 exactly, and β2 = d '
        'where β1 = β2 = 0 (d = 0 up to rounding there); as 528: on the 20,000 β = 1 factor '
        "pairs 4 rows change, by at most 1.5e-16 of the row's largest root, all pass (worst "
        "0.015 × the bound); measured on the r18 hunt's 171,301 quartics "
        '(docs/function-checks.md §4, twelfth stop: roots), none else'),
    'roots.py:441:29-441:52:compare:LtE->Lt#0': (
        'accuracy',
        'quartic: the companion fallback also where the backward error equals 8 eps exactly, a '
        "tie of zero width (as 603, the redo test); measured on the r18 hunt's 171,301 "
        'quartics (docs/function-checks.md §4, twelfth stop: roots), no row changes'),
    # shapes24 (twelfth stop)
    "shapes/cone.py:75:23-75:33:dropcall:abs(x)->x#0": (
        "accuracy", "cone c = (rho - k*zo)(rho + k|zo|): differs only where zo < 0 (the line's "
        "point nearest the apex beyond it), and there, in exact arithmetic, the c/q root it "
        "moves is never read: on A < 0 rows it is the mirror nappe's crossing (the other, q/a, "
        "is the solid's), on A = 0 rows B = -(1 + k^2) zo dz has the sign that takes neither "
        "linear branch, on A > 0 rows the chord midpoint's depth zo/A < 0 and the mutant's "
        "mid is zo plus two terms of the sign of -dz*b_half, negative too. The sign of b_half "
        "can be wrong only where |zo*dz| is of rounding size (a line within rounding of the "
        "apex, or perpendicular to the axis up to rounding). Measured: the same bits on 30,000 "
        "lines at ten cones (k = 0.3..10, origins inside and outside), 120 over-apex rays and "
        "6,000 tangent-plane rays; of 960 lines through the apex up to rounding, 46 change a "
        "root, every changed root at the apex within 1e-13 of the height, the nearest t > 0 "
        "the same bits (tests/benchmarks/test_mutation_shapes_r18.py)"),
    "shapes/cone.py:75:48-75:58:dropcall:abs(x)->x#0": (
        "accuracy", "cone c = (rho - k|zo|)(rho + k*zo): as 1060, c changes only where zo < 0, "
        "where the c/q root it moves is never read in exact arithmetic (the mirror nappe's "
        "crossing, no linear branch, a chord whose midpoint stays at negative depth). The same "
        "bits on 1060's battery but 18 of its 960 apex lines, whose changed roots lie at the "
        "apex within 1e-13 of the height, nearest t > 0 unchanged "
        "(tests/benchmarks/test_mutation_shapes_r18.py)"),
    "shapes/cone.py:78:24-78:31:compare:Lt->LtE#0": (
        "accuracy", "cone: the discriminant clamped at 0 also where A == 0 exactly; there "
        "Delta = B^2 >= 0 exactly, so a negative disc is rounding of B ~ 0: a line parallel to "
        "a generator in the tangent plane along it (a miss, or the generator itself: a "
        "grazing). The clamp then gives the linear root c/(-b) of a rounding-size b, beyond "
        "the slab or on the grazed generator: a tie of zero width. 0 changes on 6,000 "
        "tangent-plane rays of a k = 1 cone and the random battery "
        "(tests/benchmarks/test_mutation_shapes_r18.py)"),
    "shapes/cone.py:91:19-91:22:constant:0.5->1.5#0": (
        "accuracy", "capped cone: mid = zo + 1.5(r0 + r1)dz. With o2 the point nearest the "
        "apex (o2.d = 0), B = -(1 + k^2) zo dz and A = 1 - (1 + k^2)dz^2, so the chord "
        "midpoint's depth zo + (r0 + r1)dz/2 is zo/A and the mutant's zo(3/A - 2); on A > 0 "
        "rows 0 < A <= 1, so 3/A - 2 >= 1 and the sign (the nappe test) is zo's either way. "
        "They can differ by rounding only where zo is of rounding size, a chord within "
        "rounding of the apex. The same bits on 1060's battery but 40 of its 960 apex lines "
        "(a touch at the apex appears or goes, within 1e-13 of the height; nearest t > 0 "
        "unchanged) (tests/benchmarks/test_mutation_shapes_r18.py)"),
    "shapes/cone.py:91:25-91:56:where:where(c, a, b)->where(c, b, a)#0": (
        "accuracy", "capped cone: mid = zo on pos rows instead of the chord midpoint's depth; "
        "that depth is zo/A (see 1101) with A > 0, the same sign as zo in exact arithmetic; "
        "only a chord within rounding of the apex (zo of rounding size) can flip. The same "
        "bits on 1060's battery but 53 of its 960 apex lines (a touch at the apex appears "
        "or goes, within 1e-13 of the height; nearest t > 0 unchanged) "
        "(tests/benchmarks/test_mutation_shapes_r18.py)"),
    "shapes/cone.py:95:32-95:44:compare:Gt->GtE#0": (
        "accuracy", "cone: lin_hi with b_half >= 0 instead of > 0: one-root rows (A = 0) with "
        "b_half == 0 exactly; then B^2 - AC = 0, so a one-root row there has a discriminant "
        "> 0 by rounding only: a line in the tangent plane along a generator (a miss, or the "
        "generator itself), a tie of zero width as 1115's b_half <= 0. The same bits on "
        "6,000 tangent-plane rays (b_half exactly 0 there) and 1060's battery "
        "(tests/benchmarks/test_mutation_shapes_r18.py)"),
    "shapes/cylinder.py:107:20-107:41:compare:Lt->LtE#0": (
        "accuracy", "capped cylinder: a ray with sin(ray, axis) exactly sqrt(tiny) = 2^-511 "
        "(float32: 2^-63) taken as axial. Its wall crossings lie ~2^511 radii along the axis "
        "from its nearest approach, so one falls within the slab only if the line stays within "
        "H*2^-511 of the wall's radius across the height (a grazing, far inside the rounding of "
        "any radius: ulp(r) = 2^-52 r) or the cylinder is taller than ~2^459 radii; the mutant "
        "then decides inside or outside from c <= 0, the same tie. 0 changes (bit for bit) on "
        "2,400 rays at exactly that sine, inside, outside and at the wall, capped and open "
        "(tests/benchmarks/test_mutation_shapes_r18.py)"),
    # sixteenth stop (docs/function-checks.md §4): the TIR tie of the critical angle
    **{f"optics.py:{line}:10-{line}:17:compare:Lt->LtE#0": (
        "accuracy", f"{fn}: tir = k <= 0 for k < 0: only rows whose computed "
        "k = 1 - eta^2 sin^2 is exactly 0 change (the TIR flag flips"
        + (", cos theta_t is 0 either way" if fn == "cos_transmitted" else
           ", and t, which the protocol leaves free under TIR") + "); every such row is "
        "within rounding of the critical angle, where the protocol's K-ulp box holds inputs "
        "of both answers (oracle.snell_box: k_lo <= 0 < k_hi), so the TIR decision is free. "
        "Measured on +-400-ulp scans of cos theta_i around the critical cosine of 27 eta, "
        "float64 and float32: every k == 0 row flips, no other row moves "
        "(tests/benchmarks/test_mutation_optics_r22.py)")
       for fn, line in (("refract", 48), ("cos_transmitted", 62))},
    # sixteenth stop: the plane's shadow cull (tests/benchmarks/test_mutation_plane_r22.py)
    **{f"shapes/plane.py:54:{span}#0": ("accuracy", "Plane.may_shadow: " + what + (
        "; the cull reads the hit point p, not the shadow ray's spawned origin, so a ray it "
        "drops can cross the plane as computed only where that origin was spawned across "
        "it (p closer to the plane than its offset, at most 2048u*P) or the ray ends on a "
        "light point within rounding of the plane: bands where the protocol leaves the "
        "answer free (intersect_spawned's neighbour band, occluded's end band). Measured: "
        "the masks on aimed inputs (points exactly in axis-aligned planes, lights at "
        "s_l = +-R exactly, beyond and across) change only so, and the lit-plane scenes "
        "(spheres resting on the floor, sphere lights above, near and below it, and a "
        "second plane the light's culling sphere touches exactly) render bit for bit, "
        "the mask changed on some hit of each (tests/benchmarks/test_mutation_plane_r22.py)"))
       for span, what in (
           ("17-54:83:binop:BitOr->BitAnd", "the two sides joined by & instead of |: "
            "s_l > R and s_l < -R never hold together, so nothing is culled and the roots "
            "decide every shadow ray (a superset of the rays tested)"),
           ("36-54:46:compare:GtE->Gt", "s_p > 0 for s_p >= 0 on the light-above side: "
            "points exactly in the plane are no longer culled there (a superset of the rays "
            "tested; such points spawn to the light's side)"),
           ("19-54:31:compare:Gt->GtE", "s_l >= R for s_l > R: also culls at the tie s_l "
            "== R exactly, the light's culling sphere touching the plane; that sphere's "
            "radius is the light points' largest distance from their mean times 1 + 1e-9 "
            "(AreaLight.bounds), so every light point still lies ~1e-9 R beyond the plane, "
            "the original's own certificate"),
           ("53-54:66:compare:Lt->LtE", "s_l <= -R for s_l < -R: the mirror of 1536, also "
            "culling at s_l == -R exactly, the culling sphere touching the plane from its "
            "solid side (light points still ~1e-9 R beyond it)"))},
    # sixteenth stop: the pair test's signed distance (fifteenth stop's measurement)
    "roots.py:333:24-333:41:dropcall:abs(x)->x#0": (
        "accuracy", "_pairs_as_double: |there - x| signed in the count: only the m = 3 test "
        "changes (m = 2, 4 are even powers) and it counts every report below x, so the mutant "
        "only refuses pairs the reference took through the m = 3 test, each change 4 -> 2 "
        "reports (the pair's two copies dropped, the other reports the same bits), where "
        "the pair's cluster keeps a report within the judge's radius and the 1..m rule "
        "holds. Measured: 64 of roots_quartic_corpus's 1,270 rows, 1,912 of 10,000 "
        "near-triple draws (default_rng(11)) and 898 + 271 + 1,650 + 1,578 of 4,000 draws "
        "each of double+close, pair-over-root, near-triple and triple change, none failing "
        "the corpus rule (mpmath clusters), nor any of 3,000 aimed double-beside-simple rows "
        "(docs/function-checks.md §4, fifteenth stop; the corpus rows in "
        "tests/benchmarks/test_mutation_roots_r22.py)"),

}


#: Measured survivors of the whole-set census (``benchmarks/mutation_sizes.py
#: triage-roots|-shadow|-shapes|-surface``, ninth stop): each row a mutant beside the
#: original on the batteries named in its reason. Only ``accuracy`` verdicts come from
#: them (an equivalence is argued, never measured): outputs that change only within what
#: the checks' own rule or bound accepts (judged against mpmath where it matters), and
#: certificates that certify fewer segments with every answer the same. Unchanged
#: outputs (no argument) and the rest stay live; docs/function-checks.md §4 lists them
#: with these measurements.
TRIAGE = ROOT / "docs" / "data" / "mutation-functions-triage.jsonl"


#: Survivors argued one by one (an exact equivalence proved, or an accuracy-only change
#: argued, each with its reason; the live ones with the input that would show them):
#: docs/function-checks.md §4, tested by tests/benchmarks/test_mutation_argued.py.
ARGUED_FILE = ROOT / "docs" / "data" / "mutation-functions-argued.jsonl"


def triage_verdicts(path: Path = TRIAGE, row=None) -> dict[str, tuple[str, str]]:
    """The verdicts of the rows of ``path`` (by key): by default the ``accuracy`` verdicts
    of measured triage rows, with ``row=_argued_row`` the argued ones; ValueError naming
    the file and row for a row that is not JSON, not an object, or lacks a field."""
    row = row or _triage_row
    out: dict[str, tuple[str, str]] = {}
    if not path.is_file():
        return out
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        try:
            r = json.loads(line)
            row(r, out)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: row {n}: not JSON ({e.msg})") from None
        except KeyError as e:
            raise ValueError(f"{path}: row {n}: no field {e}") from None
        except (TypeError, ValueError, AttributeError) as e:
            raise ValueError(f"{path}: row {n}: a field of the wrong type ({e})") from None
    return out


def _argued_row(r: dict, out: dict[str, tuple[str, str]]) -> None:
    """The verdict of one argued row (equivalent or accuracy; live rows give none)."""
    if not isinstance(r, dict):
        raise TypeError("not an object")
    if r["class"] in ("equivalent", "accuracy"):
        out[str(r["key"])] = (r["class"], f"argued: {r['reason']}")


def _triage_row(r: dict, out: dict[str, tuple[str, str]]) -> None:
    """The verdict of one measured triage row, into ``out`` (KeyError for a missing field)."""
    if not isinstance(r, dict):
        raise TypeError("a row is a JSON object")
    if "batteries" in r and r["class"] == "accuracy":
        b = r["batteries"]
        rows = sum(v.get("rows", 0) for v in b.values())
        cnt = sum(v.get("count_changed", 0) for v in b.values())
        judged = sum(v.get("judged", 0) for v in b.values())
        out[r["key"]] = ("accuracy", (
            f"measured (mutation_sizes.py triage-roots): {r['changed_rows']:,} of "
            f"{rows:,} rows of the quartic and quadratic batteries change ({cnt:,} with "
            f"another real-root count), the largest root change {r['max_rel']:.2g} of "
            f"the row's largest root; the {judged} largest changes (count changes "
            "first), judged by roots_quartic_corpus's rule against the mpmath "
            "clusters, all pass"))
    elif "segments" in r and r["class"] == "cautious":
        fewer = r["occludes_less"] + r["clears_less"]
        out[r["key"]] = ("accuracy", (
            f"measured (mutation_sizes.py triage-shadow): the certificates certify "
            f"{fewer:,} fewer of {r['segments']:,} segments (3 scales, a sixth "
            "unbounded) and none more; every answer of the segment query is the same: "
            "only more segments reach the roots"))
    elif "segments" in r and r["class"] == "accuracy":
        out[r["key"]] = ("accuracy", (
            f"measured (mutation_sizes.py triage-shadow): {r['differ']} of "
            f"{r['segments']:,} answers change, each within {r['max_size']:.2g}·(R + r) "
            "of a zero-width event of the original's roots (a root at an end, or two "
            "together: a tangency), inside the band where shadow_segments leaves the "
            "answer free"))
    elif "rays" in r and r["class"] == "accuracy":
        judged = (f"; {r['beyond_bound']} beyond it, of which {r['judged']} judged "
                  "against the mpmath crossings, every one within the bound of the "
                  "exact t" if r["beyond_bound"] else "")
        out[r["key"]] = ("accuracy", (
            f"measured (mutation_sizes.py triage-shapes): {r['changed']:,} of "
            f"{r['rays']:,} rays (intersect_random_rays's generator, 3 scales) change "
            f"their nearest t, the largest change {r['max_over_bound']:.2g} of that "
            f"check's bound 16u·(t + |o|)·(1 + 1/|cos|){judged}"))
    elif "points" in r and r["class"] == "accuracy":
        what = []
        if r["normal_changed"]:
            what.append(f"{r['normal_changed']} normals turn, by at most "
                        f"{r['max_angle']:.2g} rad")
        if r["refine_changed"]:
            what.append(f"{r['refine_changed']} refined points move, by at most "
                        f"{r['max_move']:.2g} of the scale (rounding size)")
        if r["surface_contains_changed"]:
            what.append(f"the inside test changes at {r['surface_contains_changed']} "
                        "hit points (on the surface up to rounding: a tie) and at none "
                        "of ten times as many points around the shape")
        if r["bound_changed"]:
            what.append("the bounding sphere changes and still holds every hit point")
        out[r["key"]] = ("accuracy", (
            f"measured (mutation_sizes.py triage-surface) at {r['points']:,} hit points "
            "of intersect_random_rays's rays (3 scales): " + "; ".join(what)
            + "; nothing else changes"))


def add_verdicts(verdicts: dict[str, tuple[str, str]], path: Path, who: str,
                 row=None) -> None:
    """Add the verdicts of ``path`` (:func:`triage_verdicts` with ``row``) to ``verdicts``
    where no entry exists; a bad file: one line naming it and its row, status 2 (every
    driver imports the modules that call this)."""
    try:
        got = triage_verdicts(path, row)
    except ValueError as e:
        print(f"{who}: {e}", file=sys.stderr)
        raise SystemExit(2) from None
    verdicts.update({k: v for k, v in got.items() if k not in verdicts})


add_verdicts(VERDICTS, ARGUED_FILE, "mutation.py", _argued_row)
#: The keys of the verdicts written by hand (argued, or measured one by one): above and
#: in :data:`ARGUED_FILE`.
ARGUED = frozenset(VERDICTS)
add_verdicts(VERDICTS, TRIAGE, "mutation.py")

_BINOPS = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult,
           ast.BitAnd: ast.BitOr, ast.BitOr: ast.BitAnd, ast.Pow: ast.Mult}
_CMPOPS = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt,
           ast.Eq: ast.NotEq, ast.NotEq: ast.Eq}
_SWAPS = {"minimum": "maximum", "maximum": "minimum", "any": "all", "all": "any"}
_DROP_CALLS = {"abs", "fabs"}


@dataclasses.dataclass(frozen=True)
class Mutant:
    """One single-point change: file, enclosing function (or ``<module>``), position, and
    what changes (``index``: the operator's position in a comparison chain)."""

    id: int
    file: str
    function: str
    line: int
    col: int
    kind: str
    before: str
    after: str
    index: int = 0
    end_line: int = 0
    end_col: int = 0

    #: The frozen name of the registry (:mod:`benchmarks.mutation_ids`): the key the point
    #: was first published under; "" for a point made by hand (its location key serves).
    name: str = ""
    #: The qualified name of the enclosing function (class, or ``<module>``).
    scope: str = ""
    #: The hash of the unit's source today (the enclosing function, or the module- or
    #: class-level statement holding the point): a result row carries it, to tell when it
    #: went stale.
    source_hash: str = ""

    def key(self) -> str:
        """Stable name across enumerations and edits: the registry's frozen name (the
        line-based key the point was first published under)."""
        return self.name or self.location_key()

    def location_key(self) -> str:
        """The line-based key of today's position: file, extent and change."""
        return f"{self.file}:{self.line}:{self.col}-{self.end_line}:{self.end_col}:" \
               f"{self.kind}:{self.before}->{self.after}#{self.index}"


def _name(func: ast.expr) -> str | None:
    return func.attr if isinstance(func, ast.Attribute) else \
        func.id if isinstance(func, ast.Name) else None


def _candidates(node: ast.AST) -> Iterator[tuple[str, str, str, int]]:
    """(kind, before, after, index) of the mutations applicable at ``node``."""
    if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
        yield "binop", type(node.op).__name__, _BINOPS[type(node.op)].__name__, 0
    elif isinstance(node, ast.AugAssign) and type(node.op) in _BINOPS:
        yield "augassign", type(node.op).__name__, _BINOPS[type(node.op)].__name__, 0
    elif isinstance(node, ast.Compare):
        for i, op in enumerate(node.ops):
            if type(op) in _CMPOPS:
                yield "compare", type(op).__name__, _CMPOPS[type(op)].__name__, i
    elif isinstance(node, ast.BoolOp):
        yield "boolop", type(node.op).__name__, "Or" if isinstance(node.op, ast.And) else \
            "And", 0
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.Not | ast.Invert):
        yield "unary", type(node.op).__name__, "drop", 0
    elif isinstance(node, ast.Attribute) and node.attr in _SWAPS:
        yield "call", node.attr, _SWAPS[node.attr], 0
    elif isinstance(node, ast.Call):
        name = _name(node.func)
        if name == "where" and len(node.args) == 3:
            yield "where", "where(c, a, b)", "where(c, b, a)", 0
        elif name in _DROP_CALLS and len(node.args) == 1 and not node.keywords:
            yield "dropcall", f"{name}(x)", "x", 0
        elif isinstance(node.func, ast.Name) and name in ("any", "all"):
            yield "call", name, _SWAPS[name], 0
    elif isinstance(node, ast.Constant) and isinstance(node.value, bool):
        yield "constant", repr(node.value), repr(not node.value), 0
    elif isinstance(node, ast.Constant) and isinstance(node.value, int | float):
        yield "constant", repr(node.value), repr(node.value + 1), 0
        if node.value == 2:
            yield "constant", repr(node.value), repr(type(node.value)(1)), 0


def _docstrings(tree: ast.Module) -> set[int]:
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
                    and isinstance(body[0].value.value, str):
                out.add(id(body[0].value))
    return out


def _points(profile: Profile, rel: str, texts: bool = False
            ) -> list[tuple[Mutant, mutation_ids.Identity]]:
    """The points of one file in walk order, each with its identity (ordinal 0; with
    ``texts``, the node's text for the reader too)."""
    source = (profile.package / rel).read_text(encoding="utf-8")
    tree = ast.parse(source)
    skip = _docstrings(tree)
    h = mutation_ids.Hasher(source)
    out = []
    for node, place in mutation_ids.walk(tree, profile.exclude):
        if id(node) in skip or not hasattr(node, "lineno"):
            continue
        for kind, before, after, index in _candidates(node):
            context, path = h.context(place.stmt, place.path)
            m = Mutant(0, rel, place.func, node.lineno, node.col_offset, kind, before, after,
                       index, node.end_lineno or 0, node.end_col_offset or 0,
                       scope=place.scope, source_hash=h.unit_hash(place.unit))
            out.append((m, mutation_ids.Identity(rel, place.scope, kind, before, after, index,
                                                 context, path,
                                                 text=h.text(node) if texts else "")))
    return out


def enumerate_points(profile: Profile = FUNCTIONS, texts: bool = False) -> tuple[
        list[Mutant], list[mutation_ids.Identity], mutation_ids.Assignment]:
    """Every mutation point of the profile's files in walk order, with its registry id and
    name (:mod:`benchmarks.mutation_ids`; a profile without a registry numbers them in
    order and names them by their line-based key), its identity, and the assignment
    (which were registered, the retired). Cached per process by the bytes of the files
    and of the registry (the drivers enumerate several times a run)."""
    sources = tuple((profile.package / rel).read_bytes() for rel in profile.files)
    reg = profile.registry.read_bytes() if profile.registry is not None and \
        profile.registry.is_file() else b""
    memo = (profile.package, profile.files, profile.exclude, profile.registry, texts)
    hit = _ENUMERATED.get(memo)
    if hit is not None and hit[0] == (sources, reg):
        ms, idents, a = hit[1]
        return list(ms), list(idents), a
    pts: list[tuple[Mutant, mutation_ids.Identity]] = []
    for rel in profile.files:
        pts += _points(profile, rel, texts)
    idents = mutation_ids.with_ordinals(i for _, i in pts)
    a = mutation_ids.assign(idents, [m.location_key() for m, _ in pts],
                            mutation_ids.load(profile.registry))
    ms = [dataclasses.replace(m, id=i, name=n) for (m, _), i, n in zip(pts, a.ids, a.names,
                                                                      strict=True)]
    _ENUMERATED[memo] = ((sources, reg), (ms, idents, a))
    return list(ms), list(idents), a


#: :func:`enumerate_points`'s cache: (profile's files, registry, texts) → (the bytes read,
#: the result).
_ENUMERATED: dict[tuple, tuple] = {}


def enumerate_mutants(profile: Profile = FUNCTIONS) -> list[Mutant]:
    """Every mutation point of the profile's files (each node once, identified by its
    whole extent), in walk order, with its registry id and name (:func:`enumerate_points`)."""
    return enumerate_points(profile)[0]


def distinct(mutants: list[Mutant], package: Path = PACKAGE) -> tuple[list[Mutant], list[Mutant]]:
    """``mutants`` without those whose mutated source equals the original's or an earlier
    one's (``where(c, a, a)`` swapped, ``max`` of equal operands, …), and the dropped."""
    seen: dict[str, set[str]] = {}
    kept, dropped = [], []
    for m in mutants:
        if m.file not in seen:
            seen[m.file] = {ast.unparse(ast.parse((package / m.file).read_text(encoding="utf-8")))}
        src = mutated_source(m, package)
        (dropped if src in seen[m.file] else kept).append(m)
        seen[m.file].add(src)
    return kept, dropped


class _Apply(ast.NodeTransformer):
    def __init__(self, m: Mutant):
        self.m = m
        self.done = False

    def visit(self, node: ast.AST) -> ast.AST:
        # a node's extent holds its children's, but for the decorators above a def or class
        first = min([node.lineno, *(d.lineno for d in getattr(node, "decorator_list", ()))]
                    ) if hasattr(node, "lineno") else None
        if self.done or (first is not None and not first <= self.m.line <= node.end_lineno):
            return node  # the mutant's node is not in this subtree
        return super().visit(node)

    def generic_visit(self, node: ast.AST) -> ast.AST:
        node = super().generic_visit(node)
        m = self.m
        # the whole extent: the inner and outer nodes of a chain a + b + c start together
        if (self.done or getattr(node, "lineno", None) != m.line
                or getattr(node, "col_offset", None) != m.col
                or (m.end_line and (node.end_lineno, node.end_col_offset)
                    != (m.end_line, m.end_col))):
            return node
        for kind, before, after, index in _candidates(node):
            if (kind, before, after, index) != (m.kind, m.before, m.after, m.index):
                continue
            self.done = True
            if kind in ("binop", "augassign", "boolop"):
                node.op = getattr(ast, after)()
            elif kind == "compare":
                node.ops = [*node.ops[:index], getattr(ast, after)(), *node.ops[index + 1:]]
            elif kind == "unary":
                return node.operand
            elif kind == "call" and isinstance(node, ast.Attribute):
                node.attr = after
            elif kind == "call":
                node.func = ast.copy_location(ast.Name(id=after, ctx=ast.Load()), node.func)
            elif kind == "dropcall":
                return node.args[0]
            elif kind == "where":
                node.args = [node.args[0], node.args[2], node.args[1]]
            elif kind == "constant":
                node.value = ast.literal_eval(after)
            return node
        return node


def mutated_source(m: Mutant, package: Path = PACKAGE) -> str:
    """The source of ``m.file`` (relative to ``package``) with mutant ``m`` applied."""
    tree = ast.parse((package / m.file).read_text(encoding="utf-8"))  # fresh: edited in place
    t = _Apply(m)
    tree = t.visit(tree)
    if not t.done:
        raise RuntimeError(f"mutant {m.id} did not apply")
    return ast.unparse(ast.fix_missing_locations(tree))


def run_killer(pythonpath: Path, timeout: float, killer: Sequence[str] = KILLER
               ) -> tuple[str, float, list[str]]:
    """Run ``python *killer`` with ``pythonpath`` first on the path (and as the cwd).

    Returns (status, seconds, failing checks): status ``killed``, ``survived`` or
    ``timeout`` (a timeout kills).
    """
    return run_killer_cpu(pythonpath, timeout, killer)[:3]


def _children_cpu() -> float:
    """User + system CPU-seconds of every waited-for descendant of this process so far."""
    import resource

    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def run_killer_cpu(pythonpath: Path, timeout: float, killer: Sequence[str] = KILLER
                   ) -> tuple[str, float, list[str], float]:
    """:func:`run_killer` and the CPU-seconds the killer and its children used (the
    difference of this process's children's usage: exact with one killer at a time,
    ``--jobs 1``; with more it counts whatever else ended meanwhile)."""
    cpu0 = _children_cpu()
    status, seconds, failing, _ = _run_killer(pythonpath, timeout, killer)
    return status, seconds, failing, round(_children_cpu() - cpu0, 2)


def run_baseline(pythonpath: Path, timeout: float, killer: Sequence[str] = KILLER
                 ) -> tuple[str, float, list[str], int]:
    """:func:`run_killer` of the unmutated copy, and how many checks its table reports
    ``passed`` (an ``optics-checks run`` killer: a check skipped on the implementation,
    e.g. a function-level check on a renderer, is neither a pass nor a failure)."""
    return _run_killer(pythonpath, timeout, killer)


def _run_killer(pythonpath: Path, timeout: float, killer: Sequence[str]
                ) -> tuple[str, float, list[str], int]:
    env = dict(os.environ, PYTHONPATH=f"{pythonpath}{os.pathsep}{os.environ.get('PYTHONPATH', '')}",
               PYTHONDONTWRITEBYTECODE="1")
    start = time.perf_counter()
    # its own process group, ended whole on a timeout: the killer's per-check children
    # would otherwise outlive it and keep a core busy (seen in the fourth round)
    with subprocess.Popen([sys.executable, *killer], env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, cwd=pythonpath,
                          start_new_session=True) as child:
        try:
            out, err = child.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(child.pid, signal.SIGKILL)
            child.communicate()
            return "timeout", time.perf_counter() - start, [], 0
    proc = subprocess.CompletedProcess(child.args, child.returncode, out, err)
    seconds = time.perf_counter() - start
    failing = [line.split()[0] for line in proc.stdout.splitlines()
               if len(line.split()) > 1 and line.split()[1] in ("FAILED", "ERROR", "failed",
                                                                "error")]
    # a pytest killer (-rf): "FAILED path::test - message" names the failing test
    failing += [line.split()[1].rsplit("::", 1)[-1] for line in proc.stdout.splitlines()
                if line.startswith(("FAILED ", "ERROR ")) and "::" in line]
    passed = sum(len(line.split()) > 1 and line.split()[1] == "passed"
                 for line in proc.stdout.splitlines())
    if proc.returncode == 0:
        return "survived", seconds, [], passed
    if not failing:
        failing = [(proc.stderr.strip().splitlines() or ["exit status"])[-1][:120]]
    return "killed", seconds, failing, passed


def _is_check(failing: list[str]) -> bool:
    """True when ``failing`` names checks (not the last line of a crash)."""
    return bool(failing) and all(f.isidentifier() for f in failing)


def stratified_sample(mutants: list[Mutant], count: int, seed: int,
                      package: Path = PACKAGE, minimum: int = 0,
                      per_file: bool = False) -> list[Mutant]:
    """``count`` distinct mutants drawn from every file in proportion to its points
    (largest remainders; ``minimum`` of each file first, as far as it has them and
    ``count`` allows), each file's share drawn at random with ``seed`` (a duplicate or
    no-op draw is replaced by the file's next draw); sorted by id.

    With ``per_file`` each file is drawn from its own stream, seeded by ``seed`` and the
    file's path (:func:`_file_order`), so a change of one file's points re-draws only
    that file (another file keeps its mutants, by key, unless its share moves, and then
    it gains or loses its last draws only). Without it, one stream is shared by the
    files in order (the sample of ``mutation_render.py`` and of the earlier runs)."""
    by_file: dict[str, list[Mutant]] = {}
    for m in mutants:
        by_file.setdefault(m.file, []).append(m)
    count = min(count, len(mutants))
    base = {f: min(minimum, len(ms)) for f, ms in by_file.items()}
    if sum(base.values()) > count:
        base = dict.fromkeys(by_file, 0)
    rest = count - sum(base.values())
    exact = {f: base[f] + rest * len(ms) / len(mutants) for f, ms in by_file.items()}
    share = {f: int(x) for f, x in exact.items()}
    for f in sorted(exact, key=lambda f: (share[f] - exact[f], f))[:count - sum(share.values())]:
        share[f] += 1
    rng = random.Random(seed)
    out = []
    for f, ms in by_file.items():
        order = _file_order(ms, seed, f) if per_file else rng.sample(ms, len(ms))
        kept: list[Mutant] = []
        while len(kept) < share[f] and order:
            take, order = order[:share[f] - len(kept)], order[share[f] - len(kept):]
            kept, _ = distinct(kept + take, package)
        out += kept
    return sorted(out, key=lambda m: m.id)


def _file_order(ms: list[Mutant], seed: int, file: str) -> list[Mutant]:
    """The points of one file in the random order of its own stream, seeded by ``seed``
    and ``file`` (a string seed is hashed by SHA-512: the same on every run and machine),
    and independent of the ids, which shift when an earlier file's points change: the
    points are ordered by their stable key before the shuffle."""
    return random.Random(f"{seed}:{file}").sample(sorted(ms, key=Mutant.key), len(ms))


#: Statuses of a mutant that no check kills: ``not covered`` is a survivor the coverage
#: selection (``--select coverage``, benchmarks/mutation_coverage.py) did not run, because
#: no check executes its site: it survives every killer, and is never counted as killed.
SURVIVED = ("survived", "not covered")


def survived(r: dict) -> bool:
    """True for a result row of a mutant that survived (run or not covered)."""
    return r["status"] in SURVIVED


def score(results: list[dict]) -> dict:
    """Killed / (sampled − equivalent), the accuracy-only and live survivors (``not
    covered`` ones among them, also counted alone), and the Clopper–Pearson 95 %
    interval (scipy.stats.binomtest)."""
    from scipy import stats

    eq = [r for r in results if survived(r) and r["verdict"] == "equivalent"]
    acc = [r for r in results if survived(r) and r["verdict"] == "accuracy"]
    live = [r for r in results if survived(r) and r["verdict"] == "live"]
    killed = sum(not survived(r) for r in results)
    n = len(results) - len(eq)
    ci = stats.binomtest(killed, n).proportion_ci(0.95, method="exact") if n else None
    return {"sampled": len(results), "killed": killed, "equivalent": len(eq),
            "accuracy_only": len(acc), "live": len(live), "denominator": n,
            "not_covered": sum(r["status"] == "not covered" for r in results),
            "score": killed / n if n else float("nan"),
            "ci95": [ci.low, ci.high] if ci else None}


def _workdir(profile: Profile, root: Path) -> Path:
    root.mkdir(parents=True)
    shutil.copytree(profile.package, root / profile.package.name,
                    ignore=shutil.ignore_patterns("__pycache__"))
    for snap in profile.snapshot:
        shutil.copytree(snap, root / snap.name, ignore=shutil.ignore_patterns("__pycache__"))
    return root


def run_profile(profile: Profile, chosen: list[Mutant], timeout: float,
                points: int, json_path: str | None = None, jobs: int = 1,
                selector=None, done: Sequence[dict] = (), by_file: bool = False) -> int:
    """Run every chosen mutant of ``profile`` through its killer (``jobs`` at a time, each
    in its own copy); print the results and the score; return 0.

    ``selector`` (a :class:`benchmarks.mutation_coverage.Selector`): run only the checks
    that execute each mutant's site; a mutant no check covers is recorded ``not covered``
    without a run. ``done``: rows of an earlier run (``--resume``), kept as they are; their
    mutants are not run again. ``by_file``: run file by file (the files with the fewest
    chosen mutants first, each file's in id order), so that a run stopped early has whole
    files done; otherwise in a seeded random order."""
    import concurrent.futures
    import queue

    impl = impl_of(profile.killer)
    results = []
    done_keys = {r["key"] for r in done}
    chosen_all, chosen = chosen, [m for m in chosen if m.key() not in done_keys]
    if done:
        print(f"resumed: {len(chosen_all) - len(chosen)} of {len(chosen_all)} mutants "
              f"already recorded, {len(chosen)} to run", flush=True)
    with tempfile.TemporaryDirectory(prefix="mutation_") as tmp:
        works: queue.Queue[Path] = queue.Queue()
        for j in range(max(1, jobs)):
            works.put(_workdir(profile, Path(tmp) / f"w{j}"))
        work = works.get()
        status, secs, failing, passed = run_baseline(work, timeout, profile.killer)
        works.put(work)
        print(f"baseline (unmutated copy): {status} in {secs:.1f} s, {passed} checks passed "
              f"({' '.join(profile.killer)})", flush=True)
        if status != "survived":
            print(f"mutation.py: the unmutated package fails its killer ({failing}); fix that "
                  "first", file=sys.stderr)
            return 2
        if impl and not passed:  # e.g. every check skipped: no mutant could be killed
            print(f"mutation.py: the unmutated package passes no check of --impl {impl} "
                  "(all skipped?); no mutant could be killed", file=sys.stderr)
            return 2

        learned: dict[str, list[str]] = {}  # file -> checks that killed its mutants

        def one(m: Mutant) -> dict:
            sel = selector(m) if selector is not None else None
            killer = profile.killer_for(m, learned.get(m.file, ()))
            if sel is not None and sel.not_covered:
                status, secs, failing, cpu = "not covered", 0.0, [], 0.0
            else:
                if sel is not None:
                    killer = coverage_module().restrict(killer, sel)
                work = works.get()
                target = work / profile.package.name / m.file
                original = target.read_text(encoding="utf-8")
                target.write_text(mutated_source(m, profile.package), encoding="utf-8")
                try:
                    status, secs, failing, cpu = run_killer_cpu(work, timeout, killer)
                    if status == "killed" and _is_check(failing):
                        learned.setdefault(m.file, []).extend(
                            f for f in failing if f not in learned[m.file])
                finally:
                    target.write_text(original, encoding="utf-8")
                    works.put(work)
            verdict, reason = VERDICTS.get(m.key(), ("live", "")) if status in SURVIVED \
                else ("", "")
            row = {**dataclasses.asdict(m), "key": m.key(), "status": status,
                   "seconds": round(secs, 1), "cpu_seconds": cpu, "killed_by": failing,
                   "verdict": verdict, "reason": reason}
            if impl is not None:
                row["impl"] = impl
            if sel is not None:
                row["selected"] = "all" if sel.checks is None else list(sel.checks)
            print(f"{m.id:4d} {status:8s} {secs:5.1f}s {m.file}:{m.line} {m.function} "
                  f"{m.kind} {m.before} -> {m.after}  {' '.join(failing[:4])}", flush=True)
            if json_path:
                with open(f"{json_path}l", "a", encoding="utf-8") as fh:
                    fh.write(json.dumps(row) + "\n")
            return row

        # run in a seeded random order, so that a run stopped early is still a random
        # subsample of the stratified sample (not the first files only); each result is
        # appended to ``json_path``.jsonl as it comes
        if by_file:
            order = file_order(chosen, chosen_all)
        else:
            order = random.Random(len(chosen)).sample(chosen, len(chosen))
        with concurrent.futures.ThreadPoolExecutor(max(1, jobs)) as pool:
            results = sorted([*done, *pool.map(one, order)], key=lambda r: r["id"])
    sc = score(results)
    ci = sc["ci95"]
    print(f"\nmutation score ({profile.name}): {sc['killed']}/{sc['denominator']} killed "
          f"({100 * sc['score']:.1f} %, 95 % CI {100 * ci[0]:.1f}–{100 * ci[1]:.1f} %) of "
          f"{sc['sampled']} sampled from {points} points; {sc['equivalent']} equivalent, "
          f"{sc['accuracy_only']} accuracy-only, {sc['live']} live"
          f"{_not_covered(sc)}" if ci else "\nno mutants run")
    for r in results:
        if survived(r):
            print(f"  survived {r['id']} [{r['verdict']}]: {r['file']}:{r['line']} "
                  f"{r['function']} {r['kind']} {r['before']} -> {r['after']}  {r['reason']}")
    if json_path:
        Path(json_path).write_text(json.dumps({"profile": profile.name, "points": points,
                                               "killer": list(profile.killer), "impl": impl,
                                               "score": sc, "results": results}, indent=1),
                                   encoding="utf-8")
    return 0


def _ci(k: int, n: int) -> str:
    from scipy import stats

    if not n:
        return "–"
    ci = stats.binomtest(k, n).proportion_ci(0.95, method="exact")
    return f"{k}/{n} = {100 * k / n:.1f} % ({100 * ci.low:.1f}–{100 * ci.high:.1f})"


def strata(results: list[dict], profile: Profile = FUNCTIONS) -> list[dict]:
    """The census of a whole-set run by file: each file's points (today's enumeration),
    rows run, killed, and survivors by class; ``complete`` when every point of the file
    has a row, so that its scores are exact whole-file scores (:func:`print_strata`
    prints them: raw, with the argued equivalents aside, and with the accuracy-only class
    aside too, each with its Clopper–Pearson 95 % interval, and the complete files
    pooled)."""
    points: dict[str, set[str]] = {}
    for m in enumerate_mutants(profile):
        points.setdefault(m.file, set()).add(m.key())
    rows = []
    for f, keys in points.items():
        got = [r for r in results if r["key"] in keys]
        cls = {c: sum(survived(r) and r["verdict"] == c for r in got)
               for c in ("equivalent", "accuracy", "validation", "live")}
        rows.append({"file": f, "points": len(keys), "run": len(got),
                     "complete": len(got) == len(keys),
                     "killed": sum(not survived(r) for r in got),
                     "not_covered": sum(r["status"] == "not covered" for r in got), **cls})
    return rows


def print_strata(results: list[dict], profile: Profile = FUNCTIONS) -> None:
    """Print :func:`strata` as a table, the complete files pooled last."""
    rows = strata(results, profile)
    print("| file | points | run | killed | equivalent | accuracy-only | validation | "
          "live (not covered) | raw | equivalents aside | accuracy-only aside too |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in [*rows, {"file": "**complete files pooled**", **{
            k: sum(x[k] for x in rows if x["complete"]) for k in (
                "points", "run", "killed", "equivalent", "accuracy", "validation", "live",
                "not_covered")}, "complete": True}]:
        n = r["run"]
        done = "" if r["complete"] else " (incomplete)"
        print(f"| {r['file']}{done} | {r['points']} | {r['run']} | {r['killed']} | "
              f"{r['equivalent']} | {r['accuracy']} | {r['validation']} | "
              f"{r['live']} ({r['not_covered']}) | "
              f"{_ci(r['killed'], n)} | {_ci(r['killed'], n - r['equivalent'])} | "
              f"{_ci(r['killed'], n - r['equivalent'] - r['accuracy'])} |")


def merge(paths: Sequence[str], profile: Profile = FUNCTIONS,
          json_path: str | None = None, by_file: bool = False) -> int:
    """Combine the ``.jsonl`` rows of several runs over the same mutants: a mutant is
    killed when any run killed it (each run's killer is a subset of the checks of the
    whole suite, so a kill by any is a kill by the whole; a survivor must survive every
    run, i.e. every check; a survivor some run ran is not ``not covered``, whatever
    another run's coverage map said), with the verdicts of :data:`VERDICTS`; print the
    score (and, with ``--impl`` rows, the mutants another implementation's killer killed,
    and, with ``by_file``, the census by file: :func:`print_strata`). Stale rows (their
    function changed since they ran) and rows of retired mutants are left out of the score
    and listed (:func:`benchmarks.mutation_ids.split_rows`), with the command that re-runs
    the stale ones."""
    current, stale, retired, unknown = mutation_ids.split_rows(
        (load_rows(p) for p in paths), profile)
    rows: dict[str, dict] = {}
    for r in current:
        old = rows.get(r["key"])
        if old is None or (survived(old) and not survived(r)):
            rows[r["key"]] = r
        elif old["status"] == "not covered" and r["status"] == "survived":
            # run by a killer that covers it (e.g. --impl povray for an exporter): a
            # survivor of that run, no longer one that no check executes
            rows[r["key"]] = {**r, "seconds": old["seconds"] + r["seconds"]}
        elif survived(old) and survived(r):
            old["seconds"] = old["seconds"] + r["seconds"]
    results = sorted(rows.values(), key=lambda r: r["id"])
    for r in results:
        if survived(r):
            r["verdict"], r["reason"] = VERDICTS.get(r["key"], ("live", ""))
        else:
            r["verdict"], r["reason"] = "", ""
    sc = score(results)
    ci = sc["ci95"]
    print(f"merged {len(paths)} runs: {sc['killed']}/{sc['denominator']} killed "
          f"({100 * sc['score']:.1f} %, 95 % CI {100 * ci[0]:.1f}–{100 * ci[1]:.1f} %) of "
          f"{sc['sampled']}; {sc['equivalent']} equivalent, {sc['accuracy_only']} "
          f"accuracy-only, {sc['live']} live{_not_covered(sc)}" if ci else "no rows")
    for r in results:
        if survived(r):
            print(f"  survived {r['id']} [{r['verdict']}]: {r['file']}:{r['line']} "
                  f"{r['function']} {r['kind']} {r['before']} -> {r['after']}  {r['reason']}")
    default = impl_of(profile.killer)
    for r in results:  # a kill by another implementation's killer (--impl), named
        if not survived(r) and r.get("impl", default) != default:
            print(f"  killed {r['id']} by --impl {r['impl']}: {r['file']}:{r['line']} "
                  f"{r['function']} {r['kind']} {r['before']} -> {r['after']}  "
                  f"{' '.join(r['killed_by'][:4])}")
    mutation_ids.report_split(stale, retired, unknown,
                              RERUN.get(profile.name, RERUN["functions"]))
    if by_file:
        print_strata(results, profile)
    if json_path:
        Path(json_path).write_text(json.dumps({
            "profile": profile.name, "merged": list(paths), "score": sc, "results": results,
            "stale": list(stale.values()), "retired": list(retired.values())}, indent=1),
            encoding="utf-8")
    return 0


#: The command that re-runs a profile's stale rows (``--ids`` is appended).
RERUN = {"functions": "nice -n 10 python benchmarks/mutation.py --jobs 1 --json rerun.json",
         "render": "nice -n 10 python benchmarks/mutation_render.py --json rerun.json"}


def stale_keys(paths: Sequence[str], profile: Profile) -> set[str]:
    """``--stale``: the keys of the merged rows of ``paths`` that are stale (no current row
    of the same key among them)."""
    return set(mutation_ids.split_rows((load_rows(p) for p in paths), profile)[1])


def add_whole_set_options(ap: argparse.ArgumentParser) -> None:
    """``--select``, ``--resume`` and ``--by-file``, the options of a whole-set run (both
    drivers)."""
    ap.add_argument("--select", choices=("all", "coverage"), default="all",
                    help="coverage: run on each mutant only the checks of the killer that "
                         "execute its site (benchmarks/mutation_coverage.py; the same answer "
                         "as all, cheaper); a mutant no such check executes is recorded "
                         "'not covered', a survivor")
    ap.add_argument("--resume", metavar="FILE",
                    help="keep the rows of an earlier run (its .jsonl or .json) and run only "
                         "the mutants whose key it lacks")
    ap.add_argument("--by-file", action="store_true",
                    help="run file by file, fewest mutants first (a stopped run has whole "
                         "files done), instead of in a seeded random order; with --merge, "
                         "print the census by file")
    ap.add_argument("--stale", metavar="A.jsonl,B.json",
                    help="run exactly the mutants whose rows in these runs are stale (their "
                         "function changed since; what --merge lists), instead of --max")
    ap.add_argument("--register", action="store_true",
                    help="append today's unregistered points to the profile's registry "
                         "(benchmarks/mutation_ids.py; never renumbers) and exit")


def chosen_by_ids_or_stale(args: argparse.Namespace, mutants: Sequence[Mutant], profile: Profile,
                           who: str) -> list[Mutant] | None:
    """The mutants ``--ids`` or ``--stale`` name (None: neither given); exits with one line
    and status 2 (``SystemExit``) when they cannot be read."""
    if args.stale:
        try:
            keys = stale_keys([p.strip() for p in args.stale.split(",") if p.strip()],
                              profile)
        except (OSError, ValueError, KeyError) as e:
            print(f"{who}: --stale: {e}", file=sys.stderr)
            raise SystemExit(2) from None
        return [m for m in mutants if m.key() in keys]
    if args.ids:
        try:
            want = {int(i) for i in args.ids.split(",") if i.strip()}
        except ValueError:
            print(f"{who}: --ids must be integers, got {args.ids!r}", file=sys.stderr)
            raise SystemExit(2) from None
        return [m for m in mutants if m.id in want]
    return None


def register(profile: Profile, who: str) -> int:
    """``--register``: append the unregistered points, print how many."""
    try:
        new = mutation_ids.register(profile)
    except (OSError, ValueError) as e:
        print(f"{who}: --register: {e}", file=sys.stderr)
        return 2
    print(f"{who}: {len(new)} new points registered"
          + (f" (ids {new[0]['id']}–{new[-1]['id']})" if new else ""))
    return 0


def file_order(todo: Sequence[Mutant], chosen: Sequence[Mutant]) -> list[Mutant]:
    """``todo`` file by file, the files with the fewest ``chosen`` mutants first, each in
    id order (``--by-file``)."""
    size = {f: sum(m.file == f for m in chosen) for f in {m.file for m in todo}}
    return sorted(todo, key=lambda m: (size[m.file], m.file, m.id))


def resumed(path: str | None, chosen: Sequence[Mutant], who: str,
            profile: Profile | None = None) -> list[dict] | None:
    """The rows of ``path`` (``--resume``) for the ``chosen`` mutants (by key), without
    the stale ones when ``profile`` is given (they run again); [] without a path; None,
    after one line on stderr, when the file cannot be read."""
    try:
        rows = load_rows(path) if path else []
        if profile is not None and rows:
            kept, stale, _, _ = mutation_ids.split_rows([rows], profile)
            rows = [r for r in kept if r.get("key") not in stale]
            if stale:
                print(f"{who}: --resume {path}: {len(stale)} stale rows run again",
                      file=sys.stderr)
    except (OSError, ValueError, KeyError) as e:
        print(f"{who}: --resume {path}: {e}", file=sys.stderr)
        return None
    keys = {m.key() for m in chosen}
    return [r for r in rows if r.get("key") in keys]


def coverage_module():
    """:mod:`benchmarks.mutation_coverage` (importable when this file runs as a script)."""
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from benchmarks import mutation_coverage

    return mutation_coverage


def _not_covered(sc: dict) -> str:
    return f" ({sc['not_covered']} of the survivors not covered)" if sc["not_covered"] else ""


def load_rows(path: str) -> list[dict]:
    """The result rows of a run: a ``.jsonl`` file (one row a line; a torn last line of a
    stopped run is dropped) or a ``--json`` file."""
    text = Path(path).read_text(encoding="utf-8")
    if not path.endswith(".jsonl"):
        return json.loads(text)["results"]
    rows = []
    for line in text.splitlines():
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:
            continue
    return rows


def print_list(chosen: list[Mutant], total: int) -> None:
    """``--list``: one line per chosen mutant, then the count."""
    for m in chosen:
        print(f"{m.id:4d} {m.file}:{m.line}:{m.col} {m.function} {m.kind} "
              f"{m.before} -> {m.after}" + (f" #{m.index}" if m.index else ""))
    print(f"{len(chosen)} of {total} mutation points")


def main(argv: list[str] | None = None, profile: Profile = FUNCTIONS) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=150, help="mutants to run (stratified sample)")
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--timeout", type=float, default=180.0, help="seconds per mutant")
    ap.add_argument("--only", help="comma-separated target stems, e.g. optics,roots,sphere")
    ap.add_argument("--ids", help="comma-separated mutant ids to run (overrides --max)")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--json", metavar="FILE", help="write every result as JSON")
    ap.add_argument("--jobs", type=int, default=1, help="killers run at a time")
    ap.add_argument("--impl", metavar="NAME",
                    help="the killer checks this implementation instead of "
                         f"{impl_of(profile.killer)!r} (optics-checks run --impl NAME, e.g. "
                         "povray: the exporters' only caller); recorded in every row "
                         "('impl') and named by --merge for the mutants it kills; not with "
                         "--select coverage (the map is measured on the default)")
    ap.add_argument("--checks", metavar="NAMES",
                    help="a killer of only these checks (comma-separated, as --only takes "
                         "them): the delta run of checks added since a whole run")
    ap.add_argument("--shared-stream", action="store_true",
                    help="draw the files from one shared random stream in file order (the "
                         "sampler of the runs before 2026-12-24: a change of one file's "
                         "points re-draws every later file); default: a stream per file")
    ap.add_argument("--merge", metavar="A.jsonl,B.jsonl",
                    help="print the score of runs combined (a mutant killed by any is "
                         "killed) and exit; with --json, write the combined rows")
    add_whole_set_options(ap)
    args = ap.parse_args(argv)
    try:
        if args.register:
            return register(profile, "mutation.py")
        if args.merge:
            return merge(args.merge.split(","), profile, args.json, args.by_file)
        if args.impl:
            if args.select == "coverage" and args.impl != impl_of(profile.killer):
                print(f"mutation.py: --select coverage: the coverage map is measured on "
                      f"--impl {impl_of(profile.killer)}, not on --impl {args.impl}; run "
                      "without it (--select all)", file=sys.stderr)
                return 2
            profile = dataclasses.replace(profile, killer=with_impl(profile.killer,
                                                                     args.impl))
        if args.checks:
            profile = dataclasses.replace(profile,
                                          killer=(*profile.killer, "--only", args.checks))
        mutants = enumerate_mutants(profile)
        if args.only:
            stems = {s.strip() for s in args.only.split(",") if s.strip()}
            mutants = [m for m in mutants if Path(m.file).stem in stems]
        chosen = chosen_by_ids_or_stale(args, mutants, profile, "mutation.py")
    except (OSError, ValueError, KeyError) as e:  # an unreadable registry or run file
        print(f"mutation.py: {e}", file=sys.stderr)
        return 2
    except SystemExit as e:
        return int(e.code or 0)
    if chosen is None:
        chosen = stratified_sample(mutants, args.max, args.seed, profile.package,
                                   per_file=not args.shared_stream)
    if args.list:
        print_list(chosen, len(mutants))
        return 0
    done = resumed(args.resume, chosen, "mutation.py", profile)
    if done is None:
        return 2
    impl = impl_of(profile.killer)
    other = [r for r in done if r.get("impl", DEFAULT_IMPL) != impl]
    if other:  # a row of another implementation's killer answers nothing for this one
        print(f"mutation.py: --resume {args.resume}: {len(other)} rows of another --impl "
              "run again", file=sys.stderr)
        done = [r for r in done if r not in other]
    selector = None
    if args.select == "coverage":
        selector = coverage_module().Selector(profile.killer, profile.package)
    return run_profile(profile, chosen, args.timeout, len(mutants), args.json, args.jobs,
                       selector, done, args.by_file)


if __name__ == "__main__":
    sys.exit(main())
