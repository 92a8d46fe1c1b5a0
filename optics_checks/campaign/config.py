"""``CAMPAIGN.toml``: which implementations, which checks, which seeds, what limits.

The format (docs/reports.md, "Campaign file")::

    [campaign]
    name = "course 2026"
    only = ["reflection", "snell", "sampling"]  # groups or checks (default: all groups)
    seeds = [[1, 2, 3], [4, 5, 6]]              # seed sets for the statistical checks
    timeout = 120                                # seconds per task
    memory_limit = "2 GiB"                       # growth of a worker's memory per task

    [[implementation]]
    name = "reference"
    impl = "optics_checks.adapters.reference:ReferenceAdapter"

    [[adapters]]                                 # every *.py file of a folder
    directory = "submissions"                    # relative to the campaign file
    object = "Adapter"                           # default: the module itself

Every error is one line naming the field (:class:`CampaignError`).
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import safe_io

from ..messages import one_line, show

#: Defaults of the ``[campaign]`` table.
DEFAULT_TIMEOUT = 300.0
DEFAULT_MEMORY = 4 * 2**30

_UNITS = {"": 1, "b": 1, "kb": 10**3, "mb": 10**6, "gb": 10**9, "kib": 2**10, "mib": 2**20,
          "gib": 2**30}


#: Largest campaign file read (bytes): a campaign lists a few hundred implementations.
MAX_CAMPAIGN_BYTES = 1 << 20

#: Most seed sets and seeds in one set (each seed set is a run of the statistical checks).
MAX_SEED_SETS = 1000
MAX_SEED = (1 << 64) - 1


class CampaignError(ValueError):
    """A campaign file that cannot be used; the message names the field (one line)."""

    def __init__(self, message: str):
        super().__init__(one_line(message))


@dataclasses.dataclass(frozen=True)
class ImplSpec:
    """One implementation: a ``module:object`` spec, or a file with an optional object."""

    name: str
    impl: str | None = None  # "package.module:object"
    file: str | None = None  # absolute path of an adapter file
    object: str | None = None  # attribute of the file's module (None: the module)

    def describe(self) -> str:
        if self.impl:
            return self.impl
        return f"{self.file}:{self.object}" if self.object else str(self.file)


@dataclasses.dataclass(frozen=True)
class Campaign:
    """A parsed campaign file."""

    name: str
    implementations: tuple[ImplSpec, ...]
    only: tuple[str, ...] | None
    seeds: tuple[tuple[int, ...], ...] | None
    timeout: float
    memory_limit: int
    path: Path


def parse_memory(value: Any, field: str = "memory_limit") -> int:
    """Bytes from an int or a string such as ``"2 GiB"`` / ``"500MB"``."""
    if isinstance(value, int) and not isinstance(value, bool) and value > 0:
        return value
    if isinstance(value, str):
        m = re.fullmatch(r"\s*([0-9]+(?:\.[0-9]+)?)\s*([a-zA-Z]*)\s*", value)
        if m and m.group(2).lower() in _UNITS and float(m.group(1)) > 0:
            return int(float(m.group(1)) * _UNITS[m.group(2).lower()])
    raise CampaignError(f"{field}: expected a positive size such as 2000000000 or \"2 GiB\", "
                        f"got {show(value)}")


def _string(table: dict, key: str, where: str, required: bool = True) -> str | None:
    v = table.get(key)
    if v is None and not required:
        return None
    if not isinstance(v, str) or not v.strip():
        raise CampaignError(f"{where}.{key}: expected a non-empty string, got {show(v)}")
    return v.strip()


def load_campaign(path: str | Path) -> Campaign:
    """Read and validate a campaign file.

    Raises
    ------
    CampaignError
        With one line naming the file and field at fault.
    """
    path = Path(path)
    data = safe_io.read_toml(path, str(path), max_bytes=MAX_CAMPAIGN_BYTES,
                             error=CampaignError)
    try:
        return _campaign(data, path)
    except CampaignError as exc:
        raise CampaignError(f"{path}: {exc}") from None


def _campaign(data: dict, path: Path) -> Campaign:
    unknown = sorted(set(data) - {"campaign", "implementation", "adapters"})
    if unknown:
        raise CampaignError(f"unknown table(s) {', '.join(unknown)}; expected [campaign], "
                            f"[[implementation]], [[adapters]]")
    head = data.get("campaign", {})
    if not isinstance(head, dict):
        raise CampaignError("campaign: expected a table")
    bad = sorted(set(head) - {"name", "only", "seeds", "timeout", "memory_limit"})
    if bad:
        raise CampaignError(f"campaign: unknown key(s) {', '.join(bad)}")
    name = _string(head, "name", "campaign", required=False) or path.stem
    only = head.get("only")
    if only is not None:
        if isinstance(only, str):
            only = [only]
        if not (isinstance(only, list) and all(isinstance(o, str) for o in only)):
            raise CampaignError(f"campaign.only: expected a list of group or check names, "
                                f"got {show(only)}")
        from ..registry import select

        names = [w for item in only for w in item.split(",") if w.strip()]
        try:
            chosen = select(only) if names else []
        except KeyError as exc:
            raise CampaignError(f"campaign.only: {exc.args[0]}") from None
        if not chosen:  # an empty selection must not pass as "0 failed"
            raise CampaignError(f"campaign.only: selects no check (got {show(only)}); name "
                                "groups or checks, or leave only out to run all groups")
        only = tuple(only)
    seeds = head.get("seeds")
    if seeds is not None:
        ok = isinstance(seeds, list) and 0 < len(seeds) <= MAX_SEED_SETS and all(
            isinstance(s, list) and 0 < len(s) <= MAX_SEED_SETS
            and all(isinstance(x, int) and not isinstance(x, bool) and 0 <= x <= MAX_SEED
                    for x in s) for s in seeds)
        if not ok:
            raise CampaignError(f"campaign.seeds: expected a list of at most {MAX_SEED_SETS} "
                                f"lists of integers from 0 to 2**64 - 1, e.g. [[1, 2, 3, 4]], "
                                f"got {show(seeds)}")
        seeds = tuple(tuple(s) for s in seeds)
    timeout = head.get("timeout", DEFAULT_TIMEOUT)
    if isinstance(timeout, bool) or not isinstance(timeout, int | float) \
            or not 0 < timeout <= 1e9:
        raise CampaignError(f"campaign.timeout: expected a positive number of seconds, "
                            f"got {show(timeout)}")
    memory = parse_memory(head.get("memory_limit", DEFAULT_MEMORY), "campaign.memory_limit")
    impls = _implementations(data, path.parent)
    names = [i.name for i in impls]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise CampaignError(f"implementation names must be unique; repeated: {', '.join(dup)}")
    if not impls:
        raise CampaignError("no implementations: add [[implementation]] or [[adapters]]")
    return Campaign(name, tuple(impls), only, seeds, float(timeout), memory, path)


def _tables(data: dict, key: str, allowed: set[str]) -> Iterator[tuple[str, dict]]:
    """``(where, table)`` for each ``[[key]]`` table, its keys checked against ``allowed``."""
    entries = data.get(key, [])
    if not isinstance(entries, list):
        raise CampaignError(f"{key}: expected [[{key}]] tables")
    for k, e in enumerate(entries):
        where = f"{key}[{k}]"
        if not isinstance(e, dict):
            raise CampaignError(f"{where}: expected a table")
        bad = sorted(set(e) - allowed)
        if bad:
            raise CampaignError(f"{where}: unknown key(s) {', '.join(bad)}")
        yield where, e


def _implementations(data: dict, base: Path) -> list[ImplSpec]:
    out = []
    for where, e in _tables(data, "implementation", {"name", "impl"}):
        spec = _string(e, "impl", where)
        name = _string(e, "name", where, required=False) or spec
        out.append(ImplSpec(name, impl=spec))
    for where, e in _tables(data, "adapters", {"directory", "object"}):
        folder = (base / _string(e, "directory", where)).resolve()
        if not folder.is_dir():
            raise CampaignError(f"{where}.directory: {str(folder)!r} is not a directory")
        obj = _string(e, "object", where, required=False)
        files = sorted(p for p in folder.glob("*.py") if not p.name.startswith("_"))
        if not files:
            raise CampaignError(f"{where}.directory: no *.py adapter files in {str(folder)!r}")
        out += [ImplSpec(p.stem, file=str(p), object=obj) for p in files]
    return out
