"""The nesting guard's shortcut: no regular-expression pass when no line holds both a
bracket and a string or comment start. It must give the token walk's depth either way,
and take the shortcut exactly when it may."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from safe_io import read
from tests.safe_io.test_nesting_depth import _walk

#: Lines of a scene-like text: bracket lines, string and comment lines, and lines that mix.
_BRACKETS = st.text(alphabet=st.sampled_from(list("[]{} a=1,.")), max_size=12)
_SKIPS = st.text(alphabet=st.sampled_from(list("\"'#\\ ab=é")), max_size=12)
_MIXED = st.text(alphabet=st.sampled_from(list("[]{}\"'#\\ a")), max_size=12)
_LINES = st.lists(st.one_of(_BRACKETS, _BRACKETS, _SKIPS, _MIXED, st.just('x = """'),
                            st.just("x = '''")), max_size=40)


def _sub_calls(monkeypatch) -> list:
    calls: list = []
    real = read._SKIPPED

    class Counting:
        def sub(self, repl, text):
            calls.append(len(text))
            return real.sub(repl, text)

    monkeypatch.setattr(read, "_SKIPPED", Counting())
    return calls


@pytest.mark.slow  # 1,500 hypothesis texts
@settings(max_examples=1500, deadline=None, derandomize=True)
@given(_LINES, st.sampled_from(["\n", "\r\n"]))
def test_same_depth_as_the_token_walk_on_lines(lines, end):
    text = end.join(lines)
    assert read.nesting_depth(text) == _walk(text)


@pytest.mark.slow  # 300 hypothesis texts
@settings(max_examples=300, deadline=None, derandomize=True)
@given(_LINES)
def test_the_shortcut_is_taken_exactly_when_no_line_mixes(lines):
    text = "\n".join(lines)
    mixes = '"""' in text or "'''" in text or any(
        set(line) & set("[]{}") and set(line) & set("\"'#") for line in lines)
    with pytest.MonkeyPatch.context() as m:
        calls = _sub_calls(m)
        assert read.nesting_depth(text) == _walk(text)
    assert bool(calls) == bool(mixes)


def test_cases_by_hand(monkeypatch):
    calls = _sub_calls(monkeypatch)
    # shortcut: brackets and strings on separate lines
    assert read.nesting_depth('[[objects]]\nshape = "sphere"\ncenter = [\n 1,\n]\n') == 2
    assert read.nesting_depth("a = [\n# a comment\n[[\n") == 3
    assert calls == []
    # a bracket inside a string, a comment or a multi-line string: the full pass
    for text, want in {'a = "]" [[': 2, "a = [ # ]\n[": 2, "a = '''\n]]]\n'''\n[[": 2,
                       'a = """\n[[[\n"""': 0, 'a = "[[[" \n': 0, "a = [\n# ]]]] [[[\n[[\n": 3,
                       }.items():
        assert read.nesting_depth(text) == _walk(text) == want, text
    assert len(calls) == 6
