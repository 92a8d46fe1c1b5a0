"""Rule coverage of the render checks: mutate the tracer's shading and visibility code, let
``optics-checks run --impl reference --only render`` alone kill the mutants.

A profile (:data:`PROFILE`) of the engine in :mod:`benchmarks.mutation`: its operators,
enumeration (each node once, identified by its extent), stratified sample of distinct
mutants (duplicate and no-op mutants dropped), killer run and score. Each mutant is one
change written into a temporary copy of ``reference_tracer`` (with a snapshot of
``optics_checks``); the worktree is never modified.

* targets: ``integrator.py``, ``shadows.py``, ``lights/*.py``, ``media.py``,
  ``camera.py`` and ``image.py``, whole (module constants and class bodies included),
  except the lights' POV-Ray export (:data:`EXCLUDED`);
* killer: one fresh process per mutant running the render group on the reference adapter
  (killed: non-zero exit or timeout; survived: exit 0). By default it stops at the first
  check that does not pass (:data:`KILLER`, ``run --fail-fast``, the dearest checks last): the same
  kill/survive answer as ``python -m optics_checks run --impl reference --only render``
  (``--full``), cheaper for a killed mutant;
* sample: stratified by file, ``--max`` distinct mutants in all, each file's share
  proportional to its mutation points (largest remainders, at least one), drawn with
  ``--seed``;
* reach: one in-process run of the render group under ``sys.settrace`` records which
  lines of the targets execute; a mutant on a line never executed is reported as
  **unreached** (the render checks never run that code: it survives without a verdict).

The score is killed / (sampled − argued equivalent), with a Clopper–Pearson 95 %
interval (:func:`benchmarks.mutation.score`). Survivors are classified by :data:`VERDICTS`
(stable key → equivalent, accuracy-only or validation, with the reason; docs/render-checks.md
has each argument); ``--equivalent``, ``--accuracy`` and ``--validation ID,ID`` override
by id. ``--merge A.json,B.jsonl`` combines runs over the same mutants (killed when any run
killed it), ``--checks NAMES`` is a delta killer of only those checks, ``--measure`` gives
an accuracy-only mutant's size (its largest image difference over the render group).
Every result row carries the mutant's stable :meth:`~benchmarks.mutation.Mutant.key`
beside its id, both frozen by the registry ``docs/data/mutation-ids-render.jsonl``
(:mod:`benchmarks.mutation_ids`), and the hash of its function's source: ``--merge``
leaves stale rows (the function changed since) out of the score and lists them with the
command that re-runs them (``--stale FILES`` selects them; ``--register`` appends new
points to the registry); with ``--json FILE`` each row is also appended to
``FILE.jsonl`` as it comes.
``--select coverage`` runs on each mutant only the render checks that execute its site
(:mod:`benchmarks.mutation_coverage`; the same answer, cheaper), and records a mutant no
render check executes as ``not covered`` (instead of the reach run's ``unreached``);
``--resume FILE`` keeps a stopped run's rows; ``--by-file`` runs file by file.

Usage::

    nice -n 10 python benchmarks/mutation_render.py [--max 80] [--seed 23] [--timeout 120]
        [--json out.json] [--list] [--ids 3,17] [--equivalent 5,9] [--accuracy 4] [--full]
        [--checks NAME,NAME] [--measure] [--select coverage] [--resume F] [--by-file]
        [--stale A.jsonl,B.json] [--register]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import random
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import mutation, mutation_ids  # noqa: E402
from benchmarks.mutation import Mutant  # noqa: E402
from optics_checks.registry import select  # noqa: E402

PACKAGE = ROOT / "reference_tracer"

#: Target files (relative to the package), mutated whole but for :data:`EXCLUDED`.
TARGETS = ("integrator.py", "shadows.py", "media.py", "camera.py", "image.py",
           *sorted(f"lights/{p.name}" for p in (PACKAGE / "lights").glob("*.py")
                   if p.name != "__init__.py"),
           "pixel_sums.py")  # last: added at the thirteenth round, its ids follow the others'

#: Functions left out: the POV-Ray export of each light (SDL text, judged by the golden
#: POV-Ray comparisons, never called by a reference render).
EXCLUDED = frozenset({"povray", "_povray_grid"})

#: The full killer: the command line a user runs (a child process per check, the table).
FULL_KILLER = (*mutation.KILLER, "--only", "render")

#: The dearest checks (seconds, quiet machine), run last by :data:`KILLER`.
LAST = ("render_tir_edge", "mirrors_image_count", "render_area_light",
        "render_refraction_index", "render_reflection_direction")

#: The default killer: the user's command with ``--fail-fast``, the cheap checks named
#: ``--first`` so the dearest run last. Its exit status is the full killer's (non-zero iff
#: some render check fails or errors; a crash or a hang kills either way); only the time
#: differs, and the list of failing checks is the first one only.
CHEAP_FIRST = tuple(c.name for c in select(["render"]) if c.name not in LAST)
KILLER = (*FULL_KILLER, "--fail-fast", "--first", ",".join(CHEAP_FIRST))

PROFILE = mutation.Profile("render", PACKAGE, TARGETS, killer=KILLER, exclude=EXCLUDED,
                          registry=mutation_ids.registry_path("render"))


#: The verdict of the ``ray_cap`` and ``split`` readings ("batch sizes only"): they change
#: the ray cap, or where a generation is split, and nothing else. Until the twelfth round
#: they were accuracy-only: a generation of one pixel's rays over the cap is split by
#: halves, which regrouped its float sums (cap sweep over the render group's 144 images:
#: ≤ 8.1e-15 on 2 of them). Since the thirteenth round a pixel's sum is exact
#: (reference_tracer/pixel_sums.py: integer limbs, one rounding), so no split or grouping
#: of its rays can change its bits: equivalent by that argument, and measured so (the cap
#: sweep at 7 caps and every one of these mutants: 0 of 144 images differ)
#: (docs/render-checks.md, "thirteenth round").
CAP_READING = ("equivalent", "the ray cap or split point only: pixel sums are exact "
               "(pixel_sums.py), no grouping of a pixel's rays changes its bits; measured: "
               "144 of 144 images bit for bit (cap sweep too)")

#: Every argued survivor of the samples of 80, 120 and 160 (seed 23), by stable key:
#: (class, reason). ``equivalent`` leaves the denominator (the image cannot change; each
#: new one tested, tests/benchmarks/test_mutation_render_equivalences*.py);
#: ``accuracy`` (roundings or a set of measure zero, its size measured with ``--measure``)
#: and ``validation`` (a scene the format forbids accepted; no legal scene renders
#: differently) stay in it. docs/render-checks.md ("Rule coverage") has the arguments.
VERDICTS: dict[str, tuple[str, str]] = {
    # the first 80 (rounds one to three)
    "integrator.py:108:27-108:28:constant:1->2#0": CAP_READING,
    "integrator.py:113:44-113:47:constant:120->121#0": CAP_READING,
    "integrator.py:115:15-115:19:constant:1024->1025#0": CAP_READING,
    "integrator.py:251:29-251:51:binop:Mult->Div#0": (
        "equivalent", "dense or gathered highlight path: the same bits"),
    "lights/directional.py:25:57-25:61:constant:True->False#0": (
        "equivalent", "constructor default; the loader passes the value it read"),
    "lights/point.py:25:84-25:88:constant:True->False#0": (
        "equivalent", "constructor default; the loader passes the value it read"),
    "lights/spot.py:58:23-58:26:constant:1.0->2.0#0": (
        "equivalent", "constructor default; the loader passes the value it read"),
    "lights/ambient.py:20:20-20:25:constant:False->True#0": (
        "equivalent", "ambient lights never reach the light list"),
    "lights/base.py:126:39-126:43:constant:True->False#0": (
        "equivalent", "shadow-ray origins from the light's side: spawn's points bit for bit"),
    "lights/point.py:37:30-37:33:constant:0.0->1.0#0": (
        "equivalent", "a larger culling sphere; culling never changes a pixel"),
    "shadows.py:48:46-48:77:compare:Gt->GtE#0": (
        "equivalent", "one-ray lights take lit_origin, where spawn puts a lit shadow ray"),
    "shadows.py:38:22-38:52:binop:BitOr->BitAnd#0": (
        "equivalent", "an annotation (PEP 563: never evaluated)"),
    "shadows.py:133:39-133:40:constant:1->2#0": ("equivalent", "reshape −1 → −2: the rest"),
    "image.py:60:59-60:60:constant:1->2#0": ("equivalent", "reshape −1 → −2: the rest"),
    "shadows.py:210:67-210:71:constant:64.0->65.0#0": (
        "equivalent", "wider _light_side margin: more straddling hits, per-ray rule"),
    "shadows.py:211:37-211:38:constant:1->2#0": (
        "equivalent", "the side is read as < 0 and == 0 only"),
    "media.py:83:19-83:20:constant:1->2#0": ("equivalent", "one more stack row, never read"),
    "media.py:118:66-118:67:constant:1->2#0": ("equivalent", "one more stack row, never read"),
    "media.py:84:36-84:37:constant:1->2#0": ("equivalent", "stack filled with −2, never read"),
    "image.py:51:20-51:34:compare:LtE->Lt#0": (
        "equivalent", "sRGB at x = 0.0031308: both branches give code 10"),
    "lights/spot.py:36:10-36:21:compare:Gt->GtE#0": (
        "equivalent", "cos α = ±0 gives ±0 either way for every legal cone (tested)"),
    "lights/base.py:81:88-81:89:constant:1->2#0": (
        "equivalent", "one_ray_each never true: the general path gives the same bits (tested)"),
    "shadows.py:209:12-209:69:binop:Add->Sub#0": (
        "accuracy", "narrower _light_side margin: hits within ~1e-9 of their tangent plane; "
        "measured: no image of the group differs"),
    "shadows.py:210:67-210:85:binop:Mult->Div#0": (
        "accuracy", "narrower _light_side margin: hits within ~1e-9 of their tangent plane; "
        "measured: no image of the group differs"),
    "lights/area.py:162:10-162:79:binop:Add->Sub#0": (
        "accuracy", "grid built with −a2·v: the same points (to rounding), another order; "
        "measured max |Δ| 3.3e-16 (1 of 107 images differs)"),
    "lights/area.py:213:11-213:94:compare:LtE->Lt#0": (
        "validation", "exactly parallel window axes accepted"),
    "lights/directional.py:32:49-32:53:constant:True->False#0": (
        "validation", "a zero directional-light direction accepted"),
    "lights/spot.py:74:72-74:77:constant:180.0->181.0#0": (
        "validation", "a chapter spot angle up to 181° accepted"),
    # the 40 added at 120 (fourth round)
    "integrator.py:107:31-107:32:constant:0->1#0": CAP_READING,
    "lights/base.py:81:58-81:59:constant:1->2#0": (
        "equivalent", "one_ray_each needs a list of two targets, which no light makes: the "
        "general path, the same bits (tested)"),
    "media.py:35:20-35:21:constant:2->1#0": (
        "equivalent", "grow to exactly the rows asked for, not double: rows at or above a "
        "ray's depth are never read (tested)"),
    "shadows.py:164:62-164:73:binop:BitOr->BitAnd#0": (
        "equivalent", "an annotation (PEP 563: never evaluated; tested)"),
    "shadows.py:172:25-172:42:binop:BitOr->BitAnd#0": (
        "equivalent", "an annotation (PEP 563: never evaluated; tested)"),
    "image.py:71:41-71:82:binop:BitOr->BitAnd#0": (
        "equivalent", "an annotation (PEP 563: never evaluated; tested)"),
    "lights/area.py:162:10-162:52:binop:Add->Sub#0": (
        "accuracy", "grid built with −a1·u: the same points (to rounding), another order; "
        "measured max |Δ| 6.7e-16 (1 of 107 images differs)"),
    "lights/spot.py:42:16-42:25:compare:Lt->LtE#0": (
        "accuracy", "hard-edged POV-Ray cone: cos α == cos radius exactly goes dark, a set "
        "of measure zero; measured: no image of the group differs"),
    "lights/spot.py:84:71-84:75:constant:True->False#0": (
        "validation", "a zero spot direction accepted"),
    # the 40 added at 160 (fourth round)
    "integrator.py:113:25-113:32:binop:Mult->Div#0": CAP_READING,
    "integrator.py:114:14-114:15:constant:8->9#0": CAP_READING,
    "integrator.py:114:34-114:35:constant:8->9#0": CAP_READING,
    "integrator.py:355:29-355:38:compare:Eq->NotEq#0": (
        "equivalent", "_power: every exponent by the per-exponent loop, the same bits per "
        "column (tested)"),
    "shadows.py:61:20-61:37:binop:BitOr->BitAnd#0": (
        "equivalent", "an annotation (PEP 563: never evaluated; tested)"),
    "shadows.py:94:34-94:72:compare:NotEq->Eq#0": (
        "equivalent", "_hit_of keeps the first record's tile: records only shrink and the "
        "tile is prefix-consistent (tested)"),
    "shadows.py:210:26-210:30:constant:1e-09->1.000000001#0": (
        "equivalent", "_light_side margin ~|v|: every hit straddles, per-ray rule (tested)"),
    "lights/area.py:47:78-47:82:constant:1e-09->1.000000001#0": (
        "equivalent", "light bounds ×2: culls less, more straddling hits (tested)"),
    "image.py:26:12-26:14:constant:64->65#0": (
        "equivalent", "PNG rows encoded 65 at a time: the same bytes (tested)"),
    "image.py:45:40-45:41:constant:8->9#0": (
        "equivalent", "quantize's dtype for 8 and 16 bits, the only widths asked (tested)"),
    "lights/area.py:47:29-47:83:binop:Mult->Div#0": (
        "accuracy", "light bounds 1e-9 too small: occluders and sides within 1e-9·r of the "
        "bounding sphere; measured: no image of the group differs"),
    "lights/area.py:212:39-212:43:constant:True->False#0": (
        "validation", "a zero window axis2 accepted"),
    "lights/spot.py:76:62-76:65:constant:1.0->2.0#0": (
        "validation", "a chapter spot c_min up to 2 accepted"),
    # the held-out 40 (161st-200th), tested in test_mutation_render_equivalences_r5.py
    "integrator.py:112:21-112:22:constant:1->2#0": (
        "equivalent", "ray_cap: k = 1 if r > 2, r is 16 or 1: the same k (tested)"),
    "integrator.py:113:29-113:32:constant:240->241#0": CAP_READING,
    "integrator.py:355:7-355:39:boolop:Or->And#0": (
        "equivalent", "_power: uniform exponents by the per-exponent loop (as 182); n is "
        "never empty (tested)"),
    "media.py:63:32-63:33:constant:1->2#0": (
        "equivalent", "remove marks the freed top row -2, not -1: every read is of a row "
        "below the depth, and a push overwrites it (tested)"),
    "media.py:35:20-35:21:constant:2->3#0": (
        "equivalent", "grow × 3, not × 2: rows at or above the depth are never read (tested)"),
    "shadows.py:134:81-134:82:constant:1->2#0": (
        "equivalent", "reshape(-2): the same flattening as reshape(-1) (tested)"),
    "lights/spot.py:44:60-44:63:constant:1.0->2.0#0": (
        "equivalent", "povray_profile's clip to 2: s > 1 only where the hard branch is taken "
        "(tested)"),
    "shadows.py:46:19-46:36:binop:BitOr->BitAnd#0": (
        "equivalent", "| -> & in an annotation: never evaluated (tested)"),
    "shadows.py:164:49-164:60:binop:BitOr->BitAnd#0": (
        "equivalent", "| -> & in an annotation: never evaluated (tested)"),
    "lights/base.py:56:12-56:30:binop:BitOr->BitAnd#0": (
        "equivalent", "| -> & in a dataclass field's annotation: a string, not ClassVar or "
        "InitVar (tested)"),
    "integrator.py:316:36-316:74:compare:GtE->Gt#0": (
        "accuracy", "transmit's weight >= min_weight -> >: a ray whose weight equals the "
        "cut-off exactly; measured: no image of the group differs"),
    "lights/area.py:156:7-156:33:compare:Gt->GtE#0": (
        "validation", "a grid of exactly MAX_LIGHT_POINTS rejected (a legal maximum; tested)"),
    # the second held-out 40 (201st-240th), tested in test_mutation_render_equivalences_r6.py
    "integrator.py:107:15-107:51:boolop:And->Or#0": CAP_READING,
    "integrator.py:108:17-108:24:binop:Mult->Div#0": CAP_READING,
    "integrator.py:113:35-113:56:binop:Mult->Div#0": CAP_READING,
    "integrator.py:286:44-286:52:compare:Gt->GtE#0": (
        "equivalent", "transmit kt >= 0: rays of kt = 0 get weight 0 and add +0 (tested)"),
    "shadows.py:134:42-134:43:constant:1->2#0": (
        "equivalent", "reshape(-2): the same flattening (tested)"),
    "shadows.py:210:67-210:77:binop:Mult->Div#0": (
        "equivalent", "a far wider _light_side margin: every hit straddles, the per-ray side "
        "rule (tested)"),
    "media.py:41:20-41:29:compare:Gt->GtE#0": (
        "equivalent", "top reads row 0 at depth 0: rows at and beyond the depth hold -1, air "
        "(tested)"),
    "media.py:56:36-56:55:compare:Lt->LtE#0": (
        "equivalent", "remove looks at row `depth`, which holds -1 (tested)"),
    "lights/base.py:135:15-135:16:constant:1->2#0": (
        "equivalent", "two shadow rays per point for one-point lights: one lit origin per hit, "
        "the same point; other tiles (tested)"),
    "lights/point.py:25:70-25:73:constant:0.0->1.0#0": (
        "equivalent", "a constructor default every from_table call overrides (tested)"),
    "lights/spot.py:59:61-59:65:constant:True->False#0": (
        "equivalent", "a constructor default every from_table call overrides (tested)"),
    "integrator.py:114:14-114:54:binop:Add->Sub#0": CAP_READING,  # ray_cap 1024
    "media.py:143:44-143:47:constant:4.0->5.0#0": (
        "accuracy", "the touching probe 5 offsets past the face, not 4 (tested: roundings)"),
    "lights/area.py:194:66-194:67:constant:1->2#0": (
        "accuracy", "a tube's default grid [16, 2]: axis2 is 0, both rows the same points "
        "weighted ½ (tested: roundings)"),
    "lights/area.py:211:39-211:43:constant:True->False#0": (
        "validation", "a zero window axis1 passes its own test and is rejected as parallel to "
        "axis2: the same scenes load, another message (tested)"),
    "lights/spot.py:79:58-79:61:constant:0.0->1.0#0": (
        "validation", "a POV-Ray spot falloff below 1 degree rejected (tested)"),
    "lights/attenuation.py:18:7-18:13:call:any->all#0": (
        "validation", "one out-of-range attenuation coefficient accepted (tested)"),
    # the held-out 80 (241st-320th), run once on the sixth round's suite; read after the
    # run, tested in test_mutation_render_equivalences_r6.py
    "integrator.py:108:17-108:18:constant:1->2#0": CAP_READING,
    "integrator.py:112:12-112:13:constant:1->2#0": CAP_READING,
    "integrator.py:111:33-111:69:unary:Not->drop#0": CAP_READING,
    "integrator.py:86:15-86:46:compare:Lt->LtE#0": CAP_READING,
    "integrator.py:187:11-187:29:compare:Lt->LtE#0": (
        "equivalent", "the background pass also when every ray hits: it adds nothing (tested)"),
    "shadows.py:139:12-139:45:augassign:Add->Sub#0": (
        "equivalent", "a RenderStats counter only (tested)"),
    "integrator.py:319:8-319:39:augassign:Add->Sub#0": (
        "equivalent", "a RenderStats counter only (tested)"),
    "shadows.py:54:44-54:45:constant:1->2#0": (
        "equivalent", "culling side 2 for 1: every use is a sign test (tested)"),
    "shadows.py:52:71-52:74:constant:0.0->1.0#0": (
        "equivalent", "culling only for lights wider than 1: culling skips only rays that "
        "meet nothing (tested)"),
    "lights/base.py:81:48-81:59:compare:Eq->NotEq#0": (
        "equivalent", "one_ray_each's length test: the general path, the same bits (tested)"),
    "media.py:47:31-47:45:compare:Lt->LtE#0": (
        "equivalent", "on_stack reads row `depth`, which holds -1 (tested)"),
    "media.py:118:60-118:61:constant:0->1#0": (
        "equivalent", "grow's floor of one row: stacks have 8 (tested)"),
    "lights/spot.py:58:76-58:79:constant:0.0->1.0#0": (
        "equivalent", "a constructor default every from_table call overrides (tested)"),
    "lights/spot.py:57:79-57:83:constant:60.0->61.0#0": (
        "equivalent", "a constructor default every from_table call overrides (tested)"),
    "integrator.py:65:38-65:55:binop:BitOr->BitAnd#0": (
        "equivalent", "| -> & in an annotation: never evaluated (tested)"),
    "shadows.py:39:21-39:38:binop:BitOr->BitAnd#0": (
        "equivalent", "| -> & in an annotation: never evaluated (tested)"),
    "integrator.py:218:41-218:58:binop:BitOr->BitAnd#0": (
        "equivalent", "| -> & in an annotation: never evaluated (tested)"),
    "image.py:96:26-96:36:binop:BitOr->BitAnd#0": (
        "equivalent", "| -> & in an annotation: never evaluated (tested)"),
    "shadows.py:37:20-37:50:binop:BitOr->BitAnd#0": (
        "equivalent", "| -> & in an annotation: never evaluated (tested)"),
    "lights/spot.py:78:65-78:69:constant:90.0->91.0#0": (
        "validation", "a POV-Ray spot radius up to 91 degrees passes its own test, but "
        "falloff >= radius > 90 is rejected: the same scenes load, another message (tested)"),
    # the second fresh held-out 80 (321st-400th): bit for bit on the r6 test file's scenes,
    # readings by line (tested: test_mutation_render_equivalences_r6.py)
    "integrator.py:40:13-40:16:constant:0.5->1.5#0": (
        "equivalent", "SPEC_DENSE 1.5: highlights by gathering, the same bits (tested)"),
    "integrator.py:88:15-88:40:compare:LtE->Lt#0": CAP_READING,
    "integrator.py:88:39-88:40:constant:2->3#0": CAP_READING,
    "integrator.py:108:17-108:44:binop:Add->Sub#0": CAP_READING,
    "integrator.py:114:19-114:36:binop:Add->Sub#0": CAP_READING,
    "integrator.py:115:32-115:33:constant:4->5#0": CAP_READING,
    "integrator.py:187:11-187:44:boolop:And->Or#0": (
        "equivalent", "the background pass also with a black background: it adds 0 (tested)"),
    "integrator.py:366:47-366:63:compare:Lt->LtE#0": (
        "equivalent", "_power_uniform also for n = 0: x^0 = 1 either way (tested)"),
    "shadows.py:86:23-86:28:binop:Mult->Div#0": (
        "equivalent", "the every-sample-lit fast path skipped: the general path (tested)"),
    "shadows.py:94:54-94:72:binop:Mult->Div#0": (
        "equivalent", "the tiled cache rebuilt more often (tested)"),
    "shadows.py:141:40-141:43:constant:1.0->2.0#0": (
        "equivalent", "the weighted-visibility path for unit weights too: the same sums (tested)"),
    "shadows.py:159:22-159:23:constant:2->1#0": (
        "equivalent", "_origins: offsets computed per ray instead of once (tested)"),
    "shadows.py:190:7-190:31:compare:Lt->LtE#0": (
        "equivalent", "_scatter widens a one-row transmittance also when the rows match (tested)"),
    "media.py:27:15-27:16:constant:8->9#0": (
        "equivalent", "medium stacks start with 9 rows (tested)"),
    "media.py:136:25-136:26:constant:2->1#0": (
        "equivalent", "the touching test with one transparent solid: it finds none (tested)"),
    "image.py:30:18-30:19:constant:1->2#0": (
        "equivalent", "PNG compression level 2: the same decoded values (tested)"),
    "lights/area.py:34:89-34:92:constant:0.0->1.0#0": (
        "equivalent", "an AreaLight constructor default every from_table call overrides (tested)"),
    "lights/area.py:35:25-35:29:constant:True->False#0": (
        "equivalent", "an AreaLight constructor default every from_table call overrides (tested)"),
    "lights/area.py:141:12-141:13:constant:0->1#0": (
        "equivalent", "n for the grid strategy is never read (tested)"),
    "lights/base.py:135:44-135:45:constant:0->1#0": (
        "equivalent", "shadow_rays_per_point 1 for unshadowed lights: batch sizes only (tested)"),
    "lights/spot.py:58:46-58:50:constant:30.0->31.0#0": (
        "equivalent", "a SpotLight constructor default every from_table call overrides (tested)"),
    "lights/spot.py:59:37-59:40:constant:1.0->2.0#0": (
        "equivalent", "a SpotLight constructor default every from_table call overrides (tested)"),
    "lights/spot.py:59:42-59:45:constant:0.0->1.0#0": (
        "equivalent", "a SpotLight constructor default every from_table call overrides (tested)"),
    "shadows.py:69:62-69:79:binop:BitOr->BitAnd#0": (
        "equivalent", "| -> & in an annotation: never evaluated (tested)"),
    "shadows.py:146:32-146:49:binop:BitOr->BitAnd#0": (
        "equivalent", "| -> & in an annotation: never evaluated (tested)"),
    "lights/base.py:85:54-85:71:binop:BitOr->BitAnd#0": (
        "equivalent", "| -> & in an annotation: never evaluated (tested)"),
    "shadows.py:209:53-209:67:dropcall:abs(x)->x#0": (
        "accuracy", "_light_side's scale without abs: a narrower margin for negative "
        "coordinates; no scene changes (tested)"),
    "lights/area.py:47:72-47:82:binop:Add->Sub#0": (
        "accuracy", "the light's bounding radius × (1 − 1e-9): a safety margin; no scene "
        "changes (tested)"),
    "lights/point.py:17:34-17:37:constant:1.0->2.0#0": (
        "accuracy", "toward() divides by 2 where d = 0: a light exactly at the hit; no "
        "scene changes (tested)"),
    "lights/area.py:175:59-175:63:constant:True->False#0": (
        "validation", "a sphere light of radius 0 accepted"),
    "lights/area.py:213:47-213:94:binop:Mult->Div#0": (
        "validation", "window axes within 1e-12 of parallel judged by another scale"),
    "lights/attenuation.py:13:61-13:65:constant:True->False#0": (
        "validation", "the sign rule, implied by the range rule (a negative coefficient is "
        "nonzero and below 1e-12): the same scenes load, only the refusal's wording changes"),
    "lights/spot.py:75:62-75:65:constant:1.0->2.0#0": (
        "validation", "a chapter spot c_max up to 2 accepted"),
    "lights/spot.py:79:67-79:71:constant:90.0->91.0#0": (
        "validation", "a POV-Ray spot falloff up to 91 degrees accepted"),
    # the third fresh held-out 80 (401st-480th), read after the run
    # (tests/benchmarks/test_mutation_render_equivalences_r7.py)
    "integrator.py:106:16-106:17:constant:0->1#0": CAP_READING,
    "integrator.py:110:66-110:67:constant:1->2#0": CAP_READING,
    "integrator.py:113:44-113:55:binop:Add->Sub#0": CAP_READING,
    "integrator.py:134:30-134:49:compare:Eq->NotEq#0": ("equivalent", "numpy warnings only"),
    "integrator.py:229:8-229:40:augassign:Add->Sub#0": ("equivalent", "a stats counter"),
    "integrator.py:366:47-366:48:constant:0->1#0": ("equivalent", "x ** 1 is x"),
    "lights/point.py:25:60-25:63:constant:1.0->2.0#0": (
        "equivalent", "constructor default; the loader passes the value it read"),
    "lights/spot.py:58:34-58:37:constant:0.0->1.0#0": (
        "equivalent", "constructor default; the loader passes the value it read"),
    "lights/spot.py:59:47-59:50:constant:0.0->1.0#0": (
        "equivalent", "constructor default; the loader passes the value it read"),
    "media.py:35:20-35:25:binop:Mult->Div#0": ("equivalent", "media stack capacity"),
    "shadows.py:159:11-159:40:compare:Gt->GtE#0": ("equivalent", "offsets once or per ray"),
    "shadows.py:159:22-159:23:constant:2->3#0": ("equivalent", "offsets once or per ray"),
    "shadows.py:177:19-177:32:compare:Eq->NotEq#0": (
        "equivalent", "all rays traced instead of the needed subset"),
    "integrator.py:179:36-179:53:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "integrator.py:279:65-279:83:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "shadows.py:145:29-145:46:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "image.py:59:64-59:69:constant:False->True#0": ("equivalent", "a copy: the same PNG bytes"),
    "lights/base.py:35:20-35:22:constant:16->17#0": (
        "accuracy", "light records of 17 points: other summation groups of a hit's light "
        "points (direct(), not the pixel sums); measured max |Δ| 3.3e-16 (5 of 144 images)"),
    "shadows.py:210:13-210:64:binop:Add->Sub#0": ("accuracy", "a roundoff-scale margin term"),
    "shadows.py:210:47-210:63:binop:Add->Sub#0": ("accuracy", "a roundoff-scale margin term"),
    "shadows.py:211:20-211:35:compare:Gt->GtE#0": ("accuracy", "equality: measure zero"),
    "lights/attenuation.py:17:23-17:42:compare:Lt->LtE#0": (
        "validation", "an attenuation coefficient of exactly 1e-12 rejected (legal)"),
    "integrator.py:288:25-288:28:constant:0.0->1.0#0": (
        "live", "TIR weight 1 when no ray of a generation transmits: kr + 1 (a tile "
        "without glass in a scene with glass)"),
    "lights/area.py:177:14-177:72:binop:Add->Sub#0": (
        "live", "sphere light points mirrored through the centre: the mirror spherical "
        "Fibonacci lattice"),
    "lights/area.py:194:62-194:64:constant:16->17#0": (
        "live", "a tube's grid default (undocumented) 17 x 1"),
    "lights/area.py:217:50-217:51:constant:8->9#0": (
        "live", "a window's grid default (undocumented) 9 x 8"),
    # seventh round (tests/benchmarks/test_mutation_render_pointsets_r7.py)
    "lights/area.py:196:47-196:48:constant:0->1#0": (
        "equivalent", "a sampled tube takes the unit-square set's other coordinate: a set of "
        "every documented strategy's family (the docs fix no coordinate)"),
    "lights/area.py:220:14-220:79:binop:Add->Sub#0": (
        "live", "a sampled window mirrored across axis2: valid for random and stratified, "
        "the mirror Fibonacci lattice (not a rotation of it) for fibonacci"),
    "lights/area.py:220:14-220:54:binop:Add->Sub#0": (
        "live", "a sampled window mirrored across axis1: valid for random and stratified, "
        "the mirror Fibonacci lattice (not a rotation of it) for fibonacci"),
    # eighth round: the fourth fresh held-out 80 (481st-560th), read after the run
    # (tests/benchmarks/test_mutation_render_equivalences_r8.py)
    "integrator.py:107:15-107:32:compare:Gt->GtE#0": CAP_READING,
    "integrator.py:108:27-108:44:binop:Mult->Div#0": CAP_READING,
    "integrator.py:111:75-111:76:constant:1->2#0": CAP_READING,
    "integrator.py:113:25-113:56:binop:Add->Sub#0": CAP_READING,
    "integrator.py:114:14-114:37:binop:Mult->Div#0": CAP_READING,
    "integrator.py:248:37-248:46:compare:Gt->GtE#0": (
        "equivalent", "dense or gathered highlight path: the same bits"),
    "integrator.py:257:23-257:46:compare:Gt->GtE#0": (
        "equivalent", "points of factor 0 counted lit: their terms are +0"),
    "integrator.py:331:54-331:55:constant:1->2#0": (
        "equivalent", "reshape(3, -2): a negative size is the one inferred"),
    "lights/area.py:34:84-34:87:constant:0.0->1.0#0": (
        "equivalent", "constructor default; the loader passes the value it read"),
    "lights/area.py:47:72-47:75:constant:1.0->2.0#0": ("equivalent", "a larger culling sphere"),
    "lights/spot.py:124:30-124:33:constant:0.0->1.0#0": ("equivalent", "a larger culling sphere"),
    "lights/base.py:81:64-81:89:compare:Eq->NotEq#0": ("equivalent", "a fast path's test"),
    "lights/base.py:82:64-82:67:constant:1.0->2.0#0": ("equivalent", "a fast path's test"),
    "media.py:84:35-84:37:unary:USub->drop#0": (
        "equivalent", "stack rows beyond the depth: never read"),
    "shadows.py:48:76-48:77:constant:1->2#0": ("equivalent", "culling masks: the same rays"),
    "shadows.py:159:22-159:40:binop:Mult->Div#0": ("equivalent", "offsets once or per ray"),
    "shadows.py:211:68-211:69:constant:1->2#0": (
        "equivalent", "side code -2 for -1: every use is a sign test"),
    "lights/spot.py:43:11-43:24:compare:Gt->GtE#0": (
        "equivalent", "radius = falloff through the smoothstep: the same factor"),
    "lights/spot.py:41:7-41:18:compare:Gt->GtE#0": (
        "equivalent", "cos(radius) is never exactly 0 for a legal radius"),
    "image.py:101:19-101:29:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "integrator.py:335:36-335:53:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "shadows.py:37:25-37:42:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "shadows.py:123:24-123:41:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "shadows.py:209:19-209:28:dropcall:abs(x)->x#0": ("accuracy", "a roundoff-scale margin term"),
    "shadows.py:210:22-210:64:binop:Mult->Div#0": ("accuracy", "a roundoff-scale margin term"),
    "shadows.py:211:49-211:65:compare:Lt->LtE#0": ("accuracy", "equality: measure zero"),
    "integrator.py:224:15-224:53:compare:GtE->Gt#0": (
        "live", "a reflected weight equal to min_weight dropped: changes oracle_bounds_high "
        "(min_weight 1, kr 1) in 27 pixels, none judged"),
    "lights/point.py:17:24-17:29:compare:Gt->GtE#0": (
        "accuracy", "a hit at a point light's position: measure zero"),
    "lights/area.py:131:36-131:58:compare:NotEq->Eq#0": (
        "validation", "seed-naive refused on spheres (legal), allowed on tubes and windows"),
    "lights/area.py:143:41-143:42:constant:1->2#0": (
        "validation", "samples = 1 refused (legal: the range's lower end)"),
    "lights/area.py:157:68-157:75:binop:Mult->Div#0": (
        "validation", "a refusal's message: the same scenes load"),
    "lights/area.py:213:47-213:73:binop:Mult->Div#0": (
        "validation", "nearly parallel window axes accepted"),
    "lights/attenuation.py:13:78-13:83:constant:False->True#0": (
        "validation", "the magnitude rule, implied by the range: the same scenes load"),
    "lights/attenuation.py:17:22-17:67:binop:BitOr->BitAnd#0": (
        "validation", "out-of-range attenuation coefficients accepted"),
    "integrator.py:202:32-202:82:binop:Mult->Div#0": (
        "live", "the caustic term divided by the weight: unreached by the render group "
        "until the thirteenth round; killed since by render_mirror_weight's caustic case"),
    "media.py:116:30-116:47:binop:BitAnd->BitOr#0": (
        "live", "open shapes (and leaving rays) pushed on the media stack: a pane of "
        "ior != 1 in front of a solid would refract it"),
    "image.py:57:32-57:33:constant:0->1#0": (
        "live", "PNG row blocks counted from the width: a PNG taller than its width + 64 "
        "loses rows"),
    "lights/area.py:217:53-217:54:constant:8->9#0": (
        "live", "a window's grid default 8 x 9: no check's occluder edge runs across axis2"),
    # the whole-set census (tenth round): its untriaged survivors, read in the eleventh
    # round; the fifth fresh set's readings (ninth round) among them. Every equivalent and
    # accuracy-only one rendered the group's 137 images bit for bit (docs/render-checks.md)
    "shadows.py:38:27-38:44:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "shadows.py:60:21-60:38:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "shadows.py:98:77-98:94:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "shadows.py:172:66-172:83:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "shadows.py:180:56-180:73:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "image.py:86:21-86:31:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "image.py:91:22-91:32:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "lights/base.py:128:24-128:55:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "shadows.py:52:59-52:74:compare:Gt->GtE#0": (
        "equivalent", "culling for lights of radius 0 too: culling never changes a pixel "
        "(as a larger culling sphere)"),
    "shadows.py:54:40-54:41:constant:1->2#0": (
        "equivalent", "culling side 2 for +1: every use is a sign test"),
    "shadows.py:64:38-64:78:call:all->any#0": (
        "equivalent", "every occluder mask is an array (planes give theirs, every other "
        "shape is bounded): all and any agree on a non-empty list, and a world without "
        "shapes has no hits"),
    "shadows.py:76:11-76:51:boolop:Or->And#0": (
        "equivalent", "a shadowless record traces no target (None either way), and a world "
        "without shapes has no hits"),
    "shadows.py:81:11-81:29:compare:Lt->LtE#0": (
        "equivalent", "gathering every sample's hit: the same indices"),
    "shadows.py:116:17-116:45:compare:Lt->LtE#0": (
        "equivalent", "a visibility widened to three equal rows: the same value per channel"),
    "shadows.py:133:83-133:84:constant:1->2#0": ("equivalent", "reshape -1 -> -2: the rest"),
    "shadows.py:141:35-141:43:compare:Eq->NotEq#0": (
        "equivalent", "a scalar shadow weight is always 1: x 1.0 is exact"),
    "shadows.py:210:32-210:42:binop:Mult->Div#0": (
        "equivalent", "_light_side margin ~1e17: every hit straddles, the per-ray side rule"),
    "shadows.py:210:32-210:36:constant:64.0->65.0#0": (
        "equivalent", "max(1e-9, 65 eps) is 1e-9 in float64, as max(1e-9, 64 eps): the same "
        "margin (a wider one in float32: more straddling hits, the per-ray rule)"),
    "shadows.py:210:13-210:85:binop:Add->Sub#0": ("accuracy", "a roundoff-scale margin term"),
    "shadows.py:136:69-136:94:binop:Mult->Div#0": (
        "accuracy", "the shadow ray ends 2e-9 d past the light, not before it: an occluder "
        "within that of the light"),
    "media.py:36:43-36:50:binop:Sub->Add#0": (
        "equivalent", "grow adds more rows than asked: rows at or above a ray's depth are "
        "never read"),
    "media.py:36:69-36:71:unary:USub->drop#0": (
        "equivalent", "new stack rows filled with 1, not -1: never read before written"),
    "media.py:36:70-36:71:constant:1->2#0": (
        "equivalent", "new stack rows filled with -2: never read before written"),
    "media.py:63:31-63:33:unary:USub->drop#0": (
        "equivalent", "the freed top row marked 1, not -1: at or above the new depth, never "
        "read before written"),
    "media.py:151:58-151:59:constant:1->2#0": ("equivalent", "one more stack row, never read"),
    "image.py:50:26-50:29:constant:1.0->2.0#0": (
        "equivalent", "sRGB of values up to 2: every caller passes values in [0, 1] or "
        "quantizes with a clip to [0, 1], and sRGB(x >= 1) rounds to code 255 as sRGB(1)"),
    "image.py:41:42-41:44:constant:16->17#0": (
        "live", "quantize's default width: only the POV-Ray golden comparison calls it "
        "without bits (out of the render killer's scope)"),
    "lights/area.py:34:79-34:82:constant:1.0->2.0#0": (
        "equivalent", "an AreaLight constructor default every from_table call overrides"),
    "lights/area.py:43:52-43:53:constant:4->5#0": (
        "live", "the grid tuple with its weights: read only by the POV-Ray export, which "
        "then fails (out of the render killer's scope)"),
    "lights/area.py:47:47-47:65:binop:Sub->Add#0": (
        "live", "a culling sphere of radius max |p + mean|: holds every point unless the "
        "light's mean is within its radius of the origin and its points are lopsided"),
    "lights/area.py:59:56-59:57:constant:0->1#0": (
        "equivalent", "shadow_rays_per_point 1 for shadowless area lights: batch sizes only"),
    "lights/area.py:152:8-153:94:boolop:Or->And#0": (
        "validation", "a malformed grid accepted unless every test fails"),
    "lights/area.py:153:19-153:94:call:all->any#0": (
        "validation", "a grid with one bad entry accepted"),
    "lights/area.py:153:23-153:80:boolop:And->Or#0": (
        "validation", "grid entries that are bools or below 1 accepted"),
    "lights/area.py:156:7-156:14:binop:Mult->Div#0": (
        "validation", "a grid of over MAX_LIGHT_POINTS points accepted (n1 / n2 is smaller)"),
    "lights/base.py:82:49-82:67:compare:Eq->NotEq#0": (
        "equivalent", "one_ray_each false for unit weights, and no scalar weight is other "
        "than 1: the general path, the same bits"),
    "lights/base.py:102:26-102:30:constant:True->False#0": (
        "equivalent", "a class default every light's constructor overrides"),
    "lights/directional.py:17:20-17:25:constant:1000000.0->1000001.0#0": (
        "live", "POV-Ray's parallel-light distance: read only by the POV-Ray export (out "
        "of the render killer's scope)"),
    "lights/point.py:25:65-25:68:constant:0.0->1.0#0": (
        "equivalent", "a constructor default every from_table call overrides"),
    "lights/spot.py:30:20-30:37:compare:GtE->Gt#0": (
        "accuracy", "a chapter spot's cone edge cos = cos(θ/2) exactly goes dark: a set of "
        "measure zero"),
    "lights/spot.py:37:29-37:32:constant:0.0->1.0#0": (
        "equivalent", "cos α <= 0 set to 1, then zeroed by the last where"),
    "lights/spot.py:48:41-48:50:compare:Lt->LtE#0": (
        "equivalent", "c = cos falloff: the smoothstep is 0 there too"),
    "lights/spot.py:58:60-58:64:constant:45.0->46.0#0": (
        "equivalent", "a constructor default: from_table passes falloff for a POV-Ray "
        "spot, and a chapter spot never reads it"),
    # integrator.py's survivors in the lead's run as of 12:25 UTC (eleventh round; each
    # measured on the group's 137 images and the six new scenes)
    "integrator.py:86:45-86:46:constant:2->3#0": CAP_READING,  # a one-pixel split at a third
    "integrator.py:96:68-96:73:constant:False->True#0": (
        "equivalent", "ray_cap's default tree = True: batch sizes only"),
    "integrator.py:108:21-108:24:constant:240->241#0": CAP_READING,
    "integrator.py:108:32-108:43:binop:Add->Sub#0": CAP_READING,
    "integrator.py:108:32-108:35:constant:120->121#0": CAP_READING,
    "integrator.py:110:35-110:67:boolop:Or->And#0": CAP_READING,  # budget, one-ray lights
    "integrator.py:112:17-112:22:compare:Gt->GtE#0": CAP_READING,  # budget, one-ray lights
    "integrator.py:113:35-113:40:binop:Mult->Div#0": CAP_READING,
    "integrator.py:114:19-114:21:constant:30->31#0": CAP_READING,
    "integrator.py:152:49-152:50:constant:1->2#0": (
        "equivalent", "the camera's stacks from its first column: contains(...)[0]"),
    "integrator.py:154:52-154:57:constant:False->True#0": (
        "equivalent", "the camera directions copied: the same values"),
    "integrator.py:163:8-163:37:augassign:Add->Sub#0": ("equivalent", "a stats counter"),
    "integrator.py:169:15-169:37:compare:Gt->GtE#0": CAP_READING,
    "integrator.py:208:11-208:90:boolop:Or->And#0": (
        "equivalent", "the early exit's cases reach the same None: no ray can recurse, so "
        "every child weight is 0; no reflection or transmission in the scene, so every kr "
        "is 0 and transmit is off"),
    "integrator.py:202:22-202:82:binop:Add->Sub#0": (
        "live", "the caustic term subtracted: unreached by the render group (the "
        "caustics group's checks), as 81"),
    # the fifth fresh set's integrator readings (ninth round), and two more of the census
    "integrator.py:251:16-251:51:compare:GtE->Gt#0": (
        "equivalent", "dense or gathered highlight path: the same bits"),
    "integrator.py:257:51-257:67:compare:Gt->GtE#0": (
        "equivalent", "points of factor 0 counted lit: their terms are +0"),
    "integrator.py:355:17-355:18:constant:0->1#0": (
        "equivalent", "a one-element exponent array to _power_uniform, as the loop would; "
        "an empty one never reaches _power"),
    "integrator.py:279:46-279:63:binop:BitOr->BitAnd#0": ("equivalent", "annotation"),
    "integrator.py:366:47-366:63:compare:LtE->Lt#1": (
        "accuracy", "exponent 4096 by pow, not squaring: roundings"),
    "integrator.py:366:59-366:63:constant:4096->4097#0": (
        "accuracy", "exponent 4097 by squaring, not pow: roundings"),
}

#: pixel_sums.py's survivors of the render killer argued one by one (thirteenth round, third
#: part): an exact equivalence proved, or a change of roundings only, each with its reason;
#: the live ones with the input that shows them and the unit tests' verdict
#: (docs/render-checks.md; tested by tests/benchmarks/test_mutation_render_argued.py). Its
#: equivalent and accuracy rows become verdicts unless one is written by hand above.
ARGUED_FILE = ROOT / "docs" / "data" / "mutation-render-argued.jsonl"
mutation.add_verdicts(VERDICTS, ARGUED_FILE, "mutation_render.py", mutation._argued_row)


def enumerate_mutants() -> list[Mutant]:
    """Every distinct mutation point of :data:`PROFILE`, stable order, numbered."""
    return mutation.enumerate_mutants(PROFILE)


def stratified(mutants: list[Mutant], total: int, seed: int) -> list[Mutant]:
    """``total`` distinct mutants, each file's share proportional to its points (at
    least one)."""
    return mutation.stratified_sample(mutants, total, seed, PACKAGE, minimum=1)


def executed_lines() -> dict[str, set[int]]:
    """Lines of the targets executed by one in-process run of the render group."""
    from optics_checks import run_checks
    from optics_checks.adapters.reference import ReferenceAdapter

    files = {str((PACKAGE / rel).resolve()): rel for rel in TARGETS}
    hit: dict[str, set[int]] = {rel: set() for rel in TARGETS}

    def tracer(frame, event, arg):
        rel = files.get(frame.f_code.co_filename)
        if rel is None:
            return None
        if event == "line":
            hit[rel].add(frame.f_lineno)
        return tracer

    sys.settrace(tracer)
    try:
        results = run_checks(ReferenceAdapter(), ["render"])
    finally:
        sys.settrace(None)
    bad = [r.name for r in results if not r.ok]
    if bad:
        raise RuntimeError(f"the unmutated reference fails {bad}")
    return hit


def reached(m: Mutant, lines: dict[str, set[int]]) -> bool:
    """Whether the statement holding the mutation point executes (its first line, or any
    line of a multi-line expression starting there)."""
    return m.line in lines.get(m.file, set())


def verdict_of(r: dict, equivalent: frozenset[int] | set[int] = frozenset(),
               accuracy: frozenset[int] = frozenset(),
               validation: frozenset[int] = frozenset()) -> tuple[str, str]:
    """(class, reason) of a result row: "" for a killed mutant; a survivor is classified
    by the ids given (``--equivalent``, ``--accuracy``, ``--validation``), else by
    :data:`VERDICTS`, else live."""
    if not mutation.survived(r):
        return "", ""
    for ids, cls in ((equivalent, "equivalent"), (accuracy, "accuracy"),
                     (validation, "validation")):
        if r["id"] in ids:
            return cls, VERDICTS.get(r.get("key", ""), (cls, "given on the command line"))[1]
    return VERDICTS.get(r.get("key", ""), ("live", ""))


def score(results: list[dict], equivalent: frozenset[int] | set[int] = frozenset(),
          accuracy: frozenset[int] = frozenset(), validation: frozenset[int] = frozenset()
          ) -> dict:
    """The engine's score with each survivor classified by :func:`verdict_of`: equivalent
    ones leave the denominator; accuracy-only, validation and live ones stay in it.
    ``non_equivalent`` is the denominator, and the score is None (valid JSON) when that is
    0; ``without_validation`` is the same score with the validation mutants left out (a
    labelled second number, not the score)."""
    rows = [{**r, "verdict": verdict_of(r, equivalent, accuracy, validation)[0]}
            for r in results]
    sc = mutation.score(rows)
    rest = mutation.score([r for r in rows if r["verdict"] != "validation"])
    return {**sc, "score": sc["score"] if sc["denominator"] else None,
            "non_equivalent": sc["denominator"],
            "validation": sum(r["verdict"] == "validation" for r in rows),
            "without_validation": {
                "killed": rest["killed"], "non_equivalent": rest["denominator"],
                "score": rest["score"] if rest["denominator"] else None,
                "ci95": rest["ci95"]}}


def merge(paths: list[str]) -> list[dict]:
    """The rows of several runs over the same mutants (``.json`` files of this script or
    their ``.jsonl``), one per mutant key: killed when any run killed it (each killer is
    part of the render group, so a kill by any is a kill by the group), its seconds and
    the killing checks from that run; a survivor must survive every run. Stale rows and
    those of retired mutants are left out (:func:`merge_split` returns them)."""
    return merge_split(paths)[0]


def merge_split(paths: list[str]) -> tuple[list[dict], dict[str, dict], dict[str, dict],
                                           dict[str, dict]]:
    """:func:`merge`, and the stale, retired and unknown rows apart
    (:func:`benchmarks.mutation_ids.split_rows`)."""
    current, stale, retired, unknown = mutation_ids.split_rows(
        (mutation.load_rows(p) for p in paths), PROFILE)  # a torn last line dropped
    rows: dict[str, dict] = {}
    for r in current:
        old = rows.get(r["key"])
        if old is None or (mutation.survived(old) and not mutation.survived(r)):
            rows[r["key"]] = r
    return sorted(rows.values(), key=lambda r: r["id"]), stale, retired, unknown


def _judge(work: Path, m: Mutant, timeout: float, killer: tuple[str, ...] = KILLER
           ) -> tuple[str, float, list[str], float]:
    """(status, seconds, failing checks, CPU-seconds) of ``killer`` on mutant ``m``."""
    target = work / PACKAGE.name / m.file
    original = target.read_text(encoding="utf-8")
    target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
    try:
        return mutation.run_killer_cpu(work, timeout, killer)
    finally:
        target.write_text(original, encoding="utf-8")


#: The child of :func:`measure`: the render group on a reference adapter that saves every
#: image it renders (``render``: the linear float image), named by the scene text and size.
_RECORDER = """
import hashlib, sys
from pathlib import Path
import numpy as np
from optics_checks import run_checks
from optics_checks.adapters.reference import ReferenceAdapter
out = Path(sys.argv[1])
class Recording(ReferenceAdapter):
    def render(self, scene_path, width, height):
        img = super().render(scene_path, width, height)
        key = hashlib.sha256(Path(scene_path).read_bytes() + f"|{width}x{height}".encode())
        np.save(out / f"{key.hexdigest()[:24]}.npy", img)
        return img
