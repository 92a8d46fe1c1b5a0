"""toml_rs in its TOML 1.0 mode, the first parser of a large text (safe_io.read.fast_toml),
accepts what tomllib accepts, refuses what it refuses, and reads the same values.

Anything it refuses goes to tomllib, which then words the error, so what must hold is:
never accepting a text tomllib refuses, and never reading a value, a type or a key
order differently. Held on the hostile fuzzer's scene inputs, on CPython's own tomllib
corpus (when the interpreter ships its tests), on TOML 1.1 syntax and grammar edges, on
numbers and on large scene files.
"""

from __future__ import annotations

import functools
import sys
import sysconfig
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import safe_io
from safe_io import read
from tests.hostile.strategies import scene_inputs
from tests.safe_io.test_toml_parsers import _big_scene, _canon, fuzzer_text

toml_rs = pytest.importorskip("toml_rs")
RS = functools.partial(toml_rs.loads, toml_version="1.0.0")


def _outcome(loads, text: str):
    try:
        return "ok", _canon(loads(text))
    except Exception:  # noqa: BLE001 - refused: which words, tomllib's fallback decides
        return "refused", None


def _same(text: str) -> None:
    assert _outcome(RS, text) == _outcome(tomllib.loads, text), text[:300]


def test_it_is_the_parser_large_texts_go_to():
    assert read.fast_toml().func is toml_rs.loads
    assert read.fast_toml().keywords == {"toml_version": "1.0.0"}


