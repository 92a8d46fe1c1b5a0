"""Verdict reuse: a check's outcome replayed when everything it received is bit-identical.

A check is a deterministic function of what it is given: its seeds, the implementation's
declared attributes, the outputs of the implementation's calls and the entries of the run's
render cache that it reads. A :class:`VerdictMemo` records, while a check runs, that whole
exchange in order (each call's inputs and a digest of its output, each attribute read, each
cache read and write, each attribute of the subject it reads: name, precision,
capabilities) together with the outcome. When the same check later runs with the same key
(name, seeds, timeout, the subject's type, numpy's error state, the warning filters), the memo
*replays* the exchange against the new implementation: it makes the recorded calls again, in
order, and compares each output's digest (and each cache entry read) with the recorded one.
Only when every one matches is the recorded outcome reused: the check would have made the
same calls, received the same bits and so returned the same outcome. Otherwise the check
runs for real, and the calls the replay already made are answered from what they returned,
so that the implementation sees each call once, as without a memo.

Never recorded: an outcome that raised (error, skip, timeout), one that saved artefacts or
asked for the artefact directory (its message names a path of that run), and one whose exchange
holds anything this module cannot digest exactly (then it runs for real every time). No
check reads the clock (the registry's runner times them), so no recorded outcome depends on
time.

The memo is passed explicitly, in :attr:`RunContext.memo
<optics_checks.context.RunContext>`; it belongs to whoever made it (e.g. one test session).
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import os
import shutil
import struct
import tempfile
import warnings
from collections.abc import Callable, Iterator, MutableMapping
from pathlib import Path
from typing import Any

import numpy as np


class Unmemoizable(Exception):
    """Something in a check's exchange that has no exact digest."""


def digest(x: Any) -> Any:
    """An exact, hashable digest of plain data and numpy arrays (type, dtype, shape, bits).

    Raises
    ------
    Unmemoizable
        For anything else (objects, callables, object arrays).
    """
    if x is None or isinstance(x, bool | int | str | bytes):
        return (type(x).__name__, x)
    if isinstance(x, float):
        return ("float", struct.pack("<d", x))
    if isinstance(x, np.ndarray):
        if x.dtype.hasobject:
            raise Unmemoizable("object array")
        data = np.ascontiguousarray(x).tobytes()
        return ("nd", type(x).__qualname__, x.dtype.str, x.shape,
                hashlib.blake2b(data, digest_size=20).digest())
    if isinstance(x, np.generic):
        return ("np", type(x).__qualname__, x.dtype.str, x.tobytes())
    if isinstance(x, tuple | list):
        return (type(x).__name__, tuple(digest(v) for v in x))
    if isinstance(x, dict) and type(x) is dict:
        return ("dict", tuple((digest(k), digest(v)) for k, v in x.items()))
    if isinstance(x, set | frozenset):
        return (type(x).__name__, tuple(sorted(digest(v) for v in x)))
    if isinstance(x, np.dtype):
        return ("dtype", x.str)
    if isinstance(x, Path):
        return ("path", str(x))
    raise Unmemoizable(type(x).__name__)


# Arguments: a file path is its name and contents; the replay writes a fresh copy ----------

@dataclasses.dataclass(frozen=True)
class _File:
    """An input file that existed at the call: replayed at the same path if it still holds
    the same bytes, else as a fresh copy under the same name."""

    name: str
    data: bytes
    as_path: bool
    original: str


@dataclasses.dataclass(frozen=True)
class _Out:
    """A path that named no file at the call (an output): replayed as a fresh path of the
    same name; its bytes after the call are part of the output."""

    name: str
    as_path: bool


def _is_path(a: Any) -> bool:
    return (isinstance(a, Path) or isinstance(a, str) and os.path.isabs(a)) \
        and len(str(a)) < 4096


