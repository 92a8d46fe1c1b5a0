"""Campaign files: what they accept, and one line naming the field for what they do not."""

from __future__ import annotations

import pytest

from optics_checks.campaign.config import CampaignError, load_campaign, parse_memory
from optics_checks.campaign.task import build_tasks
from optics_checks.cli import main


def _write(tmp_path, text, name="c.toml"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


GOOD = """
[campaign]
name = "n"
only = ["reflection", "sampling"]
seeds = [[1, 2, 3, 4], [7, 8, 9, 10]]
timeout = 30
memory_limit = "1 GiB"

[[implementation]]
name = "ref"
impl = "reference"

[[adapters]]
directory = "subs"
"""


def test_a_good_file_gives_tasks_per_group_and_seed_set(tmp_path):
    (tmp_path / "subs").mkdir()
    (tmp_path / "subs" / "alice.py").write_text("def reflect(d, n):\n    return d\n")
    (tmp_path / "subs" / "_helper.py").write_text("")
    c = load_campaign(_write(tmp_path, GOOD))
    assert [i.name for i in c.implementations] == ["ref", "alice"]
    assert c.implementations[1].file == str((tmp_path / "subs" / "alice.py").resolve())
    assert c.memory_limit == 2**30 and c.timeout == 30.0
    tasks = build_tasks(c)
    # reflection once, sampling (statistical) once per seed set, for each implementation
    assert [(t["implementation"]["name"], t["group"], t["seed_set"]) for t in tasks] == [
        ("ref", "reflection", None), ("ref", "sampling", 0), ("ref", "sampling", 1),
        ("alice", "reflection", None), ("alice", "sampling", 0), ("alice", "sampling", 1)]
    assert len({t["id"] for t in tasks}) == 6
    assert build_tasks(c) == tasks  # ids are stable from run to run (resume)


@pytest.mark.parametrize("text, needle", [
    ("[campaign]\ntimeout = -1\n[[implementation]]\nimpl='reference'\n", "campaign.timeout"),
    ("[campaign]\nmemory_limit = 'lots'\n[[implementation]]\nimpl='reference'\n",
     "campaign.memory_limit"),
    ("[campaign]\nonly = ['nonsense']\n[[implementation]]\nimpl='reference'\n",
     "campaign.only: unknown check or group 'nonsense'"),
    ("[campaign]\nseeds = [1, 2]\n[[implementation]]\nimpl='reference'\n", "campaign.seeds"),
    ("[campaign]\ntimeuot = 3\n[[implementation]]\nimpl='reference'\n", "unknown key(s) timeuot"),
    ("[[implementation]]\nname = 'x'\n", "implementation[0].impl"),
    ("[[implementation]]\nimpl='reference'\nname='a'\n[[implementation]]\nimpl='reference'\n"
     "name='a'\n", "repeated: a"),
    ("[[adapters]]\ndirectory = 'nowhere'\n", "adapters[0].directory"),
    ("[campaign]\n", "no implementations"),
    ("[campaign\n", "TOML syntax error"),
])
def test_bad_files_name_the_field(tmp_path, text, needle):
    with pytest.raises(CampaignError, match=None) as err:
        load_campaign(_write(tmp_path, text))
    assert needle in str(err.value) and str(tmp_path) in str(err.value)
    assert "\n" not in str(err.value)


def test_seed_sets_must_match_the_checks_own_length(tmp_path):
    c = load_campaign(_write(tmp_path, "[campaign]\nseeds = [[1, 2]]\n[[implementation]]\n"
                                       "impl='reference'\n"))
    with pytest.raises(CampaignError, match=r"campaign.seeds\[0\]: expected 4 seeds"):
        build_tasks(c)


def test_memory_sizes():
    assert parse_memory("500MB") == 500 * 10**6 and parse_memory("2 GiB") == 2 * 2**30
    assert parse_memory(1234) == 1234
    with pytest.raises(CampaignError):
        parse_memory(True)


def test_cli_bad_campaign_exits_2_with_one_line(tmp_path, capsys):
    p = _write(tmp_path, "[campaign]\ntimeout = 'soon'\n[[implementation]]\nimpl='reference'\n")
    assert main(["campaign", str(p), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "campaign.timeout" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()
    assert main(["campaign", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "o")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["campaign", str(p), "--out", str(tmp_path / "no" / "o")]) == 2


@pytest.mark.parametrize("only", ["[]", "['']", "' '", "','", "['', ' ']"])
def test_an_empty_selection_is_refused(tmp_path, only):
    """Issue 29: a campaign whose only selects nothing would report 0 failures."""
    with pytest.raises(CampaignError, match="campaign.only: selects no check"):
        load_campaign(_write(tmp_path, f"[campaign]\nonly = {only}\n[[implementation]]\n"
                                       "impl='reference'\n"))


def test_a_bad_campaign_creates_no_out_directory(tmp_path):
    """Seed sets of the wrong length are refused before --out is created."""
    from optics_checks.cli import main

    path = _write(tmp_path, "[campaign]\nonly = ['sampling']\nseeds = [[1, 2]]\n"
                            "[[implementation]]\nimpl='reference'\n")
    assert main(["campaign", str(path), "--out", str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()
