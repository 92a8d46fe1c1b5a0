"""Stable mutant ids and names: a registry per mutation profile, so that editing a tracer
file renumbers nothing and renames nothing.

The drivers (:mod:`benchmarks.mutation`, :mod:`benchmarks.mutation_render`) enumerate
mutation points by walking the files' syntax trees. A point's position (its running
number, its ``file:line:col-endline:endcol:kind:before->after#index`` key) moves whenever
a line above it is added; its **identity** does not. The identity of a point, free of
line numbers (docs/function-checks.md §4, "Mutant ids and names"):

* the file and the **scope**: the qualified name of the innermost enclosing function
  (``Torus.occludes``, ``outer.inner``), the class (``Sphere``) for a class-body
  statement, or ``<module>``;
* the change: kind, before, after and index (the position in a comparison chain);
* the node's normalised source text (``ast.unparse``; stored for the reader, as the
  context and path below determine it);
* its **context**: the normalised text of the innermost statement holding it (for a
  compound statement only the header part that holds it, e.g. an ``if``'s test), hashed,
  and the node's path inside it (fields and list positions), so ``x = 1`` and ``y = 1``
  differ, as do the two ``1`` of ``f(1, 1)``;
* the **ordinal** among the points of the scope whose identity is otherwise the same
  (a statement written twice in one function), in walk order.

The registry (``docs/data/mutation-ids-<profile>.jsonl``, one point a line, append-only)
holds for every point ever registered its id, its frozen **name** (the key it was first
published under: for the points of 056f94d the line-based key of that tree) and its
identity, and the **unit hash** of its source at registration: a hash of the enclosing
function's source lines (blank and comment-only lines do not count), or, outside every
function, of the statement directly in the module or class body that holds it (an import
line added at the top of a file makes no constant stale). :func:`assign` matches today's
points to it by identity: a matched point keeps its id and name while its line and column
are today's (they are what a mutation is applied at); an unmatched point gets a fresh id
above the largest ever issued and a fresh name (its line-based key, with ``@id`` appended
if that string already names a registered point); a registered point not found today is
**retired**, its id never reused. ``register`` appends the unmatched points; nothing is
ever renumbered.

A result row is **stale** (:func:`row_state`) when the unit hash it ran with (its
``source_hash``, or for a row without one, written before the registry, the registry's
hash: it ran on 056f94d) differs from today's: the code around the mutant changed, so
its verdict is no longer evidence. The drivers' ``--merge`` leaves stale rows out of the
score, lists them and prints the command that re-runs exactly them (``--stale``).

Usage::

    python benchmarks/mutation_ids.py status   --profile functions|render  # matched, new, retired
    python benchmarks/mutation_ids.py register --profile functions|render  # append the new points
    python benchmarks/mutation_ids.py check    --profile functions|render [ROWS …]
        # every published key (VERDICTS, the rows given) names a mutant of today, a retired
        # one, or nothing (listed); exit 1 when some names nothing or is ambiguous
    python benchmarks/mutation_ids.py translate --profile render --rev BRANCH [ROWS …]
        # keys (or rows, printed as JSON lines) made on BRANCH's tree without the
        # registry, with today's ids and names
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import hashlib
import json
import os
import subprocess
import sys
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data"
#: The tree every point of the first registry was registered at (and every result row
#: without a ``source_hash`` ran on).
BASE = "056f94d"

#: Nodes that hold statements without being one: a path into a compound statement's
#: header goes through them to the expression that holds the point.
_BLOCKS = (ast.excepthandler, ast.match_case)


def registry_path(profile_name: str) -> Path:
    """The registry file of a profile."""
    return DATA / f"mutation-ids-{profile_name}.jsonl"


class Place(NamedTuple):
    """What the walk knows about a node: the bare name of the innermost enclosing function
    (``<module>`` outside one), the qualified scope, the unit (the node whose source the
    unit hash covers), and the innermost statement with the path from it to the node."""

    func: str
    scope: str
    unit: ast.AST | None
    stmt: ast.AST | None
    path: tuple[tuple[str, int], ...]


def walk(tree: ast.Module, exclude: frozenset[str] = frozenset()
         ) -> Iterator[tuple[ast.AST, Place]]:
    """Every node once, depth first in source order, with its :class:`Place`; the functions
    named in ``exclude`` are skipped whole (the order and the ``func`` of the drivers'
    enumeration)."""
    stack: list[tuple[ast.AST, Place, bool]] = [
        (tree, Place("<module>", "<module>", None, None, ()), False)]
    while stack:
        node, place, in_func = stack.pop()
        is_func = isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
        if is_func and node.name in exclude:
            continue
        yield node, place
        if is_func or isinstance(node, ast.ClassDef):
            scope = node.name if place.scope == "<module>" else f"{place.scope}.{node.name}"
        else:
            scope = place.scope
        func = node.name if is_func else place.func
        inner = in_func or is_func
        body_unit = not in_func and isinstance(node, ast.Module | ast.ClassDef)
        children = []
        for field in node._fields:
            value = getattr(node, field, None)
            for i, c in (enumerate(value) if isinstance(value, list) else ((-1, value),)):
                if not isinstance(c, ast.AST):
                    continue
                if isinstance(c, ast.stmt):
                    unit = node if is_func else c if body_unit else place.unit
                    children.append((c, Place(func, scope, unit, c, ()), inner))
                else:
                    children.append((c, Place(func, scope, node if is_func else place.unit,
                                              place.stmt, (*place.path, (field, i))), inner))
        stack.extend(reversed(children))


class Hasher:
    """Cached texts and hashes of one file's units and statements."""

    def __init__(self, source: str = "") -> None:
        self._lines = source.splitlines()
        self._text: dict[int, str] = {}
        self._hash: dict[int, str] = {}

    def text(self, node: ast.AST) -> str:
        """``ast.unparse(node)``, once per node."""
        t = self._text.get(id(node))
        if t is None:
            t = self._text[id(node)] = ast.unparse(node)
        return t

    def unit_hash(self, unit: ast.AST | None) -> str:
        """A hash of the unit's source lines (decorators included; blank and comment-only
        lines and trailing blanks do not count, nor does where in the file it is)."""
        h = self._hash.get(id(unit))
        if h is None:
            text = ""
            if unit is not None:
                start = min([unit.lineno] + [d.lineno for d in
                                             getattr(unit, "decorator_list", ())])
                text = "\n".join(x.rstrip() for x in self._lines[start - 1:unit.end_lineno]
                                 if x.strip() and not x.lstrip().startswith("#"))
            h = self._hash[id(unit)] = hashlib.sha256(text.encode()).hexdigest()[:16]
        return h

    def context(self, stmt: ast.AST, path: Sequence[tuple[str, int]]) -> tuple[str, str]:
        """(hash of the context text, the path inside it): a simple statement is its own
        context; in a compound one, the header expression holding the node (reached through
        an ``except`` or ``case`` clause when the path passes one)."""
        node, head = stmt, type(stmt).__name__
        rest = list(path)
        compound = any(isinstance(v, list) and v and isinstance(v[0], ast.stmt)
                       for _, v in ast.iter_fields(stmt))
        while compound and rest:
            field, i = rest.pop(0)
            node = getattr(node, field) if i < 0 else getattr(node, field)[i]
            head += f".{field}" + (f"[{i}]" if i >= 0 else "")
            if not isinstance(node, _BLOCKS):
                break
        text = f"{head}: {self.text(node)}"
        digest = hashlib.sha256(text.encode()).hexdigest()[:16]
        return digest, "/".join(f"{f}[{i}]" if i >= 0 else f for f, i in rest)