def _arg(a: Any) -> tuple[Any, str | None]:
    """``a`` as a replay would pass it (a file by name and bytes), and the path it named."""
    if _is_path(a):
        p = Path(a)
        if p.is_file():
            return _File(p.name, _bytes_of(p), isinstance(a, Path), str(p)), str(p)
        if p.parent.is_dir() and not p.exists():
            return _Out(p.name, isinstance(a, Path)), str(p)
    return a, None


def _bytes_of(path: str | Path, unreadable: Any = Unmemoizable) -> bytes | None:
    """The bytes of the regular file ``path`` (None if there is none), read through
    :func:`safe_io.read_bytes`; a file it refuses raises :class:`Unmemoizable` (or gives
    ``unreadable``, when that is not the exception)."""
    from safe_io import ReadError, read_bytes

    if not Path(path).is_file():
        return None
    try:
        return read_bytes(path)
    except ReadError:
        if unreadable is Unmemoizable:
            raise Unmemoizable(f"unreadable file {Path(path).name}") from None
        return unreadable


def _kept(stored: Any) -> Any:
    """A copy of an argument that the check may change after the call."""
    if isinstance(stored, np.ndarray | tuple | list | dict):
        return copy.deepcopy(stored)
    return stored


def _size(stored: Any) -> int:
    if isinstance(stored, np.ndarray):
        return stored.nbytes
    if isinstance(stored, _File):
        return len(stored.data)
    if isinstance(stored, tuple | list):
        return sum(_size(v) for v in stored)
    return 0


def _arg_digest(stored: Any) -> Any:
    if isinstance(stored, _File):
        return ("file", stored.name, hashlib.blake2b(stored.data, digest_size=20).digest())
    if isinstance(stored, _Out):
        return ("out", stored.name)
    return digest(stored)


@dataclasses.dataclass
class _Call:
    name: str
    args: tuple
    kwargs: dict
    inputs: Any            # digest of the arguments
    output: Any            # digest of the result (and of the files it wrote)


@dataclasses.dataclass
class _Attr:
    name: str
    value: Any             # digest, or ("missing",)


@dataclasses.dataclass
class _Has:
    key: Any
    present: bool


@dataclasses.dataclass
class _Get:
    key: Any
    value: Any             # digest


@dataclasses.dataclass
class _Set:
    key: Any
    value: Any             # the object (plain data), or None when it is a call's output:
    call: int | None = None    # that call's index (so the memo keeps no images)
    bits: Any = None           # and its digest when it was cached (after any change)


@dataclasses.dataclass
class _Entry:
    events: list
    outcome: Any
    rendered: list[str]
    judged: dict


@dataclasses.dataclass
class MemoStats:
    """What a memo did: outcomes recorded, reused, and replays that did not match."""

    recorded: int = 0
    reused: int = 0
    replayed_and_ran: int = 0
    not_recordable: int = 0


