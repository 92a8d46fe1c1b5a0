"""``optics-checks lab``: compare optics-bench measurements with theory and the tracer.

Commands (each reads one CSV file; see ``docs/lab.md``):

``snell DATA.csv``
    fit the block's refractive index to incidence/refraction angle pairs;
``mirrors DATA.csv``
    compare counted images between hinged mirrors with the exact rule;
``critical DATA.csv``
    fit the refractive index to measured critical angles;
``prism DATA.csv``
    fit the refractive index to a prism's apex angle and minimum deviation.

Output is a table, or JSON with ``--json``; a PNG plot is written next to the CSV
(``--plot FILE`` elsewhere, ``--no-plot`` none). ``--simulate`` (snell, critical, prism)
traces the bench with an implementation through the protocol (``--impl``, default the
reference tracer; :mod:`.simulate`, :mod:`.prism`). Exit status: 0 on success (flagged
rows included), 1 when the traced bench disagrees with Snell's law (a bug of the
implementation), 2 for bad data or arguments, with a one-line message naming the row and
column.

Hook into a parent parser with :func:`add_lab_parser` and dispatch with
:func:`run_lab`; ``python -m optics_checks.lab`` runs the commands standalone.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from ..files import OutputError, atomic_write, check_target, write_together
from ..messages import one_line, plain
from .data import LabDataError

COMMANDS = ("snell", "mirrors", "critical", "prism")


def _index(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(v) and v > 0.0):
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number > 0")
    return v


def _add_commands(sub) -> None:
    helps = {"snell": "fit n to incidence/refraction angles (Snell's law)",
             "mirrors": "compare counted images between two hinged mirrors with the exact rule",
             "critical": "fit n to measured critical angles",
             "prism": "fit n to a prism's apex angle and minimum deviation"}
    for name in COMMANDS:
        p = sub.add_parser(name, help=helps[name], description=helps[name])
        p.add_argument("csv", metavar="DATA.csv", help="the measurements (CSV with a header)")
        p.add_argument("--json", action="store_true", help="print JSON instead of the table")
        p.add_argument("--json-file", metavar="FILE", help="also write the JSON report to FILE")
        p.add_argument("--plot", metavar="FILE",
                       help="write the PNG plot to FILE (default: next to DATA.csv)")
        p.add_argument("--no-plot", action="store_true", help="write no plot")
        if name != "mirrors":
            p.add_argument("--n", type=_index, metavar="VALUE",
                           help="use this refractive index instead of fitting one")
            p.add_argument("--simulate", action="store_true",
                           help="trace the bench with an implementation and compare")
            p.add_argument("--impl", metavar="SPEC", default="reference",
                           help="implementation --simulate traces with: package.module:object "
                                "or a built-in name (default: %(default)s)")
        p.set_defaults(lab_command=name)


def add_lab_parser(subparsers) -> argparse.ArgumentParser:
    """Add the ``lab`` command (snell, mirrors, critical, prism) to an argparse subparsers."""
    lab = subparsers.add_parser("lab", help="compare optics-bench measurements with theory",
                                description=plain(__doc__.splitlines()[0]))
    _add_commands(lab.add_subparsers(dest="lab_command", required=True, metavar="COMMAND"))
    return lab


# Output -------------------------------------------------------------------------------------

def _clean(v):
    """JSON-safe: NaN and infinities become None (JSON has neither)."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_clean(x) for x in v]
    return v


#: Reports with more rows than this are written without indentation: the indenting
#: encoder is pure Python and takes minutes on 10⁶ rows, the compact one seconds.
INDENT_MAX_ROWS = 10_000


def _json(payload: dict, plot_path: str | None) -> str:
    """The JSON report; NaN and infinities become null (JSON has neither)."""
    payload["plot"] = plot_path
    indent = 2 if len(payload.get("rows", ())) <= INDENT_MAX_ROWS else None
    try:
        return json.dumps(payload, indent=indent, allow_nan=False)
    except ValueError:  # a non-finite number somewhere: clean the slow way
        return json.dumps(_clean(payload), indent=indent, allow_nan=False)


