"""pytest plugin: ``pytest --optics-impl package.module:object`` adds one test item per check.

Registered through the ``pytest11`` entry point, so it loads in every pytest run of the
environment; it does nothing unless ``--optics-impl`` is given, and imports the checks
only then.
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
            r = excinfo.value.args[0]
            return (f"{r.name} {r.status}: {r.message}\n"
                    f"worst error {r.worst_error} (bound {r.bound}) over {r.cases} cases\n"
                    f"counterexample: {r.counterexample}")
        return super().repr_failure(excinfo)

    def reportinfo(self) -> tuple[str, int | None, str]:
        return "optics-checks", None, f"optics-checks::{self.name}"


@pytest.hookimpl(tryfirst=True)  # before -k / -m deselection, so those apply to our items
def pytest_collection_modifyitems(session: pytest.Session, config: pytest.Config,
                                  items: list[pytest.Item]) -> None:
    if not config.getoption("optics_impl"):
        return
    from .registry import select

    subject = _subject(config)
    try:
        checks = select(config.getoption("optics_only"))
    except KeyError as exc:
        raise pytest.UsageError(str(exc.args[0])) from None
    for chk in checks:
        items.append(OpticsCheckItem.from_parent(session, name=f"optics[{chk.name}]", check=chk))
    del subject
