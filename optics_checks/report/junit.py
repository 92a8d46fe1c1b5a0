"""JUnit XML of a run record: one ``<testcase>`` per check, the format CI systems read.

Failures and errors carry the check's message and its counterexample; skips carry their
reason. Written with :mod:`xml.etree.ElementTree` and replaced atomically.
"""

from __future__ import annotations

import io
import json
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from .atomic import write_atomic


def junit_tree(record: dict[str, Any]) -> ET.ElementTree:
    """The ``<testsuites>`` tree of a run record (:func:`optics_checks.results.run_record`)."""
    rows = record["results"]
    counts = record["counts"]
    suites = ET.Element("testsuites", name="optics-checks", tests=str(len(rows)),
                        failures=str(counts["failed"]), errors=str(counts["error"]),
                        skipped=str(counts["skipped"]), time=f"{record['seconds']:.3f}")
    suite = ET.SubElement(suites, "testsuite", name=f"optics-checks: {record['implementation']}",
                          tests=str(len(rows)), failures=str(counts["failed"]),
                          errors=str(counts["error"]), skipped=str(counts["skipped"]),
                          time=f"{record['seconds']:.3f}", timestamp=record["started"])
    props = ET.SubElement(suite, "properties")
    for k in ("implementation", "spec", "dtype"):
        ET.SubElement(props, "property", name=k, value=str(record.get(k)))
    ET.SubElement(props, "property", name="schema_version", value=str(record["schema_version"]))
    for k, v in record["versions"].items():
        ET.SubElement(props, "property", name=f"version.{k}", value=v)
    for r in rows:
        case = ET.SubElement(suite, "testcase", name=r["name"],
                             classname=f"optics_checks.{r['group']}", time=f"{r['seconds']:.3f}")
        if r["status"] == "skipped":
            ET.SubElement(case, "skipped", message=r["message"])
        elif r["status"] in ("failed", "error"):
            tag = "failure" if r["status"] == "failed" else "error"
            el = ET.SubElement(case, tag, message=r["message"],
                               type="BoundExceeded" if tag == "failure" else "ImplementationError")
            body = [r["message"], f"worst error: {r['worst_error']}", f"bound: {r['bound']} "
                    f"({r['bound_kind']})", f"cases: {r['cases']}"]
            if r["counterexample"]:
                body.append("counterexample:")
                body.append(json.dumps(r["counterexample"], indent=2, ensure_ascii=False))
            el.text = "\n".join(body)
    ET.indent(suites)
    return ET.ElementTree(suites)


def write_junit(path: str | Path, record: dict[str, Any]) -> Path:
    """Write the JUnit XML of ``record`` to ``path`` (atomically: temporary file, rename)."""
    buf = io.BytesIO()
    junit_tree(record).write(buf, encoding="utf-8", xml_declaration=True)
    return write_atomic(path, buf.getvalue())