@settings(max_examples=400, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(scene_inputs())
@pytest.mark.slow  # 400 fuzzer scene inputs through both parsers
def test_same_outcome_on_the_fuzzers_scene_inputs(data):
    text = fuzzer_text(data, "utf-8-sig")  # as safe_io.read.decode
    if text is not None and not text.startswith("\ufeff"):  # a second BOM: not toml_rs's
        _same(text)


#: CPython's tomllib test corpus (Lib/test/test_tomllib/data: valid and invalid texts).
CORPUS = Path(sysconfig.get_paths()["stdlib"]) / "test" / "test_tomllib" / "data"


@pytest.mark.skipif(not CORPUS.is_dir(), reason="this Python ships no test_tomllib data")
def test_same_outcome_on_cpythons_tomllib_corpus():
    texts = []
    for p in sorted(CORPUS.rglob("*.toml")):
        try:
            texts.append(p.read_bytes().decode("utf-8"))
        except UnicodeDecodeError:
            continue
    assert len(texts) >= 50
    for text in texts:
        _same(text)


@pytest.mark.parametrize("text", [
    # TOML 1.1, refused by tomllib 3.11 (toml_rs's default grammar accepts them)
    'a = { b = 1,\n c = 2 }', 'a = { b = 1, }', 'a = "\\e"', 'a = "\\x41"', 'a = 07:32',
    'a = 1979-05-27T07:32Z',
    # dates and times
    'a = 07:32:00.1234567', 'a = 07:32:00.9999999', 'a = 1979-05-27T07:32:00.9999999Z',
    'a = 1979-05-27t07:32:00z', 'a = 1979-05-27 07:32:00-00:00', 'a = 1979-05-27T07:32:00+23:59',
    'a = 1979-05-27T07:32:00+24:00', 'a = 1979-05-27T07:32:60', 'a = 2000-02-29',
    'a = 1900-02-29', 'a = 0000-01-01', 'a = 1979-05-27T07:32:00.', 'a = 1979-02-30',
    'a = 24:00:00', 'a = 1979-05-27T07:32:00.123456789+01:00',
    # tables, arrays of tables, dotted keys
    '[a.b]\n[a]', '[a]\n[a.b]\n[a]', 'a = []\n[[a]]', 'a = {b=1}\n[a.c]', 'a = {b = 1}\na.c = 2',
    '[[a]]\n[a.b]\n[[a]]\n[a.b]', 'a.b = 1\na.b.c = 2', '[a]\nb.c = 1\n[a.b]',
    '[a.b.c]\n[a]\nb.c.d = 1', '[a]\n[[a.b]]\n[a.b]', '[a]\n[a]', '[[a]]\n[a]',
    'a.b = 1\n[a]\nc = 2', '"a" = 1\na = 2', "'a' = 1\n\"a\" = 2", 'a = 1\na = 2',
    'a = {a.b = 1, a = 2}', '[ a . b ]\nc=1', '[a]b=1', '[[ a ]]', '[ [a] ]',
    # strings, control characters, byte-order marks
    'a = "\\u0000"', 'a = "\\U0010FFFF"', 'a = "\\U00110000"', 'a = "\\uDFFF"', 'a = "\\uD800"',
    '# comment \x7f\na=1', '# \x01\n', 'a = "x\x7f"', "a = 'x\x7f'", 'a = """x\x7fy"""',
    'a = """\x0b"""', 'a = 1\r', 'a = "\r"', 'a = """\\   \n  b"""', 'a = """\\  x"""',
    'a = """\\\r\n x"""', "k = 'a\tb'", "a = '''x'''''", 'a = """x""""""', 'a = 1\n\ufeffb = 2',
    'a = "\ufeff"', ' = 1', '"" = 1', 'a b = 1',
    # numbers
    'a = 0o8', 'a = 0b2', 'a = +0x1', 'a = 1e+', 'a = 1.e1', 'a = 00.5', 'a = -0', 'a = -0.0',
    'a = 1_2_3.4_5e6_7', 'a = 1_.2', 'a = 1__0', 'a = 0x_1', 'a = 01', 'a = +nan', 'a = -inf',
    'a = 1e1000', 'a = .5', 'a = 9223372036854775807', 'a = 9223372036854775808',
    'a = -9223372036854775809', 'a = 0xFFFFFFFFFFFFFFFF', 'a = [1,,2]', 'a = [1, "a"]',
])
def test_same_outcome_on_edges_of_the_grammar(text):
    _same(text)


@pytest.mark.slow  # 500 generated numbers through two parsers
@settings(max_examples=500, deadline=None, derandomize=True)
@given(st.one_of(st.floats(allow_nan=False).map(repr),
                 st.from_regex(r"[+-]?[0-9]{1,25}(\.[0-9]{1,25})?([eE][+-]?[0-9]{1,3})?",
                               fullmatch=True)))
def test_same_numbers(number):
    _same(f"a = {number}\nb = [{number}, {number}]")


def test_a_large_scene_reads_the_same():
    text = _big_scene(400)
    assert _canon(RS(text)) == _canon(tomllib.loads(text))


def test_a_leading_byte_order_mark_goes_to_tomllib():
    text = "\ufeff" + _big_scene(400)
    assert _outcome(RS, text)[0] == "ok"  # toml_rs would skip it
    with pytest.raises(safe_io.ReadError, match="TOML syntax error"):
        safe_io.parse_toml(text, "scene", max_bytes=len(text))


@pytest.mark.parametrize("digits", ["9" * 4300, "9" * 4301, "9_" * 2200 + "9", "-" + "1" * 5000,
                                    "0x" + "f" * 3000, "1." + "5" * 5000])
def test_long_numbers_in_a_large_text_read_as_tomllib_reads_them(digits):
    # toml_rs reads a decimal integer of any length; tomllib's int() refuses more than
    # sys.get_int_max_str_digits() digits: such a text goes to tomllib
    text = _big_scene(400) + f"\nzz = {digits}\n"
    try:
        want = _canon(tomllib.loads(text))
    except ValueError:
        with pytest.raises(safe_io.ReadError, match="^scene: TOML value error: Exceeds"):
            safe_io.parse_toml(text, "scene", max_bytes=len(text))
    else:
        assert _canon(safe_io.parse_toml(text, "scene", max_bytes=len(text))) == want


@settings(max_examples=400, deadline=None, derandomize=True)
@given(st.text(alphabet=st.sampled_from(list("0123456789_a ")), max_size=300),
       st.integers(0, 40))
def test_long_digit_run_finds_exactly_the_runs(text, limit):
    import re

    want = limit > 0 and re.search(f"[0-9_]{{{limit + 1}}}", text) is not None
    assert read._long_digit_run(text, limit) == want


def test_a_failure_of_any_kind_goes_to_tomllib(monkeypatch):
    class Panic(BaseException):  # what a Rust panic raises through pyo3
        pass

    def panics(text):
        raise Panic

    text = _big_scene(400)
    monkeypatch.setattr(read, "fast_toml", lambda: panics)
    assert _canon(safe_io.parse_toml(text, "scene", max_bytes=len(text))) == \
        _canon(tomllib.loads(text))
    assert sys.exc_info() == (None, None, None)


@pytest.mark.parametrize("case", ["plain", "bom", "digits", "address space", "data"])
def test_which_parser_a_large_text_goes_to(monkeypatch, case):
    import resource

    text = _big_scene(400)
    if case == "bom":
        text = "\ufeff" + text
    if case == "digits":
        text += "\nzz = " + "7" * 4301 + "\n"
    if case in ("address space", "data"):
        limited = resource.RLIMIT_AS if case == "address space" else resource.RLIMIT_DATA
        real = resource.getrlimit
        small = (1 << 30) + read.RUST_TOML_BYTES_PER_CHAR * len(text) - 1
        monkeypatch.setattr(resource, "getrlimit",
                            lambda which: (small, small) if which == limited else real(which))
    got = read._fast_parser(text)
    if case == "plain":
        assert got is read.fast_toml() and got.func is toml_rs.loads
    else:
        tomli = read.compiled_toml()
        assert got == (None if tomli is None else tomli.loads)
