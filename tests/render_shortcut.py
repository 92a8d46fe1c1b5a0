"""Reference renders reused by the render negative controls where they provably change nothing.

A render negative control (:class:`~optics_checks.adapters.reference_perturbed.Perturbed`)
renders with the reference's own ``render``, inside a context that rebinds some functions of
``reference_tracer`` (module functions, class methods) to replacements. The tracer is
deterministic: the same scene bytes, size and precision give the same execution and the
same bits. So a control's render runs exactly the reference's execution up to its first call
through a rebound name, and that call runs the replacement's code (or the original's, in the
reference). Two consequences, the same argument as ``benchmarks/mutation_coverage.py``'s
``--select coverage`` (docs/function-checks.md §4):

* a control's render during which no replacement's code ran *is* the reference's render of
  that scene: same image, and every function the reference's execution runs ran in it;
* a later control whose originals are none of the functions that ran there renders that
  scene bit for bit as recorded, without being run.

:class:`RenderShortcut` records, per (scene bytes, width, height, precision), an image whose
execution ran none of the rendering control's replacements (or the reference's own render),
with the code objects that ran (``cProfile``, C-level); it answers a control's render from
that record when the control's originals are disjoint from them. It declines (renders for
real, records nothing) whenever the argument's premises cannot be checked: the control
overrides ``wrap``, ``_render`` or ``render``; its perturbation changes anything but
names bound to plain functions (a constant, a class, a generator function, an added or
removed name, an array's bits); a profiler is already active; the tracer's names differ
from those first seen when a run starts (a test patched the tracer around it); the render
forked (a pooled render's workers are not profiled) or started a thread; the render raised.

``tests/optics_checks/test_render_shortcut.py`` runs controls with and without it and
compares images and verdicts.
"""

from __future__ import annotations

import cProfile
import hashlib
import inspect
import os
import sys
import threading
import types
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.adapters.reference_perturbed import Perturbed
from optics_checks.memo import VerdictMemo

_FORKS = [0]
os.register_at_fork(before=lambda: _FORKS.__setitem__(0, _FORKS[0] + 1))


def _tracer_modules() -> list[tuple[str, types.ModuleType]]:
    return [(n, m) for n, m in list(sys.modules.items()) if m is not None
            and (n == "reference_tracer" or n.startswith("reference_tracer."))]


def _value(v: Any) -> Any:
    """What identifies a bound value: the object, and an array's bits (in-place edits)."""
    if isinstance(v, np.ndarray) and not v.dtype.hasobject:
        return (id(v), v.dtype.str, v.shape, hashlib.blake2b(v.tobytes()).digest())
    return v


def _same(a: Any, b: Any) -> bool:
    if a is b:
        return True
    try:  # an array's (id, bits) marker is a fresh tuple each time
        return type(a) is tuple and type(b) is tuple and bool(a == b)
    except Exception:  # noqa: BLE001 - tuples of arrays: not provably the same
        return False


def bindings() -> dict[tuple, Any]:
    """Every name of the loaded tracer modules, of the classes they define, of the plain
    dicts and of the tracer-typed objects they hold: ``(where…) -> value``."""
    out: dict[tuple, Any] = {}
    for name, mod in _tracer_modules():
        for k, v in list(vars(mod).items()):
            out[(name, k)] = _value(v)
            inner: Any = None
            if isinstance(v, type) and v.__module__ == name:
                inner = vars(v)
            elif type(v) is dict:
                inner = v
            elif getattr(type(v), "__module__", "").startswith("reference_tracer") \
                    and hasattr(v, "__dict__") and not isinstance(v, type | types.ModuleType):
                inner = vars(v)
            if inner is not None:
                for ck, cv in list(inner.items()):
                    out[(name, k, ck)] = _value(cv)
    return out


#: A generator's (or coroutine's) code runs only when it is iterated, not when it is called
#: (and so is profiled), so a call through a rebound name could leave no trace.
_LAZY = inspect.CO_GENERATOR | inspect.CO_COROUTINE | inspect.CO_ASYNC_GENERATOR \
    | inspect.CO_ITERABLE_COROUTINE


def _code(v: Any) -> types.CodeType | None:
    """The code a call through this value runs, for plain functions (and static or class
    methods of one) that are not generators; None for anything else."""
    if isinstance(v, staticmethod | classmethod):
        v = v.__func__
    if not isinstance(v, types.FunctionType) or v.__code__.co_flags & _LAZY:
        return None
    return v.__code__


def site(control: Perturbed) -> tuple[frozenset, frozenset] | None:
    """The code objects of the functions ``control``'s perturbation rebinds (originals) and
    of their replacements, or None when it changes anything else or restores nothing."""
    before = bindings()
    with control.perturbation():
        during = bindings()
    after = bindings()
    if during.keys() != before.keys() or after.keys() != before.keys() \
            or not all(_same(after[k], v) for k, v in before.items()):
        return None
    changed = [(before[k], during[k]) for k in before if not _same(during[k], before[k])]
    originals = [_code(a) for a, _ in changed]
    replacements = [_code(b) for _, b in changed]
    if None in originals or None in replacements:
        return None
    return frozenset(originals), frozenset(replacements)


def eligible(impl: Any) -> bool:
    """Whether ``impl`` renders as :class:`Perturbed` does: the reference's own ``render``
    inside the perturbation, with nothing wrapped around it."""
    t = type(impl)
    inner = getattr(impl, "_inner", None)
    own = vars(impl).get("render")
    return (isinstance(impl, Perturbed) and t._render is Perturbed._render
            and t.wrap is Perturbed.wrap and t.render is ReferenceAdapter.render
            and getattr(inner, "__func__", None) is ReferenceAdapter.render
            and getattr(inner, "__self__", None) is impl
            and getattr(own, "__func__", None) is Perturbed._render
            and getattr(own, "__self__", None) is impl)