@dataclasses.dataclass(frozen=True)
class Identity:
    """A point's location-free identity (see the module docstring)."""

    file: str
    scope: str
    kind: str
    before: str
    after: str
    index: int
    context: str
    path: str
    ordinal: int = 0
    #: For the reader only (the node's ``ast.unparse``, filled by :func:`register`): the
    #: context and the path determine it, and matching does not compute it.
    text: str = dataclasses.field(default="", compare=False)

    def fields(self) -> dict:
        return dataclasses.asdict(self)


def identity_of(entry: dict) -> Identity:
    """The :class:`Identity` of a registry entry."""
    return Identity(**{f.name: entry[f.name] for f in dataclasses.fields(Identity)})


def with_ordinals(idents: Iterable[Identity]) -> list[Identity]:
    """Each identity with its ordinal among the equal ones before it (walk order)."""
    seen: dict[Identity, int] = {}
    out = []
    for i in idents:
        k = seen.get(i, 0)
        seen[i] = k + 1
        out.append(dataclasses.replace(i, ordinal=k) if k else i)
    return out


def load(path: Path | None) -> list[dict]:
    """The entries of a registry file, in file order ([] without one). A row that is not a
    JSON object with the registry's fields raises ValueError naming the file and line."""
    if path is None or not path.is_file():
        return []
    out = []
    need = {"id", "name", "hash", *(f.name for f in dataclasses.fields(Identity))}
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        try:
            e = json.loads(line)
        except json.JSONDecodeError as err:
            raise ValueError(f"{path}: line {n}: not JSON ({err.msg})") from None
        if not isinstance(e, dict) or not need <= e.keys():
            raise ValueError(f"{path}: line {n}: not a registry entry (needs "
                             f"{', '.join(sorted(need))})")
        out.append(e)
    return out


