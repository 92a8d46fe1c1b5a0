"""Bounded file reading and output-path safety shared by ``reference_tracer`` and
``optics_checks``.

Both packages read files from strangers (scenes, lab CSVs, campaign files, manifests,
PNGs) and write outputs next to them. This package holds the one standard they share
(docs/hostile-input.md, "One reader standard"): only regular files are read, never more
than a cap, text is UTF-8 without NUL characters, TOML and JSON are nested at most a
cap deep before their parsers recurse; and no output may be an input or another output
(:func:`refuse_clashes`). It imports neither package, so either may import it without
reaching into the other (tests/test_architecture.py).
"""

from .paths import PathClash, refuse_clashes
from .read import ReadError, parse_json, parse_toml, read_bytes, read_json, read_text, read_toml
from .text import key_name, one_line, show
from .write import OutputError, atomic_write, check_output, write_together

__all__ = ["OutputError", "PathClash", "ReadError", "atomic_write", "check_output",
           "key_name", "one_line", "parse_json", "parse_toml", "read_bytes", "read_json",
           "read_text", "read_toml", "refuse_clashes", "show", "write_together"]