class VerdictMemo:
    """Recorded check exchanges and outcomes, reused when a replay matches bit for bit.

    Parameters
    ----------
    per_key : int
        Recorded variants kept per key (the newest first).
    max_input_bytes : int
        Largest total size of array inputs one record may keep (larger: not recorded).
    """

    def __init__(self, per_key: int = 8, max_input_bytes: int = 8 << 20) -> None:
        self._entries: dict[Any, list[_Entry]] = {}
        self.per_key = per_key
        self.max_input_bytes = max_input_bytes
        self.stats = MemoStats()

    def run(self, name: str, subject: Any, ctx: Any, timeout: Any,
            func: Callable[[Any], Any]) -> Any:
        """``func(subject)`` (the check), or its recorded outcome when a replay of a
        recorded exchange against ``subject`` matches throughout. ``func`` is given a view
        of ``subject`` that records what the check reads and calls."""
        key = (name, ctx.seeds, timeout, type(subject), tuple(sorted(np.geterr().items())),
               repr(warnings.filters))
        answers: list[tuple[Any, Any]] = []   # calls made by replays: (inputs, result)
        for entry in self._entries.get(key, ()):
            if _replay(entry, subject, ctx, answers):
                self.stats.reused += 1
                ctx.rendered.update(dict.fromkeys(entry.rendered))
                ctx.judged.update(copy.deepcopy(entry.judged))
                return copy.deepcopy(entry.outcome)
        if key in self._entries:
            self.stats.replayed_and_ran += 1
        log = _Log(answers, self.max_input_bytes)
        cache = ctx.cache
        ctx.cache = _RecordingCache(cache, log)
        for method in ("artifact_dir", "shown_dir"):  # a path of this run: not reusable
            setattr(ctx, method, _breaking(getattr(ctx, method), log))
        try:
            out = func(_Recorder(subject, "", log))
        finally:
            ctx.cache = cache
            del ctx.artifact_dir, ctx.shown_dir
        log.close()
        if log.broken or ctx.saved or not _plain_outcome(out):
            self.stats.not_recordable += 1
            return out
        entry = _Entry(log.events, copy.deepcopy(out), list(ctx.rendered),
                       copy.deepcopy(ctx.judged))
        self._entries[key] = [entry, *self._entries.get(key, [])][:self.per_key]
        self.stats.recorded += 1
        return out


def _breaking(method: Callable, log: _Log) -> Callable:
    def named(*args: Any) -> Any:
        log.broken = True
        return method(*args)
    return named


def _plain_outcome(out: Any) -> bool:
    from .results import Outcome

    if not isinstance(out, Outcome):
        return False
    try:
        digest((out.passed, out.worst_error, out.bound, out.counterexample, out.cases,
                out.message, out.details, out.bound_kind, out.scenes))
    except Unmemoizable:
        return False
    return True


# Recording ------------------------------------------------------------------------------

class _Log:
    """One check's exchange as it runs; ``broken`` once anything in it has no exact
    record. Calls are first answered from ``answers`` (those the replays made)."""

    def __init__(self, answers: list, budget: int) -> None:
        self.events: list = []
        self.broken = False
        self.answers = answers
        self.budget = budget
        self.outs: list[str] = []
        self.results: list = []   # what the recorded calls returned, while the check runs

    def close(self) -> None:
        """End of the check: a file it had written that is still there is an effect the
        replay would not repeat, so the record is dropped."""
        if any(Path(p).exists() for p in self.outs):
            self.broken = True


#: Attributes of the subject handed through unrecorded (the runner's own link to it).
_UNRECORDED = frozenset({"context"})


