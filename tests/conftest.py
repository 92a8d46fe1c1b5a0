"""Shared fixtures: small scenes built as dictionaries; and how ``pytest -n`` shares work.

Under ``pytest -n N`` (pytest-xdist) with its default ``--dist load``, every worker that
runs a test needing a session- or module-scoped fixture builds that fixture itself: the
reference's full results, a Mitsuba or POV-Ray run of the render checks, a Dask campaign or
a report were built once per worker. Here such tests are sent to one worker per fixture
instance instead (``--dist loadgroup`` with an ``xdist_group`` per fixture), so each is
built once per run; every other test is still spread test by test.
"""

from __future__ import annotations

import copy

import pytest
from scene_fixtures import base_scene

#: Wide-scope fixtures that cost next to nothing to build twice (an adapter object, a
#: path, a cache a worker fills for itself); grouping their users would only unbalance the
#: workers.
CHEAP_SHARED = frozenset({"reference", "povray", "adapter", "campaign_file", "chromium",
                          "tmp_path_factory", "testrun_uid", "worker_id",
                          "reference_sampler_statistics", "verdict_memo"})


#: Wide-scope fixtures whose cost is the point of the tests that use them: every check run
#: on the reference (renders included), two real ``run --report`` commands, every
#: stability case in float32. Their users are marked slow: ``-m "not slow"`` skips them,
#: the full suite runs them.
SLOW_FIXTURES = frozenset({"reference_results", "passing_run", "failing_run", "ref32_results"})


@pytest.fixture
def scene_dict() -> dict:
    return copy.deepcopy(base_scene())


def pytest_itemcollected(item: pytest.Item) -> None:
    if SLOW_FIXTURES.intersection(getattr(item, "fixturenames", ())):
        item.add_marker(pytest.mark.slow)


def pytest_configure(config: pytest.Config) -> None:
    if getattr(config.option, "dist", "no") == "load":  # `-n N` without another --dist
        config.option.dist = "loadgroup"
    # a worker parses the command line again, so it learns the choice from its controller
    if getattr(config, "workerinput", {}).get("optics_loadgroup"):
        config.option.loadgroup = True


@pytest.hookimpl(optionalhook=True)
def pytest_configure_node(node) -> None:
    node.workerinput["optics_loadgroup"] = node.config.option.dist == "loadgroup"


def _shared(item: pytest.Item) -> dict[str, str]:
    """The costly session- or module-scoped fixtures ``item`` uses: name -> instance key."""
    info = getattr(item, "_fixtureinfo", None)
    if info is None:
        return {}
    params = getattr(getattr(item, "callspec", None), "params", {})
    out = {}
    for name in info.names_closure:
        defs = info.name2fixturedefs.get(name)
        if not defs or name in CHEAP_SHARED:
            continue
        fdef = defs[-1]
        if fdef.scope not in ("session", "module") or not str(fdef.baseid).startswith("tests"):
            continue
        where = "" if fdef.scope == "session" else item.nodeid.split("::")[0]
        key = f"{where}::{name}" + (f"={params[name]}" if name in params else "")
        out[name] = key.replace("[", "(").replace("]", ")").replace("@", "_")  # see _split_scope
    return out


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    # the workers collect (the controller's `dist` reaches them as `loadgroup`)
    if not (getattr(config.option, "loadgroup", False)
            or getattr(config.option, "dist", "no") == "loadgroup"):
        return
    parent: dict[str, str] = {}  # union-find: tests that share any instance share a worker

    def find(k: str) -> str:
        while parent.setdefault(k, k) != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    shared = [_shared(item) for item in items]
    # a test parametrized by a fixture's name (``request.getfixturevalue(which)``) uses it too
    known = {name: key for used in shared for name, key in used.items() if key.startswith("::")}
    keyed = []
    for item, used in zip(items, shared, strict=True):
        params = getattr(getattr(item, "callspec", None), "params", {})
        named = [known[v] for v in params.values() if isinstance(v, str) and v in known]
        keyed.append((item, [*used.values(), *named]))
    for _, keys in keyed:
        for a, b in zip(keys, keys[1:], strict=False):
            parent[find(a)] = find(b)
    for item, keys in keyed:
        if keys and not any(m.name == "xdist_group" for m in item.iter_markers()):
            # xdist reads NODEID@GROUP, and only when no "]" follows the "@"
            item.add_marker(pytest.mark.xdist_group(find(keys[0])))


def pytest_collection_finish(session: pytest.Session) -> None:
    """Import every project module before the first test, in every worker.

    Hypothesis also draws constants it finds in the local modules already imported
    (``HypothesisProvider``'s local constants), so a derandomized test's examples used to
    depend on which tests had run before it in its process: under CI's two workers one
    drew a quartic the same test never drew alone (docs/stability.md, "Clustered roots the
    reference still fails"). With every module imported here, each test draws from the
    same constants whatever its order or worker.
    """
    import importlib

    from hypothesis_pool import project_modules

    for name in project_modules():  # 0.1 CPU-s after collection, 1.6 from nothing
        importlib.import_module(name)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item: pytest.Item, nextitem: pytest.Item | None):
    """Forget the modules a test imported from a temporary directory when it ends, so that
    hypothesis never reads constants from them (``hypothesis_pool.drop_temporary_modules``):
    the examples of a derandomized test do not depend on which tests ran before it."""
    import sys

    from hypothesis_pool import drop_temporary_modules, kept_roots, temporary_roots

    before = set(sys.modules)
    try:
        yield
    finally:
        drop_temporary_modules(before, temporary_roots(), kept_roots())