def write_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and :func:`os.replace`."""
    atomic_write(path, lambda f: f.write(text), mode="w")


def _f(x, fmt="{:.2f}", none="-"):
    return none if x is None else fmt.format(x)


def _table(headers: list[str], rows: list[list[str]], left: int = 0) -> str:
    """Right-aligned columns, except the last ``left`` ones (text) left-aligned."""
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h)
              for i, h in enumerate(headers)]
    first_left = len(headers) - left

    def line(cells):
        return "  ".join(c.ljust(w) if i >= first_left else c.rjust(w)
                         for i, (c, w) in enumerate(zip(cells, widths, strict=True))).rstrip()

    return "\n".join([line(headers)] + [line(r) for r in rows])


def _fit_lines(res, what: str) -> list[str]:
    lines = []
    if res.fitted:
        scaled = ("sigma scaled by sqrt(chi2_red): no uncertainties given" if res.sigma_scaled
                  else "sigma from the given uncertainties, not scaled")
        lines.append(f"n = {res.n:.4f} +/- {res.n_sigma:.4f}   ({what}; {scaled})")
    else:
        lines.append(f"n = {res.n:.6g} (given with --n, not fitted)")
    if res.chi2_reduced is not None:
        lines.append(f"chi2_red = {res.chi2_reduced:.3f}   (chi2 = {res.chi2:.2f}, dof {res.dof})")
    elif res.reading_sigma_deg is not None:
        lines.append(f"chi2_red: n/a (reading error estimated from the scatter: "
                     f"{res.reading_sigma_deg:.3f} deg, dof {res.dof})")
    else:
        lines.append("chi2_red: n/a (no degrees of freedom)")
    return lines


def _snell_text(res, sim) -> str:
    n_in = sum(r["direction"] == "in" for r in res.rows)
    n_tir = sum(r["refraction_deg"] is None for r in res.rows)
    lines = [f"{res.path}: {len(res.rows)} rows ({n_in} in, {len(res.rows) - n_in} out, "
             f"{n_tir} with no refracted ray)"]
    lines += _fit_lines(res, "weighted least squares, effective variance")
    if res.critical_deg is not None:
        lines.append(f"critical angle asin(1/n) = {res.critical_deg:.2f} deg"
                     + (f" +/- {res.critical_sigma_deg:.2f}" if res.critical_sigma_deg else ""))
    if res.tir_lower_bound is not None:
        lines.append(f"TIR rows: n >= {res.tir_lower_bound:.4f}")
    if res.out_upper_bound is not None:
        lines.append(f"refracted 'out' rows: n <= {res.out_upper_bound:.4f}"
                     + ("  (the fit is at this bound)" if res.at_bound else ""))
    lines.append("")
    body = [[str(r["row"]), r["direction"], _f(r["incidence_deg"]),
             _f(r["refraction_deg"], none="none"),
             _f(r["predicted_deg"], none="TIR"), _f(r["residual_deg"], "{:+.2f}"),
             _f(r["sigma_eff_deg"]), _f(r["pull"], "{:+.2f}"), r["flag"]] for r in res.rows]
    lines.append(_table(["row", "dir", "incidence", "refraction", "predicted", "residual",
                         "sigma_eff", "pull", "flag"], body))
    lines.append("(degrees; residual = measured - predicted; for TIR rows pull = "
                 "(incidence - critical)/sigma)")
    flagged = res.outliers
    lines.append("flagged rows: " + (", ".join(map(str, flagged)) if flagged else "none")
                 + "  (outlier: |residual| > 3 sigma_eff)")
    if sim is not None:
        lines += ["", _sim_text(sim)]
    return "\n".join(lines)


def _sim_text(sim, measured: bool = True) -> str:
    from .simulate import RADIUS

    lines = [f"simulation: {sim.implementation}, half-cylinder n = {sim.n:.6g}, "
             f"radius {RADIUS:g}, ray aimed at the centre of the flat face"]
    body = [[str(r["row"]), r["direction"], _f(r["incidence_deg"], "{:.3f}")]
            + ([_f(r["measured_deg"], "{:.3f}", none="none")] if measured else [])
            + [_f(r["snell_deg"], "{:.6f}", "TIR"),
               (r["traced"] if r["traced_deg"] is None else f"{r['traced_deg']:.6f}"),
               _f(r["diff_rad"], "{:.1e}")] for r in sim.rows]
    lines.append(_table(["row", "dir", "incidence"] + (["measured"] if measured else [])
                        + ["Snell", "traced", "|traced-Snell| rad"], body))
    lines.append(f"worst |traced - Snell| = {sim.worst_rad:.2e} rad (row {sim.worst_row}); "
                 f"tolerance {sim.tolerance:g} rad: OK")
    return "\n".join(lines)


def _critical_text(res, sim) -> str:
    lines = [f"{res.path}: {len(res.rows)} critical-angle readings"]
    lines += _fit_lines(res, "weighted least squares on asin(1/n)")
    lines.append(f"critical angle asin(1/n) = {res.critical_deg:.2f} deg"
                 + (f" +/- {res.critical_sigma_deg:.2f}" if res.critical_sigma_deg else ""))
    lines.append("")
    body = [[str(r["row"]), _f(r["critical_deg"]), _f(r["sigma_deg"]), _f(r["n_row"], "{:.4f}"),
             _f(r["n_row_sigma"], "{:.4f}"), _f(r["residual_deg"], "{:+.2f}"),
             _f(r["pull"], "{:+.2f}"), r["flag"]] for r in res.rows]
    lines.append(_table(["row", "critical", "sigma", "n=1/sin", "sigma_n", "residual", "pull",
                         "flag"], body))
    flagged = res.outliers
    lines.append("flagged rows: " + (", ".join(map(str, flagged)) if flagged else "none")
                 + "  (outlier: |residual| > 3 sigma)")
    if sim is not None:
        lines += ["", "rays inside the block at each measured critical angle: TIR above "
                  f"asin(1/n) = {res.critical_deg:.3f} deg, refracted below",
                  _sim_text(sim, measured=False)]
    return "\n".join(lines)


def _mirrors_text(res) -> str:
    lines = [f"{res.path}: {len(res.rows)} rows",
             "exact rule (docs/verification-methods.md §7): N = ceil((180 - a)/t) + "
             "ceil((180 - t + a)/t) - [360/t is an even integer]",
             "(t = hinge angle, a = object angle from the first mirror, degrees)", ""]
    body = [[str(r["row"]), f"{r['angle_deg']:g}",
             f"{r['object_angle_deg']:g}" + (" (bisector)" if r["bisector"] else ""),
             str(r["measured"]), str(r["expected"]), f"{r['textbook']:.4g}", r["flag"],
             r["note"]] for r in res.rows]
    lines.append(_table(["row", "angle", "object angle", "counted", "exact", "360/t-1", "flag",
                         "note"], body, left=2))
    bad = res.mismatches
    lines.append("disagreements: " + (", ".join(f"row {k}" for k in bad) if bad else "none"))
    return "\n".join(lines)


def _payload(kind: str, res, sim) -> dict:
    if kind == "prism":
        from .prism import payload

        return payload(res, sim)
    if kind == "mirrors":
        return {"command": "mirrors", "file": res.path, "rows": res.rows,
                "mismatches": res.mismatches}
    keys = ["n", "n_sigma", "fitted", "chi2", "dof", "chi2_reduced", "sigma_scaled",
            "reading_sigma_deg", "critical_deg", "critical_sigma_deg"]
    if kind == "snell":
        keys += ["tir_lower_bound", "out_upper_bound", "at_bound"]
    out = {"command": kind, "file": res.path, **{k: getattr(res, k) for k in keys},
           "flagged": res.outliers, "rows": res.rows}
    if sim is not None:
        out["simulation"] = {"n": sim.n, "implementation": sim.implementation,
                             "tolerance_rad": sim.tolerance, "worst_rad": sim.worst_rad,
                             "worst_row": sim.worst_row, "rows": sim.rows}
    return out


# Running ------------------------------------------------------------------------------------

def _subject(args):
    """The implementation ``--simulate`` traces with (``--impl``)."""
    from ..protocol import Subject, load_implementation

    return Subject(load_implementation(args.impl))


def _compute(args):
    from .simulate import simulate

    sim = None
    if args.lab_command == "snell":
        from .snell import fit_snell, read_snell

        rows, given = read_snell(args.csv)
        res = fit_snell(rows, given, getattr(args, "n", None), path=args.csv)
        if args.simulate:
            sim = simulate([(r.row, r.direction, r.theta_i, r.theta_r) for r in rows], res.n,
                           _subject(args))
        return res, sim
    if args.lab_command == "prism":
        from .prism import fit_prism, read_prism, simulate_prism

        rows, given = read_prism(args.csv)
        res = fit_prism(rows, given, getattr(args, "n", None), path=args.csv)
        return res, (simulate_prism(res, _subject(args)) if args.simulate else None)
    if args.lab_command == "critical":
        from .critical import fit_critical, read_critical

        rows, given = read_critical(args.csv)
        res = fit_critical(rows, given, getattr(args, "n", None), path=args.csv)
        if args.simulate:  # light inside the block, at each measured critical angle
            sim = simulate([(r[0], "out", r[2], None) for r in rows], res.n, _subject(args))
        return res, sim
    from .mirrors_lab import compare_mirrors

    return compare_mirrors(args.csv), None


def run_lab(args: argparse.Namespace, prog: str = "optics-checks lab") -> int:
    """Run one lab command from parsed arguments; return the exit status (130 after
    Ctrl-C, 143 after SIGTERM: one line, and no output or temporary file left)."""
    from safe_io.signals import Terminated, sigterm_raises

    try:
        with sigterm_raises():
            return _run_lab(args, prog)
    except KeyboardInterrupt:
        print(f"{prog} {args.lab_command}: interrupted; no output written", file=sys.stderr)
        return 130
    except Terminated:
        print(f"{prog} {args.lab_command}: terminated; no output written", file=sys.stderr)
        return 143


def _run_lab(args: argparse.Namespace, prog: str) -> int:
    from safe_io.signals import raise_if_terminated

    from ..protocol import ImplementationError
    from .plots import PlotUnavailable, plot_writer
    from .simulate import SimulationMismatch, SimulationUnavailable

    kind = args.lab_command
    err = sys.stderr
    try:  # every output is checked before anything is computed or written
        from safe_io import PathClash, refuse_clashes

        plot_target = None if args.no_plot else (args.plot or Path(args.csv).with_suffix(".png"))
        try:  # no output is the CSV or the other output
            refuse_clashes([("DATA.csv", args.csv)],
                           [("--plot", plot_target), ("--json-file", args.json_file)])
        except PathClash as e:
            raise OutputError(str(e)) from None
        if not args.no_plot:
            plot = args.plot or Path(args.csv).with_suffix(".png")
            try:
                check_target(plot, "--plot")
            except OutputError as e:
                raise OutputError(f"cannot write plot: {e} (choose another with --plot FILE, "
                                  "or --no-plot)") from None
        if args.json_file:
            check_target(args.json_file, "--json-file")
        res, sim = _compute(args)
    except OutputError as e:
        print(f"{prog} {kind}: error: {e}", file=err)
        return 2
    except LabDataError as e:
        print(f"{prog} {kind}: error: {e}", file=err)
        return 2
    except ImplementationError as e:
        print(f"{prog} {kind}: error: bad --impl {args.impl!r}: {e}", file=err)
        return 2
    except SimulationUnavailable as e:
        print(f"{prog} {kind}: error: {e}", file=err)
        return 2
    except SimulationMismatch as e:
        print(f"{prog} {kind}: the traced bench disagrees with Snell's law: {e}", file=err)
        return 1
    outputs, plot_path = [], None
    if not args.no_plot:
        target = Path(args.plot) if args.plot else Path(args.csv).with_suffix(".png")
        try:
            outputs.append((target, plot_writer(kind, res, sim), "wb"))
            plot_path = str(target)
        except PlotUnavailable as e:
            raise_if_terminated()  # an import that a SIGTERM broke is not a missing library
            print(f"{prog} {kind}: note: {e}", file=err)
    text = _json(_payload(kind, res, sim), plot_path) if args.json or args.json_file else ""
    if args.json_file:
        outputs.append((args.json_file, lambda f: f.write(text + "\n"), "w"))
    try:  # the plot and the JSON file together: both are replaced or neither
        write_together(outputs)
    except OSError as e:
        print(f"{prog} {kind}: error: cannot write {one_line(repr(e.filename or ''))}: "
              f"{one_line(e.strerror or e)}", file=err)
        return 2
    if args.json:
        print(text)
    else:
        if kind == "snell":
            print(_snell_text(res, sim))
        elif kind == "critical":
            print(_critical_text(res, sim))
        elif kind == "prism":
            from .prism import text

            print(text(res, sim, _table))
        else:
            print(_mirrors_text(res))
        if plot_path:
            print(f"plot: {plot_path}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Standalone entry point (``python -m optics_checks.lab``); returns the exit status."""
    prog = "python -m optics_checks.lab"
    parser = argparse.ArgumentParser(prog=prog, description=plain(__doc__.splitlines()[0]))
    _add_commands(parser.add_subparsers(dest="lab_command", required=True, metavar="COMMAND"))
    return run_lab(parser.parse_args(argv), prog=prog)