class _Recorder:
    """Stands in for the subject (``prefix`` "") or its implementation (``"impl."``) while
    a check runs: forwards every attribute read and call, and logs them."""

    def __init__(self, target: Any, prefix: str, log: _Log) -> None:
        object.__setattr__(self, "_target", target)
        object.__setattr__(self, "_prefix", prefix)
        object.__setattr__(self, "_log", log)

    def __setattr__(self, name: str, value: Any) -> None:
        self._log.broken = True
        setattr(self._target, name, value)

    def __getattr__(self, name: str) -> Any:
        log, path = self._log, self._prefix + name
        try:
            value = getattr(self._target, name)
        except AttributeError:
            log.events.append(_Attr(path, ("missing",)))
            raise
        if name in _UNRECORDED and not self._prefix:
            return value
        if name == "impl" and not self._prefix:
            return _Recorder(value, "impl.", log)
        if callable(value):
            log.events.append(_Attr(path, ("callable",)))
            return lambda *a, **k: self._call(path, value, a, k)
        try:
            log.events.append(_Attr(path, digest(value)))
        except Unmemoizable:
            log.broken = True
        return value

    def _call(self, name: str, method: Callable, args: tuple, kwargs: dict) -> Any:
        log = self._log
        if log.broken and not log.answers:
            return method(*args, **kwargs)
        try:
            stored = [_arg(a) for a in args]
            kstored = {k: _arg(v) for k, v in kwargs.items()}
            inputs = (name, tuple(_arg_digest(s) for s, _ in stored),
                      tuple((k, _arg_digest(s)) for k, (s, _) in kstored.items()))
        except Unmemoizable:
            log.broken = True
            log.answers.clear()  # the replays' calls had exact inputs: this is another
            return method(*args, **kwargs)
        log.budget -= sum(_size(s) for s, _ in [*stored, *kstored.values()])
        if log.budget < 0:
            log.broken = True
        if not log.broken:  # the check may change its arrays once the call returns
            stored = [(_kept(s), p) for s, p in stored]
            kstored = {k: (_kept(s), p) for k, (s, p) in kstored.items()}
        outs = [p for s, p in [*stored, *kstored.values()] if isinstance(s, _Out)]
        if log.answers:
            done_inputs, result = log.answers.pop(0)
            if done_inputs == inputs and _UNREADABLE not in result[1]:  # a replay made it
                out_value, files = result
                for path, data in zip(outs, files, strict=True):
                    if data is not None:
                        Path(path).write_bytes(data)
                if isinstance(out_value, BaseException):
                    log.broken = True
                    raise out_value
                self._record(name, stored, kstored, inputs, out_value, files, outs)
                return out_value
            log.answers.clear()  # cannot happen for a deterministic check
            log.broken = True
        try:
            out_value = method(*args, **kwargs)
        except BaseException:
            log.broken = True
            raise
        try:
            files = [_bytes_of(p) for p in outs]
        except Unmemoizable:
            log.broken = True
            return out_value
        self._record(name, stored, kstored, inputs, out_value, files, outs)
        return out_value

    def _record(self, name, stored, kstored, inputs, out_value, files, outs) -> None:
        log = self._log
        if log.broken:
            return
        try:
            output = (digest(out_value), tuple(_bytes_digest(f) for f in files))
        except Unmemoizable:
            log.broken = True
            return
        log.outs.extend(outs)
        log.results.append(out_value)
        log.events.append(_Call(name, tuple(s for s, _ in stored),
                                {k: s for k, (s, _) in kstored.items()}, inputs, output))


def _bytes_digest(data: bytes | None) -> Any:
    return None if data is None else hashlib.blake2b(data, digest_size=20).digest()


def _immutable(value: Any) -> bool:
    if isinstance(value, np.ndarray):
        return not value.flags.writeable and not value.dtype.hasobject
    return value is None or isinstance(value, bool | int | float | str | bytes | np.generic)


class _RecordingCache(MutableMapping):
    """The run's render cache as a running check sees it: reads and writes recorded."""

    def __init__(self, real: dict, log: _Log) -> None:
        self._real, self._log = real, log

    def _note(self, event: Any) -> None:
        self._log.events.append(event)

    def _key(self, key: Any) -> Any:
        try:
            hash(key)
            digest(key)
        except (TypeError, Unmemoizable):
            self._log.broken = True
        return key

    def __contains__(self, key: object) -> bool:
        present = key in self._real
        self._note(_Has(self._key(key), present))
        return present

    def __getitem__(self, key: Any) -> Any:
        if key not in self._real:
            self._note(_Has(self._key(key), False))
        value = self._real[key]
        if not _immutable(value):  # a mutable entry could be changed without a record
            self._log.broken = True
        else:
            self._note(_Get(self._key(key), digest(value)))
        return value

    def __setitem__(self, key: Any, value: Any) -> None:
        if not _immutable(value):
            self._log.broken = True
        made = [k for k, r in enumerate(self._log.results) if r is value]
        if made and isinstance(value, np.ndarray) and not value.dtype.hasobject:
            self._note(_Set(self._key(key), None, made[-1], digest(value)))
        else:
            self._note(_Set(self._key(key), value))
        self._real[key] = value

    def __delitem__(self, key: Any) -> None:
        self._log.broken = True
        del self._real[key]

    def __iter__(self) -> Iterator[Any]:
        self._log.broken = True
        return iter(self._real)

    def __len__(self) -> int:
        self._log.broken = True
        return len(self._real)