bad = [r.name for r in run_checks(Recording(), ["render"], timeout=None) if not r.ok]
print(" ".join(bad))
"""


def _record(work: Path, out: Path) -> list[str]:
    """Run the render group on the tracer copy in ``work``, saving its images in ``out``;
    the checks that did not pass."""
    import os
    import subprocess

    out.mkdir(parents=True)
    env = dict(os.environ, PYTHONPATH=str(work), PYTHONDONTWRITEBYTECODE="1")
    proc = subprocess.run([sys.executable, "-c", _RECORDER, str(out)], env=env, cwd=work,
                          capture_output=True, text=True, check=True)
    return proc.stdout.split()


def compare_recordings(ref: Path, got: Path) -> dict:
    """Two :func:`_record` directories side by side: how many images both hold, those only
    one holds, the names of the images that differ (in shape or in any bit), and the
    largest difference, absolute and relative to the reference image's largest value
    (``inf`` for a shape change)."""
    import numpy as np

    a_files = {p.name: p for p in ref.glob("*.npy")}
    b_files = {p.name: p for p in got.glob("*.npy")}
    worst_abs = worst_rel = 0.0
    differ = []
    for name in sorted(a_files.keys() & b_files.keys()):
        a, b = np.load(a_files[name]), np.load(b_files[name])
        if a.shape != b.shape:
            differ.append(name)
            worst_abs = worst_rel = float("inf")
            continue
        d = float(np.max(np.abs(a - b), initial=0.0))
        if d > 0:
            differ.append(name)
        worst_abs = max(worst_abs, d)
        worst_rel = max(worst_rel, d / max(float(np.max(np.abs(a), initial=0.0)), 1e-300))
    return {"images": len(a_files.keys() & b_files.keys()),
            "only_reference": len(a_files.keys() - b_files.keys()),
            "only_mutant": len(b_files.keys() - a_files.keys()), "differ": differ,
            "max_abs": worst_abs, "max_rel": worst_rel}


def measure(m: Mutant) -> dict:
    """The size of an accuracy-only mutant: over every image the render group renders
    (through ``render``), the largest difference between the mutant and the unmutated
    tracer, absolute and relative to the image's largest value, and how many images
    differ at all."""
    with tempfile.TemporaryDirectory(prefix="mutation_render_measure_") as tmp:
        work = mutation._workdir(PROFILE, Path(tmp) / "w0")
        failing_ref = _record(work, Path(tmp) / "ref")
        target = work / PACKAGE.name / m.file
        target.write_text(mutation.mutated_source(m, PACKAGE), encoding="utf-8")
        failing = _record(work, Path(tmp) / "mut")
        cmp = compare_recordings(Path(tmp) / "ref", Path(tmp) / "mut")
        return {"id": m.id, "key": m.key(), **cmp, "differ": len(cmp["differ"]),
                "failing_reference": failing_ref, "failing_mutant": failing}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=80)
    ap.add_argument("--seed", type=int, default=23)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--ids", help="comma-separated mutant ids (overrides --max)")
    ap.add_argument("--equivalent", default="", help="ids argued equivalent")
    ap.add_argument("--accuracy", default="",
                    help="ids argued accuracy-only (a change of roundings only)")
    ap.add_argument("--validation", default="",
                    help="ids argued input validation (a forbidden scene accepted)")
    ap.add_argument("--merge", metavar="A.json,B.jsonl",
                    help="combine the rows of runs over the same mutants (killed when any "
                         "run killed it), print the score and exit; with --json, write them")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--json", metavar="FILE",
                    help="write the results to FILE (rewritten after every mutant) and append "
                         "each row to FILE + \"l\" (FILE.jsonl) as it comes")
    ap.add_argument("--measure", action="store_true",
                    help="for each --ids mutant (accuracy-only), print the largest difference "
                         "from the unmutated tracer over every image the render group renders")
    ap.add_argument("--checks", metavar="NAMES",
                    help="a killer of only these checks (comma-separated, as --only takes "
                         "them): the delta run of checks added since a whole run")
    ap.add_argument("--full", action="store_true",
                    help="judge with the whole `optics-checks run` (every failing check named) "
                         "instead of stopping at the first failing check")
    ap.add_argument("--tests", metavar="FILES",
                    help="judge with these self-contained pytest files (comma-separated; "
                         "copied beside the mutated tracer, run with --hypothesis-seed=0) "
                         "instead of the render group: a second killer for the survivors of "
                         "a kernel no render scene drives through all its paths "
                         "(pixel_sums.py); its rows are not render rows, keep them apart")
    mutation.add_whole_set_options(ap)  # --select coverage replaces the reach run's unreached
    args = ap.parse_args(argv)
    if args.register:
        return mutation.register(PROFILE, "mutation_render.py")
    killer = FULL_KILLER if args.full else KILLER
    if args.checks:
        killer = (*mutation.KILLER, "--only", args.checks)
    tests = [Path(t.strip()).resolve() for t in (args.tests or "").split(",") if t.strip()]
    missing = [str(t) for t in tests if not t.is_file()]
    if missing:
        print(f"mutation_render.py: --tests: no such file: {missing[0]}", file=sys.stderr)
        return 2
    if tests:
        killer = UNIT_KILLER + tuple(f"{UNIT_DIR}/{t.name}" for t in tests)
    try:
        {int(i) for i in (args.ids or "").split(",") if i.strip()}  # checked here, used below
        equivalent = {int(i) for i in args.equivalent.split(",") if i.strip()}
        accuracy = frozenset(int(i) for i in args.accuracy.split(",") if i.strip())
        validation = frozenset(int(i) for i in args.validation.split(",") if i.strip())
    except ValueError:
        print("mutation_render.py: --ids and --equivalent must be integers, as must "
              "--accuracy and --validation", file=sys.stderr)
        return 2
    if args.merge:
        try:
            results, stale, retired, unknown = merge_split(
                [p.strip() for p in args.merge.split(",") if p.strip()])
        except (OSError, ValueError, KeyError) as e:
            print(f"mutation_render.py: --merge: {e}", file=sys.stderr)
            return 2
        _report(results, len(results), len(enumerate_mutants()), equivalent, accuracy,
                validation)
        mutation_ids.report_split(stale, retired, unknown, mutation.RERUN["render"])
        if args.by_file:  # the census of a whole-set run, by file
            mutation.print_strata([{**r, "verdict": verdict_of(
                r, equivalent, accuracy, validation)[0]} for r in results], PROFILE)
        if args.json:
            _write(args.json, len(enumerate_mutants()), results, equivalent, accuracy,
                   validation, {"stale": list(stale.values()),
                                "retired": list(retired.values())})
        return 0
    mutants = enumerate_mutants()
    try:
        chosen = mutation.chosen_by_ids_or_stale(args, mutants, PROFILE, "mutation_render.py")
    except SystemExit as e:
        return int(e.code or 0)
    if chosen is None:
        chosen = stratified(mutants, args.max, args.seed)
    if args.list:
        mutation.print_list(chosen, len(mutants))
        return 0
    if args.measure:
        rows = []
        for m in chosen:
            rows.append(measure(m))
            print(json.dumps(rows[-1]), flush=True)
        if args.json:
            Path(args.json).write_text(json.dumps(rows, indent=1), encoding="utf-8")
        return 0
    results = mutation.resumed(args.resume, chosen, "mutation_render.py", PROFILE)
    if results is None:
        return 2
    done = {r["key"] for r in results}
    selector = mutation.coverage_module().Selector(killer) if args.select == "coverage" \
        else None
    lines = executed_lines() if selector is None else {}
    # run in a seeded random order: any prefix of the run is a stratified-looking sample
    order = list(chosen)
    random.Random(args.seed + 1).shuffle(order)
    if args.by_file:
        order = mutation.file_order(chosen, chosen)
    order = [m for m in order if m.key() not in done]
    with tempfile.TemporaryDirectory(prefix="mutation_render_") as tmp:
        work = mutation._workdir(PROFILE, Path(tmp) / "w0")
        if tests:
            _unit_tests(work, tests)
            lines = None  # the render group's reach says nothing of these tests'
        status, secs, failing = mutation.run_killer(work, args.timeout, killer)
        print(f"baseline (unmutated copy): {status} in {secs:.1f} s", flush=True)
        if status != "survived":
            print(f"mutation_render.py: the unmutated tracer fails ({failing})", file=sys.stderr)
            return 2
        for m in order:
            sel = selector(m) if selector is not None else None
            row = {**dataclasses.asdict(m), "key": m.key(),
                   "reached": True if lines is None else
                   reached(m, lines) if sel is None else not sel.not_covered}
            if tests:
                row["killer"] = "tests: " + ",".join(t.name for t in tests)
            if sel is not None:
                row["selected"] = "all" if sel.checks is None else list(sel.checks)
            if sel is not None and sel.not_covered:
                row.update(status="not covered", seconds=0.0, cpu_seconds=0.0, killed_by=[])
            elif not row["reached"]:
                row.update(status="survived", seconds=0.0, killed_by=[], note="unreached")
            else:
                mk = killer if sel is None else mutation.coverage_module().restrict(killer, sel)
                status, secs, failing, cpu = _judge(work, m, args.timeout, mk)
                row.update(status=status, seconds=round(secs, 1), cpu_seconds=cpu,
                           killed_by=failing)
            results.append(row)
            print(f"{m.id:4d} {row['status']:8s} {row['seconds']:5.1f}s {m.file}:{m.line} "
                  f"{m.function} {m.kind} {m.before} -> {m.after}"
                  f"{'  (unreached)' if not row['reached'] else ''}  "
                  f"{' '.join(row['killed_by'][:4])}", flush=True)
            if args.json:  # after every mutant: a stopped run keeps its results
                with open(f"{args.json}l", "a", encoding="utf-8") as fh:  # FILE.jsonl
                    fh.write(json.dumps(row) + "\n")
                _write(args.json, len(mutants), results, equivalent, accuracy, validation)
    _report(results, len(chosen), len(mutants), equivalent, accuracy, validation)
    if args.json:
        _write(args.json, len(mutants), results, equivalent, accuracy, validation)
    return 0


#: ``--tests``: the files run from this directory of the work copy, under an ini of their
#: own (the project's ``pythonpath = ["tests", "."]`` would import the unmutated tracer).
UNIT_DIR = "unit_tests"
UNIT_KILLER = ("-m", "pytest", "-q", "-x", "-rf", "-p", "no:cacheprovider", "-p", "no:xdist",
               "--hypothesis-seed=0", "-c", f"{UNIT_DIR}/pytest.ini", "--rootdir", UNIT_DIR)


def _unit_tests(work: Path, tests: list[Path]) -> None:
    """Copy ``tests`` into ``work``/:data:`UNIT_DIR` with an ini that imports them by path
    (nothing put on sys.path but the work copy, via PYTHONPATH) and keeps warnings errors."""
    d = work / UNIT_DIR
    d.mkdir()
    (d / "pytest.ini").write_text("[pytest]\naddopts = --import-mode=importlib\n"
                                  "filterwarnings = error\n", encoding="utf-8")
    for t in tests:
        shutil.copy2(t, d / t.name)


def _report(results: list[dict], sampled: int, points: int, equivalent, accuracy,
            validation) -> None:
    summary = score(results, equivalent, accuracy, validation)
    reached_only = score([r for r in results if r.get("reached", True)], equivalent,
                         accuracy, validation)
    print(f"\n{sampled} sampled of {points} mutation points; all sampled: "
          f"{summary}; reached only: {reached_only}")
    for r in results:
        if mutation.survived(r):
            tag, reason = verdict_of(r, equivalent, accuracy, validation)
            print(f"  survived {r['id']} [{tag}]: {r['file']}:{r['line']} {r['function']} "
                  f"{r['kind']} {r['before']} -> {r['after']}"
                  f"{' (unreached)' if not r.get('reached', True) else ''}  {reason}")


def _write(path: str, points: int, results: list[dict], equivalent: set[int],
           accuracy: frozenset[int], validation: frozenset[int] = frozenset(),
           extra: dict | None = None) -> None:
    rows = [{**r, **dict(zip(("verdict", "reason"),
                             verdict_of(r, equivalent, accuracy, validation), strict=True))}
            for r in results]
    Path(path).write_text(json.dumps({
        "profile": PROFILE.name, "points": points,
        "summary": score(results, equivalent, accuracy, validation),
        "reached_summary": score([r for r in results if r.get("reached", True)], equivalent,
                                 accuracy, validation),
        "results": rows, **(extra or {})}, indent=1), encoding="utf-8")


if __name__ == "__main__":
    sys.exit(main())
