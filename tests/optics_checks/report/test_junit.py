"""JUnit XML and the JSON record of a run, parsed and compared with the run itself."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

from optics_checks.cli import main
from optics_checks.results import RECORD_KEYS, RESULT_KEYS, SCHEMA, SCHEMA_VERSION


def _cases(path):
    root = ET.parse(path).getroot()
    assert root.tag == "testsuites"
    suite = root.find("testsuite")
    return root, suite, suite.findall("testcase")


def test_junit_counts_match_the_run(failing_run, passing_run):
    for run in (failing_run, passing_run):
        rec = run["record"]
        root, suite, cases = _cases(run["junit"])
        assert len(cases) == len(rec["results"]) == int(suite.get("tests"))
        failures = [c for c in cases if c.find("failure") is not None]
        errors = [c for c in cases if c.find("error") is not None]
        skips = [c for c in cases if c.find("skipped") is not None]
        assert len(failures) == rec["counts"]["failed"] == int(suite.get("failures"))
        assert len(errors) == rec["counts"]["error"] == int(suite.get("errors"))
        assert len(skips) == rec["counts"]["skipped"] == int(suite.get("skipped"))
        assert int(root.get("failures")) == rec["counts"]["failed"]
        assert [c.get("name") for c in cases] == [r["name"] for r in rec["results"]]
    assert failing_run["record"]["counts"]["failed"] >= 1


def test_junit_failure_carries_message_and_counterexample(failing_run):
    _, _, cases = _cases(failing_run["junit"])
    case = next(c for c in cases if c.get("name") == "render_shadow_filter_product")
    fail = case.find("failure")
    rec = next(r for r in failing_run["record"]["results"] if r["name"] == case.get("name"))
    assert fail.get("message") == rec["message"]
    assert "counterexample:" in fail.text
    cex = json.loads(fail.text.split("counterexample:\n", 1)[1])
    assert cex == rec["counterexample"]


def test_junit_skips_carry_their_reason(tmp_path):
    # the float32 control has no render: the render check is skipped with a reason
    path = tmp_path / "j.xml"
    assert main(["run", "--impl", "optics_checks.controls:Float32Implementation", "--only",
                 "render_light_total,reflection_unit", "--junit", str(path)]) == 0
    _, suite, cases = _cases(path)
    skipped = {c.get("name"): c.find("skipped") for c in cases if c.find("skipped") is not None}
    assert list(skipped) == ["render_light_total"]
    assert "lacks render" in skipped["render_light_total"].get("message")
    assert suite.get("skipped") == "1" and suite.get("tests") == "2"


def test_json_record_has_the_documented_layout(passing_run):
    rec = passing_run["record"]
    assert rec["schema"] == SCHEMA and rec["schema_version"] == SCHEMA_VERSION == 1
    assert set(rec) == set(RECORD_KEYS)
    for r in rec["results"]:
        assert set(r) == set(RESULT_KEYS)
        assert r["bound_kind"] in ("forward", "backward", "statistical")
    by = {r["name"]: r for r in rec["results"]}
    assert by["sampling_moments"]["bound_kind"] == "statistical"
    assert by["reflection_angle"]["bound_kind"] == "forward"
    assert rec["command"][:4] == ["optics-checks", "run", "--impl", "reference"]
    assert {"python", "numpy", "scipy", "optics_checks"} <= set(rec["versions"])
    assert rec["counts"]["passed"] == len(rec["results"]) and rec["ok"] is True


def test_json_keys_are_documented():
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[3] / "docs" / "reports.md").read_text("utf-8")
    for key in list(RECORD_KEYS) + list(RESULT_KEYS):
        assert f"`{key}`" in doc, key


def test_bad_output_paths_exit_2_before_running(tmp_path, capsys):
    assert main(["run", "--impl", "reference", "--junit", str(tmp_path / "no" / "j.xml")]) == 2
    err = capsys.readouterr().err
    assert "--junit" in err and "does not exist" in err and "Traceback" not in err
    (tmp_path / "f").write_text("x")
    assert main(["run", "--impl", "reference", "--report", str(tmp_path / "f")]) == 2
    assert "--report" in capsys.readouterr().err
    assert (tmp_path / "f").read_text() == "x"
