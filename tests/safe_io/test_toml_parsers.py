"""The compiled tomli behind safe_io.parse_toml gives tomllib's values and tomllib's errors.

safe_io.read._toml_loads parses a large text with the compiled tomli (TOML 1.0, about
twice as fast) and hands anything it refuses to tomllib, which then gives the result or
the error. That is only sound if tomli never accepts what tomllib refuses and never
reads a value differently: these tests hold the two parsers to the same outcome on the
hostile fuzzer's scene inputs, on TOML 1.1 syntax (which tomllib 3.11 refuses), and on
large scene files; and they check that a large text's error is tomllib's own line.
"""

from __future__ import annotations

import tomllib

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings

import safe_io
from safe_io import read
from safe_io import text as safe_text
from tests.hostile.strategies import base_scene, scene_inputs

FAST = read.compiled_toml()
pytestmark = pytest.mark.skipif(FAST is None, reason="no compiled tomli < 2.4 installed")


def _canon(v):
    """A value with its types spelled out (floats by repr: -0.0, nan and 1 vs 1.0 count)."""
    if isinstance(v, dict):
        return ("table", tuple((k, _canon(x)) for k, x in v.items()))
    if isinstance(v, list):
        return ("array", tuple(_canon(x) for x in v))
    return (type(v).__name__, repr(v))


def _outcome(loads, text: str):
    try:
        return "ok", _canon(loads(text))
    except (tomllib.TOMLDecodeError, FAST.TOMLDecodeError):
        return "syntax", None
    except (ValueError, RecursionError) as e:
        return type(e).__name__, None


def _same(text: str) -> None:
    assert _outcome(FAST.loads, text) == _outcome(tomllib.loads, text), text[:300]


@settings(max_examples=400, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(scene_inputs())
@pytest.mark.slow  # 400 fuzzer scene inputs through both parsers
def test_same_outcome_on_the_fuzzers_scene_inputs(data):
    text = fuzzer_text(data)
    if text is not None:
        _same(text)


def fuzzer_text(data: str | bytes, encoding: str = "utf-8") -> str | None:
    """The text a fuzzer scene input gives a parser, or None: refused before any parser
    (not UTF-8, safe_io.read.decode; too large or too deep, the guard)."""
    raw = data.encode("utf-8", "surrogatepass") if isinstance(data, str) else data
    try:
        text = raw.decode(encoding)
    except UnicodeDecodeError:
        return None
    if len(text) > 1 << 20 or read.nesting_depth(text) > read.MAX_NESTING:
        return None
    return text


@pytest.mark.parametrize("text", [
    'a = { b = 1,\n c = 2 }',          # TOML 1.1: newlines in an inline table
    'a = { b = 1, }',                  # TOML 1.1: trailing comma in an inline table
    'a = "\\e"',                        # TOML 1.1: \e escape
    'a = "\\x41"',                      # TOML 1.1: \xHH escape
    'a = 07:32',                        # TOML 1.1: time without seconds
    'a = 1979-05-27T07:32Z',            # TOML 1.1: date-time without seconds
    'a = 1\na = 2', 'a = +nan', 'a = -0.0', 'a = 1_000', 'a = 1__0', 'a = 0x_1', 'a = 01',
    'a = 1e1000', 'a = .5', "a = '''x'''''", 'a = """x""""""', 'a = 9223372036854775808',
    'a = "\\uD800"', '[a]\n[a]', '[[a]]\n[a]', 'a.b = 1\n[a]\nc = 2', 'a = [1,,2]',
    'a = 1979-02-30', 'a = 24:00:00', 'a = "\r"', 'a = """\\\r\n x"""', "k = 'a\tb'",
])
def test_same_outcome_on_edges_of_the_grammar(text):
    _same(text)


def _big_scene(n: int) -> str:
    data = base_scene("all-shapes")
    obj = data["objects"][1]
    data["objects"] = [dict(obj, center=[i * 0.25, -i / 3.0, 1e-3 * i]) for i in range(n)]
    return tomli_w.dumps(data)


def test_a_large_scene_reads_the_same_and_goes_through_the_compiled_parser(monkeypatch):
    text = _big_scene(400)
    assert len(text) >= read.COMPILED_TOML_MIN_CHARS
    calls = []
    real = read.fast_toml()
    monkeypatch.setattr(read, "fast_toml", lambda: lambda t: calls.append(len(t)) or real(t))
    got = safe_io.parse_toml(text, "scene", max_bytes=len(text))
    assert calls == [len(text)]
    assert _canon(got) == _canon(tomllib.loads(text))


@pytest.mark.parametrize("tail", ["\nzz = [1,,2]\n", "\n[camera]\nfov = 30\n",
                                  "\nzz = " + "9" * 5000 + "\n", '\nzz = { a = 1,\n b = 2 }\n'])
def test_a_large_texts_error_is_tomllibs_line(tail):
    text = _big_scene(400) + tail
    with pytest.raises(safe_io.ReadError) as got:
        safe_io.parse_toml(text, "scene", max_bytes=len(text))
    try:
        tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        want = f"scene: TOML syntax error: {e}"
    except ValueError as e:
        want = f"scene: TOML value error: {safe_text.one_line(e, 120)}"
    assert str(got.value) == safe_text.one_line(want)
