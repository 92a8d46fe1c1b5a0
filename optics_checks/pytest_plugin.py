"""pytest plugin: ``pytest --optics-impl package.module:object`` adds one test item per check.

Registered through the ``pytest11`` entry point, so it loads in every pytest run of the
environment; it does nothing unless ``--optics-impl`` is given, and imports the checks
only then.

The checks run as ``optics-checks run`` runs them: in a child process
(:class:`optics_checks.isolation.ChildRunner`, one per pytest process), never in pytest's
own. An implementation that exits, crashes, closes its descriptors or hangs ends that item
as a failure with the reason, the next item runs in a fresh child, and ``--optics-timeout``
is enforced by killing the child.

The checks are collected like tests in files: one collector per check module, with the
module's path as its node id (``optics_checks/checks/reflection.py``), one item per check
(``optics_checks/checks/reflection.py::reflection_angle``), so that ``collected N items``
counts them, ``-k``/``-m``/node ids select them and JUnit gets ``classname =
"optics_checks.checks.reflection"``, ``name = "reflection_angle"``.
"""

from __future__ import annotations

from typing import Any

import pytest

from .options import add_options


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("optics-checks", "physics checks of an optics implementation")
    add_options(group.addoption, prefix="optics-")


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "optics_check(name): an optics_checks check item")


def _runner(config: pytest.Config) -> Any:
    """The session's :class:`~optics_checks.isolation.ChildRunner`, started (the
    implementation loaded in its child) on first use and stopped with the session."""
    runner = getattr(config, "_optics_runner", None)
    if runner is None:
        from .context import RunContext
        from .isolation import ChildRunner, LoadError

        spec = config.getoption("optics_impl")
        ctx = RunContext(spec=spec, timeout=config.getoption("optics_timeout") or None)
        runner = ChildRunner(spec, ctx)  # one child (one render cache) for the session
        try:
            runner.start()
        except LoadError as exc:
            raise pytest.UsageError(f"bad --optics-impl {spec!r}: {exc}") from None
        config._optics_runner = runner  # type: ignore[attr-defined]
        config.add_cleanup(runner.stop)
    return runner


def _subject(config: pytest.Config) -> Any:
    """The parent's view of the implementation (name, dtype, capabilities)."""
    return _runner(config).subject


def pytest_report_header(config: pytest.Config) -> str | None:
    if not config.getoption("optics_impl"):
        return None
    s = _subject(config)
    return (f"optics-checks: {s.name} ({s.dtype.name}; capabilities: "
            f"{', '.join(sorted(s.capabilities))})")


class OpticsCheckFailure(Exception):
    """A check that failed; its repr is the check's message and counterexample."""


class OpticsCheckItem(pytest.Item):
    """One registered check run on the implementation given by ``--optics-impl``."""

    def __init__(self, *, check: Any, **kwargs: Any):
        super().__init__(**kwargs)
        self.check = check
        self.add_marker(pytest.mark.optics_check(check.name))

    def runtest(self) -> None:
        result = _runner(self.config).run(self.check)
        self.user_properties.append(("optics_result", result.to_dict()))
        if result.status == "skipped":
            pytest.skip(result.message)
        if not result.ok:
            raise OpticsCheckFailure(result)

    def repr_failure(self, excinfo: pytest.ExceptionInfo[BaseException], style: Any = None) -> str:
        if isinstance(excinfo.value, OpticsCheckFailure):
            from .results import python_literal

            r = excinfo.value.args[0]
            return (f"{r.name} {r.status}: {r.message}\n"
                    f"worst error {r.worst_error} (bound {r.bound}, {r.bound_kind}) over "
                    f"{r.cases} cases\n"
                    f"counterexample: {python_literal(r.counterexample)}\n"
                    f"reproduce: {r.reproduce}")
        return super().repr_failure(excinfo)

    def reportinfo(self) -> tuple[str, int | None, str]:
        import inspect

        func = inspect.unwrap(self.check.func)
        try:
            line = inspect.getsourcelines(func)[1] - 1
        except (OSError, TypeError):
            line = None
        return inspect.getsourcefile(func) or self.parent.name, line, self.name


class OpticsCheckModule(pytest.Collector):
    """The checks of one check module (node id: the module's path in the package)."""

    def __init__(self, *, checks: list[Any], **kwargs: Any):
        super().__init__(**kwargs)
        self.checks = checks

    def collect(self) -> list[pytest.Item]:
        return [OpticsCheckItem.from_parent(self, name=c.name, check=c) for c in self.checks]


@pytest.hookimpl(wrapper=True)
def pytest_make_collect_report(collector: pytest.Collector):
    """The session's collectors, plus one :class:`OpticsCheckModule` per check module."""
    rep = yield
    if isinstance(collector, pytest.Session) and collector.config.getoption("optics_impl") \
            and rep.passed:
        from .registry import select

        _subject(collector.config)  # a bad --optics-impl is a usage error, before any test
        try:
            checks = select(collector.config.getoption("optics_only"))
        except KeyError as exc:
            raise pytest.UsageError(str(exc.args[0])) from None
        by_module: dict[str, list[Any]] = {}
        for chk in checks:
            by_module.setdefault(chk.func.__module__, []).append(chk)
        for mod, members in by_module.items():
            path = mod.replace(".", "/") + ".py"
            rep.result.append(OpticsCheckModule.from_parent(collector, name=path, nodeid=path,
                                                            checks=members))
    return rep