@dataclasses.dataclass
class Assignment:
    """The result of :func:`assign`: per point (in the order given) its id, name and
    whether it was registered; the registered entries not found (retired)."""

    ids: list[int]
    names: list[str]
    registered: list[bool]
    retired: list[dict]


def assign(idents: Sequence[Identity], location_keys: Sequence[str],
           registry: Sequence[dict]) -> Assignment:
    """Match today's points (their identities, ordinals included, and line-based keys) to
    the registry: a matched point keeps id and name; the others get ids from one above the
    largest ever issued, in order, and their line-based key as name (``@id`` appended if a
    registered point already has that name)."""
    by_ident = {identity_of(e): e for e in registry}
    names = {e["name"] for e in registry}
    nxt = max((e["id"] for e in registry), default=-1) + 1
    ids, out_names, reg = [], [], []
    matched = set()
    for ident, loc in zip(idents, location_keys, strict=True):
        e = by_ident.get(ident)
        if e is not None:
            ids.append(e["id"])
            out_names.append(e["name"])
            reg.append(True)
            matched.add(e["id"])
            continue
        name = loc if loc not in names else f"{loc}@{nxt}"
        names.add(name)
        ids.append(nxt)
        out_names.append(name)
        reg.append(False)
        nxt += 1
    return Assignment(ids, out_names, reg, [e for e in registry if e["id"] not in matched])


def _since() -> str:
    try:
        return subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def register(profile, path: Path | None = None, since: str | None = None) -> list[dict]:
    """Append the profile's unregistered points to its registry (``path``, default the
    profile's), each with the id and name :func:`assign` gives it today, its identity and
    unit hash; the existing lines are kept byte for byte. Returns the appended entries."""
    from benchmarks import mutation

    path = path or profile.registry
    ms, idents, a = mutation.enumerate_points(profile, texts=True)
    new = [(m, i) for m, i, r in zip(ms, idents, a.registered, strict=True) if not r]
    if not new:
        return []
    since = since or _since()
    entries = [{"id": m.id, "name": m.key(), **i.fields(), "hash": m.source_hash,
                "since": since} for m, i in new]
    old = path.read_text(encoding="utf-8") if path.is_file() else ""
    if old and not old.endswith("\n"):
        old += "\n"
    tmp = path.with_name(path.name + ".tmp")
    lines = "".join(json.dumps(e, separators=(",", ":")) + "\n" for e in entries)
    tmp.write_text(old + lines, encoding="utf-8")
    os.replace(tmp, path)
    return entries


# -- result rows ------------------------------------------------------------------------

def row_state(row: dict, today: dict[str, object], registered: dict[str, dict]) -> str:
    """``current`` (ran on today's unit source), ``stale`` (its unit changed since; a row
    without a ``source_hash`` ran at :data:`BASE`, with the registry's hash; one for a
    point registered later, or not at all, without a hash is stale), ``retired`` (its
    point is gone), or ``unknown`` (its key names no point, registered or today's)."""
    key = row.get("key", "")
    m = today.get(key)
    if m is None:
        return "retired" if key in registered else "unknown"
    ran = row.get("source_hash")
    if not ran:
        e = registered.get(key)
        ran = e["hash"] if e is not None and e.get("since") == BASE else None
    return "current" if ran == m.source_hash else "stale"


def split_rows(rows_by_run: Iterable[Iterable[dict]], profile) -> tuple[
        list[dict], dict[str, dict], dict[str, dict], dict[str, dict]]:
    """The rows of several runs, in order, without the stale and retired ones, which are
    returned apart (one per key, the last seen; a stale row with today's id as
    ``today_id``), as are the rows of unknown keys (kept in the first list too, as the
    merges always kept them): a key with any current row is judged by its current rows
    only."""
    from benchmarks import mutation

    today = {m.key(): m for m in mutation.enumerate_mutants(profile)}
    registered = {e["name"]: e for e in load(profile.registry)}
    kept, stale, retired, unknown = [], {}, {}, {}
    for rows in rows_by_run:
        for r in rows:
            st = row_state(r, today, registered)
            if st == "stale":  # today's id: an old file may number by an old enumeration
                stale[r["key"]] = {**r, "today_id": today[r["key"]].id}
            elif st == "retired":
                retired[r["key"]] = r
            else:
                if st == "unknown":
                    unknown[r.get("key", "")] = r
                kept.append(r)
    fresh = {r.get("key") for r in kept}
    return kept, {k: r for k, r in stale.items() if k not in fresh}, retired, unknown


