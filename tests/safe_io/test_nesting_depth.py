"""safe_io.read.nesting_depth, the guard run before the TOML and JSON parsers, against a
token-by-token walk (the plain loop it replaced): the same depth on any text."""

from __future__ import annotations

import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from safe_io import read

#: Strings, comments and brackets, scanned left to right as one alternation.
_TOKENS = re.compile("|".join((
    r'"""[\s\S]*?"""', r"'''[\s\S]*?'''", r'"(?:\\.|[^"\\\n])*"', r"'[^'\n]*'", r"#[^\n]*",
    r"[\[\]{}]",
)))


def _walk(text: str) -> int:
    """The oracle: one step per bracket token, a stray closing bracket counting as none."""
    depth = deepest = 0
    for m in _TOKENS.finditer(text):
        c = m.group()
        if c in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif c in "]}":
            depth = max(depth - 1, 0)
    return deepest


#: Texts made of the characters that matter, with a little of everything else.
_TEXT = st.text(alphabet=st.sampled_from(list("[]{}\"'#\\\n ax=,é\r\t") + ["\ud800", "😀"]),
                max_size=200)


@pytest.mark.slow  # 3,000 hypothesis texts
@settings(max_examples=3000, deadline=None, derandomize=True)
@given(_TEXT)
def test_same_depth_as_the_token_walk(text):
    assert read.nesting_depth(text) == _walk(text)


def test_cases_by_hand():
    cases = {
        "": 0, "a = 1": 0, "[[[": 3, "]]][": 1, "a = [[1], {b = [2]}]": 3,
        'a = "[[["': 0, "a = '[[[' ": 0, "a = 1 # [[[": 0, 'a = """\n[[\n"""': 0,
        "a = '''\n[[\n'''": 0, 'a = "\\"[" ]': 0, 'a = "[\n[': 2, "# x\n[[a]]\n": 2,
        "]" * 5 + "[" * 4 + "]" + "[" * 3: 6,
    }
    for text, want in cases.items():
        assert _walk(text) == want, text
        assert read.nesting_depth(text) == want, text


def test_a_scene_sized_text():
    text = "[[objects]]\ncenter = [\n 1,\n 2,\n]\nname = \"a[b\" # ]]\n" * 20_000
    assert read.nesting_depth(text) == _walk(text) == 2