# Replaying ------------------------------------------------------------------------------

def _resolve(subject: Any, path: str) -> Any:
    obj = subject
    for part in path.split("."):
        obj = getattr(obj, part)
    return obj


def _replay(entry: _Entry, subject: Any, ctx: Any, answers: list) -> bool:
    """Whether ``entry``'s exchange is what ``subject`` and ``ctx``'s cache give now; its
    calls are made (or taken from ``answers``, the earlier replays' calls, in order) and
    appended to ``answers``; its cache writes reach the cache only if all matched."""
    writes: dict[Any, Any] = {}
    cache = ctx.cache
    n_call = 0
    made: list = []
    for ev in entry.events:
        if isinstance(ev, _Call):
            if n_call < len(answers):
                done_inputs, result = answers[n_call]
                if done_inputs != ev.inputs:
                    return False
            else:
                result = _make_call(subject, ev)
                answers.append((ev.inputs, result))
            n_call += 1
            value, files = result
            made.append(value)
            if isinstance(value, BaseException) or _UNREADABLE in files:
                return False
            try:
                if (digest(value), tuple(_bytes_digest(f) for f in files)) != ev.output:
                    return False
            except Unmemoizable:
                return False
        elif isinstance(ev, _Attr):
            try:
                value = _resolve(subject, ev.name)
                now = ("callable",) if callable(value) else digest(value)
            except AttributeError:
                now = ("missing",)
            except Unmemoizable:
                return False
            if now != ev.value:
                return False
        elif isinstance(ev, _Has):
            if (ev.key in writes or ev.key in cache) != ev.present:
                return False
        elif isinstance(ev, _Get):
            value = writes[ev.key] if ev.key in writes else cache.get(ev.key, _MISSING)
            if value is _MISSING or not _immutable(value) or digest(value) != ev.value:
                return False
        elif isinstance(ev, _Set):
            if ev.call is None:
                writes[ev.key] = ev.value
            else:  # the cached array was that call's output, made read-only
                if digest(made[ev.call]) != ev.bits:
                    return False
                view = made[ev.call].view()
                view.setflags(write=False)
                writes[ev.key] = view
    cache.update(writes)
    return True


_MISSING = object()
#: An output file that :func:`safe_io.read_bytes` refused: the call cannot be answered.
_UNREADABLE = object()


def _make_call(subject: Any, ev: _Call) -> tuple[Any, list]:
    """Make a recorded call on ``subject`` with fresh copies of its file arguments."""
    tmp = Path(tempfile.mkdtemp(prefix="optics_checks_memo_"))
    try:
        outs: list[Path] = []

        def real(s: Any, k: int) -> Any:
            if isinstance(s, _File):
                if _bytes_of(s.original, None) == s.data:
                    return Path(s.original) if s.as_path else s.original
                d = tmp / f"in{k}"
                d.mkdir()
                p = d / s.name
                p.write_bytes(s.data)
                return p if s.as_path else str(p)
            if isinstance(s, _Out):
                d = tmp / f"out{k}"
                d.mkdir()
                outs.append(d / s.name)
                return outs[-1] if s.as_path else str(outs[-1])
            return copy.deepcopy(s)

        args = [real(s, k) for k, s in enumerate(ev.args)]
        kwargs = {n: real(s, len(args) + j) for j, (n, s) in enumerate(ev.kwargs.items())}
        try:
            value = _resolve(subject, ev.name)(*args, **kwargs)
        except Exception as exc:  # noqa: BLE001 - answered to the real run, which raises it
            value = exc
        files = [_bytes_of(p, _UNREADABLE) for p in outs]
        return value, files
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