def report_split(stale: dict[str, dict], retired: dict[str, dict], unknown: dict[str, dict],
                 rerun: str, out=None) -> None:
    """Print the stale rows (and the command that re-runs exactly them), the retired and
    the unknown ones."""
    out = out or sys.stdout
    if stale:
        rows = sorted(stale.values(), key=lambda r: r["today_id"])
        ids = ",".join(str(r["today_id"]) for r in rows)
        print(f"{len(stale)} stale rows (the code of their function changed since they "
              f"ran), left out of the score; re-run exactly them:\n  {rerun} --ids {ids}\n"
              "  (or --stale with the same files), then merge again with that run's "
              ".jsonl added", file=out)
        for r in rows:
            print(f"  stale {r['today_id']} {r['key']} {r.get('function', '')} "
                  f"[{r.get('status', '')}]", file=out)
    if retired:
        print(f"{len(retired)} rows of retired mutants (their code is gone), left out of "
              "the score:", file=out)
        for r in sorted(retired.values(), key=lambda r: r["id"]):
            print(f"  retired {r['id']} {r['key']}", file=out)
    if unknown:
        print(f"{len(unknown)} rows whose key names no mutant, registered or today's "
              f"(kept as given): {', '.join(sorted(unknown)[:5])}"
              f"{' …' if len(unknown) > 5 else ''}", file=out)


def translate(profile, rev: str) -> dict[str, tuple[int, str] | None]:
    """Line-based keys of the tree at git revision ``rev`` (a branch that enumerated without
    the registry: its keys and ids are positions of its tree) → (id, name) today
    (:func:`translate_tree` of that revision's package)."""
    import tarfile
    import tempfile

    rel = profile.package.resolve().relative_to(ROOT)
    with tempfile.TemporaryDirectory(prefix="mutation_ids_") as tmp:
        tar = Path(tmp) / "tree.tar"
        with open(tar, "wb") as fh:
            subprocess.run(["git", "-C", str(ROOT), "archive", rev, str(rel)], stdout=fh,
                           stderr=subprocess.PIPE, text=True, check=True)
        with tarfile.open(tar) as tf:
            tf.extractall(tmp, filter="data")
        return translate_tree(profile, Path(tmp) / rel)


def translate_tree(profile, package: Path) -> dict[str, tuple[int, str] | None]:
    """Line-based keys of the profile's points in another copy of the package → (id, name)
    of the same point (by identity) today; None for a point today's tree does not have."""
    from benchmarks import mutation

    old = dataclasses.replace(profile, package=package, registry=None, files=tuple(
        f for f in profile.files if (package / f).is_file()))  # a file added since: none
    ms_then, ids_then, _ = mutation.enumerate_points(old)
    ms_now, ids_now, _ = mutation.enumerate_points(profile)
    now = {i: (m.id, m.key()) for m, i in zip(ms_now, ids_now, strict=True)}
    return {m.location_key(): now.get(i) for m, i in zip(ms_then, ids_then, strict=True)}


def translate_rows(rows: Iterable[dict], names: dict[str, tuple[int, str] | None]
                   ) -> Iterator[dict]:
    """Rows of a run on another tree with today's id and key (``ran_as``: the key and id
    they had); a row whose point is gone today keeps its key and gets ``"gone": true``.
    The row keeps no ``source_hash`` it did not have: without one it counts as run at
    :data:`BASE`, so a row of a function changed since is stale."""
    for r in rows:
        got = names.get(r.get("key", ""))
        if got is None:
            yield {**r, "gone": True}
        else:
            yield {**r, "id": got[0], "key": got[1], "ran_as": [r.get("id"), r.get("key")]}


# -- the command ------------------------------------------------------------------------

def _profile(name: str):
    from benchmarks import mutation, mutation_render

    return {"functions": mutation.FUNCTIONS, "render": mutation_render.PROFILE}[name]


def _verdict_keys(name: str) -> dict[str, str]:
    from benchmarks import mutation, mutation_render

    if name == "functions":
        return dict.fromkeys(mutation.VERDICTS, "mutation.py VERDICTS")
    return dict.fromkeys(mutation_render.VERDICTS, "mutation_render.py VERDICTS")


