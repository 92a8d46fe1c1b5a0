"""benchmarks/render_coverage.py: the documented fields, their perturbation, and a cheap
subset of the field × check matrix (the whole matrix is docs/render-checks.md's)."""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path

import pytest

from benchmarks import mutation_render as mr
from benchmarks import render_coverage as rc
from optics_checks.adapters import reference_perturbed as rp

ROOT = Path(__file__).resolve().parents[2]


def test_fields_come_from_the_format_documentation():
    names = [rc.field_name(*f) for f in rc.documented_fields()]
    assert len(names) == len(set(names))
    for expected in ("camera.fov", "image.max_depth", "shading.filter", "materials.plasticity",
                     "materials.ior", "lights.point.attenuation[2]", "lights.spot.tightness",
                     "lights.window.grid", "lights.tube.shadows", "lights.sphere.seed"):
        assert expected in names
    # a row ending in "…" takes the rest of the row above: the tube and window lights'
    assert {"lights.tube.color", "lights.window.attenuation[0]"} <= set(names)
    assert "image.width" not in [rc.field_name(*f) for f in rc.image_fields()]


def test_a_new_documented_field_is_picked_up():
    text = ("## `[materials.NAME]`\n\n| key | default | meaning |\n|---|---|---|\n"
            "| `color` | x | y |\n| `sheen` | 0 | new |\n")
    assert ("materials", "sheen", None) in rc.documented_fields(text)


def test_an_escaped_pipe_does_not_end_a_cell():
    # the window row states its rule as \|axis1 × axis2\| ≤ …: the keys after it still count
    text = ("## `[[lights]]`\n\n| type | keys |\n|---|---|\n"
            "| `window` | `center`, `axis1` (refused if \\|axis1 × axis2\\| ≤ 1), `samples` |\n")
    assert [k for _, k, _ in rc.documented_fields(text)] == ["center", "axis1", "samples"]


@pytest.mark.parametrize(("key", "value", "delta", "gross", "expected"), [
    ("kr", 0.0, 0.01, False, 0.01),
    ("kd", 0.8, 0.01, False, 0.8 * 0.99),
    ("ior", 1.5, 0.01, False, 1.5 * 1.01),
    ("max_depth", 5, 0.5, True, 4),
    ("samples", 16, 0.5, True, 4),  # a quarter: more points only lower the noise
    ("filter", "object", 0.01, False, "surface"),
    ("shadows", True, 0.01, False, False),
    ("color", [1.0, 0.0, 0.5], 0.01, False, [0.99, 0.01, 0.495]),
])
def test_perturbation_rules(key, value, delta, gross, expected):
    got = rp.perturb_value(key, value, delta, gross)
    assert got == pytest.approx(expected) if not isinstance(expected, str | bool) else \
        got == expected


def test_a_field_left_out_is_perturbed_from_its_default():
    sc = {"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]}, "image": {},
          "materials": {"m": {"color": [1, 1, 1]}},
          "lights": [{"type": "spot", "position": [0, 0, 3], "direction": [0, 0, -1],
                      "profile": "povray"}]}
    assert rp.FieldPerturbed("materials", "n", 0.01).edit(sc)["materials"]["m"]["n"] == \
        pytest.approx(19.8)
    spot = rp.FieldPerturbed("lights.spot", "tightness", 0.01).edit(sc)["lights"][0]
    assert spot["tightness"] == 0.01
    # a chapter-profile field is not added to a POV-Ray-profile light
    assert "angle" not in rp.FieldPerturbed("lights.spot", "c_max", 0.01).edit(sc)["lights"][0]


def test_a_left_out_grid_is_perturbed_from_its_light_types_default():
    tube = {"type": "tube", "start": [0, 0, 3], "end": [1, 0, 3], "strategy": "grid"}
    window = {"type": "window", "center": [0, 0, 3], "axis1": [1, 0, 0], "axis2": [0, 1, 0],
              "strategy": "grid"}
    sampled = {**window, "strategy": "stratified"}
    sc = {"lights": [tube, window, sampled]}
    # docs/scene-format.md: a grid tube's grid is [16, 1], a grid window's [8, 8]
    assert rp.FieldPerturbed("lights.tube", "grid").edit(sc)["lights"][0]["grid"] == [17, 1]
    lights = rp.FieldPerturbed("lights.window", "grid", gross=True).edit(sc)["lights"]
    assert lights[1]["grid"] == [16, 16]
    assert "grid" not in lights[2]  # not added to a sampled light


#: The cheap subset run in the suite: fields only the shading-rule checks catch at 1 %.
SUBSET = [(("materials", "n", None), "render_highlight_lobe"),
          (("materials", "kt", None), "render_transmission_filter"),
          (("lights.ambient", "color", None), "render_ambient_lights"),
          (("lights.sphere", "radius", None), "render_area_light"),
          # samples + 1 (5 → 6): the Fibonacci tube's points, fitted to the image
          (("lights.tube", "samples", None), "render_area_light")]


@pytest.mark.parametrize(("field", "check"), SUBSET, ids=lambda x: str(x))
@pytest.mark.slow  # renders of perturbed scenes
def test_cheap_subset_is_caught(field, check):
    failed, errors = rc.caught_by(*field, 0.5 if field[1] == "radius" else 0.01,
                                  field[1] == "radius", {}, [check])
    assert failed == [check] and not errors


def test_published_matrix_covers_every_documented_field():
    """docs/render-checks.md holds the generated matrix: every documented image field
    is a row, and no row is uncovered."""
    text = (ROOT / "docs" / "render-checks.md").read_text(encoding="utf-8")
    block = text[text.index(rc.BEGIN):text.index(rc.END)]
    rows = dict(re.findall(r"^\| `([^`]+)` \| ([^|]+) \|", block, re.M))
    assert set(rows) == {rc.field_name(*f) for f in rc.image_fields()}
    uncovered = sorted(f for f, amount in rows.items() if "uncovered" in amount)
    assert uncovered == sorted(rc.KNOWN_UNCOVERED), uncovered


