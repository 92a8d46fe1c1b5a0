"""Correct peers pass every applicable check: a textbook float64 implementation, a
pbrt-v4-style one (the Mitsuba adapter is tested in adapters/test_mitsuba.py)."""

import numpy as np
import pytest

from optics_checks import peers, run_checks
from optics_checks.registry import select

FUNCTION_LEVEL = ["reflection", "snell", "tir", "energy", "sampling", "stability_quadratic",
                  "stability_refraction", "stability_fresnel", "batch"]


@pytest.fixture(scope="module", params=peers.PEERS, ids=lambda p: p.__name__)
def peer_results(request):
    with np.errstate(all="ignore"):
        return request.param, run_checks(request.param(), FUNCTION_LEVEL)


@pytest.mark.slow
def test_peer_passes_every_applicable_check(peer_results):
    peer, results = peer_results
    assert {r.name: r.message for r in results if not r.ok} == {}
    ran = {r.name for r in results if r.status == "passed"}
    assert {"reflection_oracle", "snell_oracle", "fresnel_energy", "fresnel_golden"} <= ran


def test_pbrt_formula_is_accepted_at_the_ill_conditioned_eta_one_point():
    # pbrt-v4 FrDielectric at η = 1, cos θi = 6e-8 gives R ≈ 1.8e-6 where the exact R is 0;
    # it is the exact R of an η one ulp away, so the backward rule accepts it.
    from optics_checks import oracle

    c, eta = np.array([6e-8]), np.array([1.0])
    r = peers.PbrtStyle().fresnel(c, 1.0)
    assert r[0] > 1e-7 and oracle.fresnel_exact(c, eta)[0][0] == 0.0
    lo, hi = oracle.fresnel_box(c, eta, oracle.scalar_box(c, np.float64),
                                oracle.scalar_box(eta, np.float64))
    assert lo[0] <= r[0] <= hi[0]
    (res,) = run_checks(peers.PbrtStyle(), ["fresnel_energy"])
    assert res.status == "passed" and "backward rule" in res.message


def test_eta_one_grazing_is_accepted_either_way_by_every_check():
    # pbrt returns 1 at (cos θi = 0, η = 1), the textbook guard 1, the reference 0: one rule.
    for impl in (peers.PbrtStyle(), peers.Textbook()):
        assert impl.fresnel(np.array([0.0]), 1.0)[0] == 1.0
    from optics_checks.adapters.reference import ReferenceAdapter

    assert ReferenceAdapter().fresnel(np.array([0.0]), 1.0)[0] == 0.0
    touching = ["fresnel_golden", "fresnel_energy", "stability_fresnel"]
    for impl in (peers.PbrtStyle(), peers.Textbook(), ReferenceAdapter()):
        assert all(r.status == "passed" for r in run_checks(impl, touching)), impl


def test_peers_do_not_declare_robustness_so_its_checks_skip():
    (res,) = run_checks(peers.Textbook(), ["robustness"])
    assert res.status == "skipped" and "robustness" in res.message
    assert "robustness_refraction" not in {c.name for c in select(None)}


def test_reference_declares_and_passes_robustness():
    from optics_checks.adapters.reference import ReferenceAdapter

    (res,) = run_checks(ReferenceAdapter(), ["robustness"])
    assert res.status == "passed"


def test_protocol_trusting_formula_fails_only_the_opt_in_robustness_check():
    class Trusting(peers.Textbook):
        robustness = True  # claims it, but trusts d·n <= 0

    (res,) = run_checks(Trusting(), ["robustness"])
    assert res.status == "failed"