def check(profile, keys: dict[str, str]) -> dict[str, list[str]]:
    """Every published key (key → where it is from) classified: ``today`` (names a point
    of today), ``retired``, ``unknown`` (names nothing), and, among them, ``ambiguous``: a
    key that is one point's frozen name and another point's line-based key today (a row or
    verdict written on a tree without the registry may mean the second), and ``changed``:
    a point of today whose unit changed since it was registered (a verdict on it was
    argued on the older code)."""
    from benchmarks import mutation

    ms = mutation.enumerate_mutants(profile)
    today = {m.key(): m for m in ms}
    loc = {m.location_key(): m for m in ms}
    registered = {e["name"]: e for e in load(profile.registry)}
    out: dict[str, list[str]] = {"today": [], "retired": [], "unknown": [], "ambiguous": [],
                                 "changed": []}
    for k in keys:
        cls = "today" if k in today else "retired" if k in registered else "unknown"
        out[cls].append(k)
        if k in loc and loc[k].key() != k:
            out["ambiguous"].append(k)
        if k in today and k in registered and registered[k]["hash"] != today[k].source_hash:
            out["changed"].append(k)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("command", choices=("status", "register", "check", "translate"))
    ap.add_argument("--profile", choices=("functions", "render"), default="functions")
    ap.add_argument("--rev", help="translate: the git revision the keys or rows were made "
                                  "on (e.g. a branch merged since)")
    ap.add_argument("rows", nargs="*", help="check: result files (.jsonl or .json) whose "
                                            "keys to check besides the VERDICTS; translate: "
                                            "the result files to translate (rows to stdout) "
                                            "or, without any, print every key that changes")
    args = ap.parse_intermixed_args(argv)
    from benchmarks import mutation

    profile = _profile(args.profile)
    try:
        ms, _, a = mutation.enumerate_points(profile)
        if args.command == "register":
            new = register(profile)
            print(f"{profile.registry.relative_to(ROOT)}: {len(new)} points appended "
                  f"(ids {new[0]['id']}–{new[-1]['id']})" if new else
                  f"{profile.registry.relative_to(ROOT)}: nothing new to register")
            return 0
        if args.command == "translate":
            if not args.rev:
                print("mutation_ids.py: translate needs --rev", file=sys.stderr)
                return 2
            names = translate(profile, args.rev)
            if not args.rows:
                for k, got in names.items():
                    if got is None or got[1] != k:
                        print(f"{k} -> {got[1] if got else '(gone)'}")
                return 0
            for p in args.rows:
                for r in translate_rows(mutation.load_rows(p), names):
                    print(json.dumps(r))
            return 0
        reg = load(profile.registry)
        if args.command == "status":
            at = {e["id"]: e["hash"] for e in reg}
            new = [m for m, r in zip(ms, a.registered, strict=True) if not r]
            stale = [m for m in ms if m.id in at and m.source_hash != at[m.id]]
            print(f"{args.profile}: {len(ms)} points today, {len(ms) - len(new)} registered "
                  f"(of {len(reg)} ever), {len(new)} new, {len(a.retired)} retired, "
                  f"{len(stale)} in a unit changed since registration")
            for m in new:
                print(f"  new {m.id} {m.key()} {m.scope}")
            if new:
                print(f"  run the new ones: {mutation.RERUN[args.profile]} --ids "
                      + ",".join(str(m.id) for m in new))
            for e in a.retired:
                print(f"  retired {e['id']} {e['name']} {e['scope']}")
            return 0
        keys = _verdict_keys(args.profile)
        for p in args.rows:
            keys.update(dict.fromkeys((r["key"] for r in mutation.load_rows(p)), p))
        got = check(profile, keys)
    except (OSError, ValueError, KeyError, subprocess.CalledProcessError) as e:
        msg = e.stderr.strip() if isinstance(e, subprocess.CalledProcessError) else e
        print(f"mutation_ids.py: {msg}", file=sys.stderr)
        return 2
    print(f"{args.profile}: {len(keys)} published keys: {len(got['today'])} name a mutant "
          f"of today, {len(got['retired'])} a retired one, {len(got['unknown'])} nothing, "
          f"{len(got['ambiguous'])} ambiguous; {len(got['changed'])} name a point whose "
          "function changed since registration (re-argue its verdict, re-run its rows)")
    for cls in ("retired", "unknown", "ambiguous", "changed"):
        for k in got[cls]:
            print(f"  {cls} {k} ({keys[k]})")
    return 1 if got["unknown"] or got["ambiguous"] else 0


if __name__ == "__main__":
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    sys.exit(main())