@dataclass
class ShortcutStats:
    """Renders answered from a record, rendered and recorded, rendered without a record."""

    reused: int = 0
    recorded: int = 0
    rendered: int = 0


@dataclass
class RenderShortcut:
    """Reference renders, with the code that ran in them, shared by the controls of one
    test process (see the module docstring)."""

    table: dict = field(default_factory=dict)
    stats: ShortcutStats = field(default_factory=ShortcutStats)
    #: Render every answered scene for real too, and fail unless the bits are the same.
    verify: bool = False
    verified: int = 0
    sites: dict = field(default_factory=dict)

    #: Nesting depth of the memo's checks (outside them an installed render is the plain
    #: one; inside them too while ``pristine`` is False).
    depth: int = 0
    #: Whether the tracer's names are those first seen (:meth:`check_pristine`).
    pristine: bool = True
    baseline: dict = field(default_factory=dict)

    def check_pristine(self) -> None:
        """Compare the tracer's names with those first seen (a new module's are adopted): a
        test that patched the tracer around a run must neither record nor be answered."""
        now = bindings()
        self.pristine = all(_same(now[k], v) for k, v in self.baseline.items() if k in now)
        if self.pristine:
            for k, v in now.items():
                self.baseline.setdefault(k, v)

    def install(self, impl: Any) -> None:
        """Let ``impl``'s renders go through this shortcut inside the memo's checks (the
        reference, with its class's ``render``: recorded; an eligible control: recorded or
        answered); anything else is left alone."""
        if vars(impl).get("_render_shortcut") is self:
            return
        if type(impl) is ReferenceAdapter and "render" not in vars(impl):
            inner = impl.render

            def render(p: Any, w: int, h: int) -> np.ndarray:
                if not (self.depth and self.pristine):
                    return inner(p, w, h)
                return self._recorded(impl, inner, frozenset(), p, w, h)
        elif eligible(impl):
            def render(p: Any, w: int, h: int) -> np.ndarray:
                if not (self.depth and self.pristine):
                    return impl._render(p, w, h)
                return self._control(impl, p, w, h)
        else:
            return
        impl.render = render
        impl._render_shortcut = self

    def _site(self, impl: Perturbed) -> tuple[frozenset, frozenset] | None:
        """:func:`site`, once per control and set of loaded tracer modules (~15 ms each:
        a perturbation rebinds the same functions every time it is entered)."""
        loaded = tuple(sorted(n for n, _ in _tracer_modules()))
        known = self.sites.get(id(impl))
        if known is None or known[0] is not impl or known[1] != loaded:
            known = self.sites[id(impl)] = (impl, loaded, site(impl))
        return known[2]

    def _key(self, impl: Any, scene_path: Any, width: int, height: int) -> tuple | None:
        try:
            data = Path(scene_path).read_bytes()
        except OSError:
            return None
        return (hashlib.blake2b(data).digest(), int(width), int(height), impl._precision)

    def _control(self, impl: Perturbed, scene_path: Any, width: int, height: int) -> np.ndarray:
        key = self._key(impl, scene_path, width, height)
        where = self._site(impl)
        if key is None or where is None or sys.getprofile() is not None:
            self.stats.rendered += 1
            return impl._render(scene_path, width, height)
        originals, replacements = where
        record = self.table.get(key)
        if record is not None and originals & record[1]:  # reached: the control's own render
            self.stats.rendered += 1
            return impl._render(scene_path, width, height)
        if record is not None:
            self.stats.reused += 1
            if self.verify:
                real = impl._render(scene_path, width, height)
                assert real.dtype == record[0].dtype and real.tobytes() == record[0].tobytes(), \
                    (impl.name, str(scene_path))
                self.verified += 1
            return record[0].copy()
        return self._recorded(impl, impl._render, replacements, scene_path, width, height)

    def _recorded(self, impl: Any, render: Any, replacements: frozenset, scene_path: Any,
                  width: int, height: int) -> np.ndarray:
        """``render``'s image; recorded when the render ran none of ``replacements``."""
        key = self._key(impl, scene_path, width, height)
        if key is None or key in self.table or sys.getprofile() is not None:
            self.stats.rendered += 1  # nothing to record (or no way to)
            return render(scene_path, width, height)
        forks, threads = _FORKS[0], threading.active_count()
        prof = cProfile.Profile()
        prof.enable()
        try:
            img = render(scene_path, width, height)
        finally:
            prof.disable()
        ran = frozenset(e.code for e in prof.getstats() if not isinstance(e.code, str))
        if (_FORKS[0] != forks or threading.active_count() != threads
                or replacements & ran or not isinstance(img, np.ndarray)):
            self.stats.rendered += 1
            return img
        kept = img.copy()
        kept.setflags(write=False)
        self.table.setdefault(key, (kept, ran))
        self.stats.recorded += 1
        return img


class ShortcutMemo(VerdictMemo):
    """A :class:`VerdictMemo` whose checks' renders go through ``shortcut``."""

    def __init__(self, shortcut: RenderShortcut, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.shortcut = shortcut
        self._ctx: Any = None

    def run(self, name: str, subject: Any, ctx: Any, timeout: Any, func: Any) -> Any:
        impl = getattr(subject, "impl", None)
        if impl is not None:
            self.shortcut.install(impl)
        if ctx is not self._ctx:  # a new run: the tracer as first seen?
            self._ctx = ctx
            self.shortcut.check_pristine()
        self.shortcut.depth += 1
        try:
            return super().run(name, subject, ctx, timeout, func)
        finally:
            self.shortcut.depth -= 1