@pytest.mark.slow  # runs the render mutation profile
def test_mutation_profile_targets_and_sample():
    ms = mr.enumerate_mutants()
    files = {m.file for m in ms}
    assert {"integrator.py", "shadows.py", "media.py", "camera.py", "image.py",
            "lights/spot.py", "lights/area.py"} <= files
    assert not any(m.function in mr.EXCLUDED for m in ms)
    # the exclusion removes something: the lights' POV-Ray export is in the targets
    unfiltered = mr.mutation.enumerate_mutants(dataclasses.replace(mr.PROFILE,
                                                                   exclude=frozenset()))
    assert {m.function for m in unfiltered} >= mr.EXCLUDED
    assert len({m.id for m in ms}) == len(ms)  # registry ids (benchmarks/mutation_ids.py)
    assert len({m.key() for m in ms}) == len(ms)
    sample = mr.stratified(ms, 20, 1)
    assert len(sample) == 20 and {m.file for m in sample} == files  # every file drawn from
    assert sample == mr.stratified(ms, 20, 1)  # seeded
    srcs = [mr.mutation.mutated_source(m, mr.PACKAGE) for m in sample]
    assert len(set(srcs)) == len(srcs)  # distinct
    s = mr.score([{"id": 1, "status": "killed"}, {"id": 2, "status": "survived"},
                  {"id": 3, "status": "survived"}], {3})
    assert s["killed"] == 1 and s["non_equivalent"] == 2 and s["equivalent"] == 1
    assert s["ci95"][0] < 0.5 < s["ci95"][1]


def test_mutation_render_lists_and_rejects_bad_ids(capsys):
    assert mr.main(["--list", "--max", "12"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 13 and out[-1].startswith("12 of ")
    assert mr.main(["--ids", "x"]) == 2
    assert "--ids and --equivalent must be integers" in capsys.readouterr().err


def _row(field: str, smallest: str | None, by: list[str]) -> dict:
    return {"field": field, "by_amount": {smallest or "gross": by}, "errors": {},
            "smallest": smallest, "seconds": 0.0}


def test_write_docs_with_fields_splices_the_selected_rows(tmp_path, monkeypatch):
    """``--write-docs --fields F`` replaces F's row and keeps the others, in the full
    run's order; a field new to the table goes where the full run puts it."""
    order = [rc.field_name(*f) for f in rc.image_fields()]
    a, b, c = order[0], order[1], order[2]
    old = rc.table([_row(a, "0.1 %", ["render_x"]), _row(c, "1 %", ["render_y"])])
    doc = tmp_path / "render-checks.md"
    doc.write_text(f"before\n{rc.BEGIN}\n{old}\n{rc.END}\nafter\n", encoding="utf-8")
    monkeypatch.setattr(rc, "CHECKS_DOC", doc)
    log = tmp_path / "rows.jsonl"  # rows already done: nothing is rendered
    log.write_text("\n".join(json.dumps(r) for r in (
        _row(c, "0.1 %", ["render_z"]), _row(b, "gross", ["render_w"]))), encoding="utf-8")
    assert rc.main(["--fields", f"{c},{b}", "--from-log", str(log), "--write-docs"]) == 0
    text = doc.read_text(encoding="utf-8")
    assert text.startswith(f"before\n{rc.BEGIN}\n") and text.endswith(f"{rc.END}\nafter\n")
    block = text[text.index(rc.BEGIN):text.index(rc.END)]
    got = re.findall(r"^\| `([^`]+)` \| [^|]+ \| ([^|]*) \|", block, re.M)
    assert got == [(a, "`render_x`"), (b, "`render_w`"), (c, "`render_z`")]
    assert block.count("| field |") == 1
    # without --fields the whole table is the rows given
    rc.write_docs([_row(b, "1 %", ["render_v"])])
    block = doc.read_text(encoding="utf-8")
    assert re.findall(r"^\| `([^`]+)` \|", block, re.M) == [b]


def test_splice_refuses_a_row_outside_the_order():
    with pytest.raises(ValueError, match="not in the order"):
        rc.splice(rc.table([]), [_row("camera.nope", "1 %", ["render_x"])], ["camera.fov"])


@pytest.mark.parametrize("line,says", [("{not json", "line 2: not JSON"),
                                       ('["a list"]', "line 2: not a coverage row"),
                                       ('{"smallest": null}', "line 2: not a coverage row")])
def test_a_bad_log_line_is_one_line_and_status_2(tmp_path, capsys, line, says):
    """``--from-log`` reads docs/data/render-coverage.jsonl-style files: a bad line is named
    with its file and number, nothing is rendered or written."""
    log = tmp_path / "rows.jsonl"
    log.write_text(json.dumps(_row(rc.field_name(*rc.image_fields()[0]), "0.1 %", ["x"]))
                   + "\n" + line + "\n", encoding="utf-8")
    out = tmp_path / "out.json"
    assert rc.main(["--from-log", str(log), "--json", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{log}: {says}" in err
    assert not out.exists()


def test_json_never_replaces_the_log_it_reads(tmp_path, capsys):
    log = tmp_path / "rows.jsonl"
    text = json.dumps(_row(rc.field_name(*rc.image_fields()[0]), "0.1 %", ["x"])) + "\n"
    log.write_text(text, encoding="utf-8")
    assert rc.main(["--fields", rc.field_name(*rc.image_fields()[0]), "--from-log", str(log),
                    "--json", str(log)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--json" in err and "refusing" in err
    assert log.read_text(encoding="utf-8") == text
