"""Verdict reuse (optics_checks.memo): an outcome is reused only when the check's whole
exchange replays bit-identical, and then it equals the outcome of running the check."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from optics_checks import controls, run_checks
from optics_checks.adapters import reference_perturbed as rp
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.context import RunContext
from optics_checks.memo import VerdictMemo, digest
from optics_checks.results import Outcome


class _Impl:
    """A stateful implementation: ``f`` is ``x * scale`` except at call ``wrong_at``."""

    conventions = {"a": 1}

    def __init__(self, scale=2.0, wrong_at=None):
        self.scale, self.wrong_at, self.calls = scale, wrong_at, 0

    def f(self, x):
        self.calls += 1
        out = np.asarray(x, dtype=float) * self.scale
        return out + 1.0 if self.calls == self.wrong_at else out


class _Subject:
    name = "toy"

    def __init__(self, impl):
        self.impl = impl


def _check(s, runs):
    """Three calls, the next one's input made from the last output; reads an attribute."""
    runs.append(1)
    x = np.arange(3.0)
    for _ in range(3):
        x = s.impl.f(x)
    return Outcome(passed=bool(x[1] < 100), worst_error=float(x.sum()),
                   message=f"a = {s.impl.conventions['a']}")


def _run(memo, impl, runs, ctx=None):
    ctx = ctx or RunContext()
    return memo.run("toy", _Subject(impl), ctx, None, lambda s: _check(s, runs))


def test_identical_exchange_reuses_the_outcome_without_running_the_check():
    memo, runs = VerdictMemo(), []
    first = _run(memo, _Impl(), runs)
    impl = _Impl()
    again = _run(memo, impl, runs)
    assert again == first and len(runs) == 1 and memo.stats.reused == 1
    assert impl.calls == 3  # the replay made the calls, and compared their outputs


@pytest.mark.parametrize("wrong_at", [1, 2, 3])
def test_a_different_output_runs_the_check_and_each_call_is_made_once(wrong_at):
    memo, runs = VerdictMemo(), []
    _run(memo, _Impl(), runs)
    impl, plain = _Impl(wrong_at=wrong_at), _Impl(wrong_at=wrong_at)
    got = _run(memo, impl, runs)
    assert len(runs) == 2 and memo.stats.reused == 0
    assert got == _check(_Subject(plain), [])  # what the check gives without a memo
    assert impl.calls == plain.calls == 3  # the replay's calls answered the real run's


def test_a_different_attribute_or_seed_set_is_not_reused():
    memo, runs = VerdictMemo(), []
    _run(memo, _Impl(), runs)
    other = _Impl()
    other.conventions = {"a": 2}
    assert _run(memo, other, runs).message == "a = 2"
    _run(memo, _Impl(), runs, RunContext(seeds=(1, 2)))
    assert len(runs) == 3


def test_error_state_is_part_of_the_key():
    memo, runs = VerdictMemo(), []
    _run(memo, _Impl(), runs)
    with np.errstate(all="raise"):
        _run(memo, _Impl(), runs)
    assert len(runs) == 2


def test_raised_and_artefact_saving_outcomes_are_not_recorded():
    memo = VerdictMemo()

    def raises(s):
        s.impl.f(np.ones(2))
        raise RuntimeError("boom")

    for _ in range(2):
        with pytest.raises(RuntimeError):
            memo.run("raises", _Subject(_Impl()), RunContext(), None, raises)

    def saves(s, ctx):
        ctx.artifact_path("x.png").write_bytes(b"")
        return Outcome(passed=False, message=f"saved in {ctx.artifact_dir()}")

    for _ in range(2):
        ctx = RunContext()
        memo.run("saves", _Subject(_Impl()), ctx, None, lambda s, c=ctx: saves(s, c))
    assert memo.stats.recorded == 0 and memo.stats.reused == 0


def test_a_cache_entry_read_must_be_the_same_bits():
    memo, runs = VerdictMemo(), []

    def reads(s, ctx):
        runs.append(1)
        return Outcome(passed=True, worst_error=float(ctx.cache["img"].sum()))

    def go(value):
        ctx = RunContext()
        img = np.array([value, 1.0])
        img.setflags(write=False)
        ctx.cache["img"] = img
        return memo.run("reads", _Subject(_Impl()), ctx, None, lambda s: reads(s, ctx))

    go(0.0)
    go(0.0)
    assert go(-0.0).worst_error == 1.0 and len(runs) == 2  # -0.0: other bits, ran again


def test_a_cached_output_is_replayed_as_cached_not_as_returned():
    memo, runs = VerdictMemo(), []

    def caches(s, ctx, change):
        runs.append(1)
        img = s.impl.f(np.ones(2))
        img += change  # changed after the call, before it is cached
        img.setflags(write=False)
        ctx.cache["img"] = img
        return Outcome(passed=True)

    def go(change):
        ctx = RunContext()
        memo.run("caches", _Subject(_Impl()), ctx, None, lambda s: caches(s, ctx, change))
        return ctx.cache["img"]

    assert list(go(0.0)) == [2.0, 2.0]
    reused = go(0.0)
    assert len(runs) == 1 and list(reused) == [2.0, 2.0] and not reused.flags.writeable
    memo, runs = VerdictMemo(), []
    go(1.0)
    assert list(go(1.0)) == [3.0, 3.0] and len(runs) == 2  # a call's output, changed: ran


def test_digest_tells_apart_what_a_check_could():
    a = np.zeros(3)
    assert digest(a) == digest(np.zeros(3))
    for b in (np.zeros(3, np.float32), np.zeros((3, 1)), -a, a.view(np.recarray)):
        assert digest(a) != digest(b)
    assert digest(0.0) != digest(-0.0) and digest(1) != digest(1.0)


def _plain(results, tmp):
    rows = [dataclasses.asdict(r) | {"seconds": None} for r in results]
    return json.loads(json.dumps(rows, default=repr).replace(str(tmp), "ARTEFACTS"))


#: Render checks that the controls below fail or pass in turn (the image-file checks
#: exercise the replay of a file argument and of a written file).
SOME_CHECKS = ["render_inverse_square_cosine", "render_tir_prism", "render_tir_edge",
               "render_energy_bound", "render_lights_off_black", "render_light_total",
               "render_png_encoding"]


@pytest.mark.slow  # five implementations, each with and without the memo, on 7 checks
def test_memo_gives_the_outcomes_of_no_memo_for_several_controls(tmp_path):
    memo = VerdictMemo()
    impls = [ReferenceAdapter, *controls.RENDER_NEGATIVE_CONTROLS, lambda: rp.controls()[0]]
    statuses = set()
    for k, make in enumerate(impls):
        a, b = tmp_path / f"a{k}", tmp_path / f"b{k}"
        plain = run_checks(make(), SOME_CHECKS, ctx=RunContext(artifacts=a))
        memoed = run_checks(make(), SOME_CHECKS, ctx=RunContext(artifacts=b, memo=memo))
        assert _plain(memoed, b) == _plain(plain, a)
        statuses |= {r.status for r in plain}
    assert statuses == {"passed", "failed"}
    assert memo.stats.reused >= 10 and memo.stats.replayed_and_ran > 0
