"""The run context: what a runner hands its checks instead of environment variables and globals.

A :class:`RunContext` holds, for one run on one implementation: the artefact directory,
the seed set of the statistical checks, the render cache, the per-check timeout and a
progress callback. The runner (:func:`optics_checks.registry.run_check`) passes it to a
check that declares a ``ctx`` parameter (``f(subject, ctx)``) and binds it to the subject
(:func:`context_of`), so that helpers deep in a check (``checks._imaging.render_all``,
``save_failure``, the sampler's statistics) reach it without a side channel. It also
records what the running check saved (:meth:`RunContext.artifact_path`), which becomes the
result's ``artefacts``.
"""

from __future__ import annotations

import dataclasses
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any


class SeedError(ValueError):
    """A seed set that the statistical checks cannot use (wrong length, not integers)."""


@dataclasses.dataclass(eq=False)
class RunContext:
    """Everything a check may need from its runner.

    Attributes
    ----------
    artifacts : Path or None
        Where checks save failure images; None: a temporary directory made on first use.
    seeds : tuple of int or None
        Seed set of the statistical checks (``--seeds``, a campaign's seed set); None:
        each check's declared default.
    timeout : float or None
        Seconds one check may take (None: no limit).
    progress : callable or None
        Called with each :class:`~optics_checks.results.CheckResult` as it finishes.
    spec : str or None
        The ``--impl`` string, for the per-check reproduce command.
    shown_artifacts : Path or None
        Where the artefacts will be once the run's outputs are in place, when it is not
        where they are written (a report staged beside its folder): messages name it.
    cache : dict
        Renders and statistics of this run (renders keyed by scene text, width, height):
        checks that render the same scene share one image. Belongs to this context and
        to the one subject it is bound to (:meth:`bind` empties it for another).
    memo : VerdictMemo or None
        Outcomes of earlier runs to reuse where a check's whole exchange with the
        implementation replays bit-identical (:mod:`optics_checks.memo`); None: none.
    """

    artifacts: Path | None = None
    seeds: tuple[int, ...] | None = None
    timeout: float | None = None
    progress: Callable[[Any], None] | None = None
    spec: str | None = None
    shown_artifacts: Path | None = None
    cache: dict[Any, Any] = dataclasses.field(default_factory=dict)
    memo: Any = None
    saved: list[str] = dataclasses.field(default_factory=list)
    #: Scenes the running check rendered (:meth:`scene_rendered`), in order, with images.
    rendered: dict[str, Any] = dataclasses.field(default_factory=dict)
    #: Per-scene verdicts the running check gave (:meth:`judge_scene`).
    judged: dict[str, dict[str, Any]] = dataclasses.field(default_factory=dict)
    subject: Any = dataclasses.field(default=None, repr=False)

    def __post_init__(self) -> None:
        if self.artifacts is not None:
            self.artifacts = Path(self.artifacts)
        if self.seeds is not None:
            self.seeds = parse_seeds(self.seeds)

    def bind(self, subject: Any) -> RunContext:
        """Make this the context of ``subject`` (its cache is emptied if it held another's)."""
        if self.subject is not subject:
            self.cache.clear()
            self.subject = subject
        subject.context = self
        return self

    def seeds_for(self, default: Sequence[int]) -> tuple[int, ...]:
        """The seed set a statistical check uses: this run's, else its ``default``.

        Raises
        ------
        SeedError
            When this run's set has another length than ``default`` (the Šidák
            correction counts one test per seed, so the length is fixed).
        """
        if self.seeds is None:
            return tuple(default)
        if len(self.seeds) != len(default):
            raise SeedError(f"expected {len(default)} seeds, got {len(self.seeds)}")
        return self.seeds

    def artifact_dir(self) -> Path:
        """The artefact directory (created on first use)."""
        if self.artifacts is None:
            self.artifacts = Path(tempfile.mkdtemp(prefix="optics_checks_artifacts_"))
        self.artifacts.mkdir(parents=True, exist_ok=True)
        return self.artifacts

    def shown_dir(self) -> Path:
        """The artefact directory as messages should name it."""
        return self.shown_artifacts if self.shown_artifacts is not None else self.artifact_dir()

    def artifact_path(self, name: str) -> Path:
        """Path of an artefact named ``name``, recorded as saved by the running check."""
        p = self.artifact_dir() / name
        self.saved.append(name)
        return p

    def take_saved(self) -> list[str]:
        """Artefacts saved since the last call (relative to :meth:`artifact_dir`)."""
        out, self.saved = self.saved, []
        return out

    def scene_rendered(self, name: str, image: Any = None) -> None:
        """Record that the running check rendered (or re-read) the scene ``name``."""
        self.rendered.setdefault(name, image)

    def scene_of(self, image: Any, name: str = "") -> str | None:
        """The rendered scene of the running check that ``image`` is (the same array, a
        view of it, or equal to it), else the one whose name ends ``name``; None if none."""
        import numpy as np

        for test in (lambda a: a is image,
                     lambda a: isinstance(a, np.ndarray) and np.may_share_memory(a, image),
                     lambda a: isinstance(a, np.ndarray) and a.shape == np.shape(image)
                     and np.array_equal(a, image)):
            hits = [sc for sc, a in self.rendered.items() if a is not None and test(a)]
            if len(hits) == 1:
                return hits[0]
        ends = [sc for sc in self.rendered if name == sc or name.endswith(("_" + sc, "-" + sc))]
        return max(ends, key=len) if ends else None

    def judge_scene(self, name: str, passed: bool, *, worst_error: float | None = None,
                    bound: float | None = None, message: str = "") -> None:
        """Give the scene ``name`` of the running check its own verdict (a later verdict
        on the same scene replaces it unless the earlier one failed)."""
        old = self.judged.get(name)
        if old is not None and old["status"] == "failed" and passed:
            return
        self.judged[name] = {"scene": name, "status": "passed" if passed else "failed",
                             "worst_error": worst_error, "bound": bound, "message": message}

    def take_scenes(self, passed: bool | None) -> list[dict[str, Any]] | None:
        """Per-scene results of the running check, and a clean slate for the next one.

        Parameters
        ----------
        passed : bool or None
            The check's verdict; None when it has none (skipped, error): no scene results.

        Returns
        -------
        list of dict or None
            One ``{"scene", "status", "worst_error", "bound", "message"}`` per scene
            rendered or judged. A scene not judged on its own takes the verdict of a
            passing check; in a failing check it passed when some other scene was judged
            failed (the render checks judge each failing scene, :func:`save_failure
            <optics_checks.checks._imaging.save_failure>`). None when the check rendered
            nothing, gave no verdict, or failed without naming a scene.
        """
        names = list(self.rendered) + [n for n in self.judged if n not in self.rendered]
        judged, self.rendered, self.judged = self.judged, {}, {}
        if passed is None or not names:
            return None
        if not passed and not any(e["status"] == "failed" for e in judged.values()):
            return None
        return [judged.get(n) or {"scene": n, "status": "passed", "worst_error": None,
                                  "bound": None, "message": ""} for n in names]


