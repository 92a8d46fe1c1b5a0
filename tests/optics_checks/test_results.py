import json

import numpy as np

from optics_checks.results import CheckResult, Outcome, combine, format_table, worst_case


def test_worst_case_picks_the_largest_ratio_not_the_largest_error():
    out = worst_case(np.array([1.0, 0.5]), np.array([10.0, 0.25]), {"x": np.array([7, 8])})
    assert not out.passed
    assert out.counterexample == {"x": 8}
    assert out.worst_error == 0.5 and out.bound == 0.25 and out.cases == 2


def test_nan_errors_fail():
    assert not worst_case(np.array([0.0, np.nan]), 1.0, {}).passed


def test_combine_fails_if_any_part_fails_and_adds_cases():
    good = Outcome(True, 0.1, 1.0, cases=3)
    bad = Outcome(False, 2.0, 1.0, cases=4, message="bad")
    out = combine(good, bad)
    assert not out.passed and out.cases == 7 and out.worst_error == 2.0


def test_results_are_json_serialisable():
    r = CheckResult("x", "g", "failed", float("inf"), 1.0,
                    {"a": np.arange(3), "b": np.float32(1.5), "c": np.bool_(True)}, 3, 0.1, "m")
    text = json.dumps(r.to_dict())
    assert json.loads(text)["counterexample"] == {"a": [0, 1, 2], "b": 1.5, "c": True}


def test_table_lists_every_check_and_a_summary():
    rs = [CheckResult("alpha", "g", "passed", 1e-16, 1e-15, cases=5),
          CheckResult("beta", "g", "failed", 2.0, 1.0, {"x": 1}, 5, message="too big"),
          CheckResult("gamma", "g", "skipped", message="implementation lacks render")]
    text = format_table(rs)
    assert "alpha" in text and "FAILED" in text and "lacks render" in text
    assert "1 passed, 1 failed, 0 errors, 1 skipped" in text


def test_counterexamples_print_as_python_literals_that_paste_back():
    import math

    import numpy as np

    from optics_checks.results import jsonable, python_literal

    cex = {"a": np.float64(1.5), "b": np.False_, "n": np.int64(3),
           "v": np.array([np.nan, 1.0, -np.inf])}
    text = python_literal(cex)
    assert text == "{'a': 1.5, 'b': False, 'n': 3, 'v': [float('nan'), 1.0, float('-inf')]}"
    back = eval(text, {"__builtins__": {"float": float}})
    assert back["a"] == 1.5 and back["b"] is False and math.isnan(back["v"][0])
    assert jsonable(cex)["v"] == ["nan", 1.0, "-inf"]  # JSON keeps its string form
