"""pytest plugin: ``pytest --optics-impl package.module:object`` adds one test item per check.

Registered through the ``pytest11`` entry point, so it loads in every pytest run of the
environment; it does nothing unless ``--optics-impl`` is given, and imports the checks
only then.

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


def _subject(config: pytest.Config) -> Any:
    subject = getattr(config, "_optics_subject", None)
    if subject is None:
        from .protocol import ImplementationError, Subject, load_implementation

        spec = config.getoption("optics_impl")
        try:
            subject = Subject(load_implementation(spec))
        except ImplementationError as exc:
            raise pytest.UsageError(f"bad --optics-impl {spec!r}: {exc}") from None
        from .context import RunContext

        RunContext(spec=spec).bind(subject)  # one render cache for the session's items
        config._optics_subject = subject  # type: ignore[attr-defined]
    return subject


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
        from .registry import run_check

        result = run_check(self.check, _subject(self.config),
                           self.config.getoption("optics_timeout") or None)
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