def parse_seeds(seeds: str | Sequence[Any]) -> tuple[int, ...]:
    """``"1,2,3,4"`` or a sequence of integers as a tuple of non-negative ints.

    Raises
    ------
    SeedError
        For an empty set, a non-integer or a negative seed.
    """
    items = [s.strip() for s in seeds.split(",")] if isinstance(seeds, str) else list(seeds)
    if not items or items == [""]:
        raise SeedError("expected a comma-separated list of integer seeds, got none")
    out = []
    for k, s in enumerate(items):
        if isinstance(s, bool) or not isinstance(s, int | str):
            raise SeedError(f"seed {k + 1} must be an integer, got {type(s).__name__}")
        try:
            v = int(s)
        except ValueError:
            raise SeedError(f"seed {k + 1} must be an integer, got {s!r}") from None
        if v < 0 or v >= 2**63:
            raise SeedError(f"seed {k + 1} must be in [0, 2^63), got {v}")
        out.append(v)
    return tuple(out)


def context_of(subject: Any) -> RunContext:
    """The context bound to ``subject`` by its runner; a fresh default one (bound to it)
    for a subject used outside any runner (a check function called directly)."""
    ctx = getattr(subject, "context", None)
    if not isinstance(ctx, RunContext):
        ctx = RunContext().bind(subject)
    return ctx
