"""docs/cli.md against the parser: every command of ``app/cli/commands.py`` has its section,
every option string of its argparse sub-parser (``app/cli/options/``) is in that section's
option table with the parser's default, and the ``sim --json`` keys it lists are the metrics'.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pytest

from app.cli.commands import COMMANDS
from app.cli.main import build_parser
from model.timedomain.metrics import METRIC_KEYS

DOC = Path(__file__).resolve().parents[1] / "docs" / "cli.md"
TEXT = DOC.read_text(encoding="utf-8")


def subparsers() -> dict[str, argparse.ArgumentParser]:
    (action,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(action.choices)


def section(command: str) -> str:
    """The text of ``## `emd-lab COMMAND``` up to the next section."""
    m = re.search(rf"^## `emd-lab {command}`$(.*?)(?=^## |\Z)", TEXT, re.M | re.S)
    assert m, f"docs/cli.md has no section for emd-lab {command}"
    return m.group(1)


def option_rows(command: str) -> dict[str, tuple[str, str]]:
    """Option string → (meaning, default) from the command's table."""
    rows = {}
    for m in re.finditer(r"^\| `(--[\w-]+)[^`]*` \| (.*) \| ([^|]*) \|$", section(command), re.M):
        rows[m.group(1)] = (m.group(2), m.group(3).strip())
    return rows


def test_every_command_has_a_section() -> None:
    names = [c.name for c in COMMANDS]
    assert sorted(names) == sorted(subparsers())
    assert {"serve", "sim", "freq", "reproduce", "explore", "strategies"} <= set(names)
    for name in names:
        section(name)


@pytest.mark.parametrize("command", [c.name for c in COMMANDS])
def test_every_option_is_documented_with_its_default(command: str) -> None:
    parser = subparsers()[command]
    rows = option_rows(command)
    documented = set()
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction):
            for option in action.option_strings:
                assert f"`{option}`" in TEXT, f"docs/cli.md does not mention {option}"
            continue
        for option in action.option_strings:
            assert option in rows, f"emd-lab {command} {option} is not in docs/cli.md's table"
            documented.add(option)
        default = rows[action.option_strings[0]][1]
        help_text = re.sub(r"\s+", " ", action.help or "")
        if action.required:
            assert default == "required", f"{command} {action.option_strings[0]}: required"
        elif action.nargs == 0 and action.default is False:
            assert default == "off", f"{command} {action.option_strings[0]}: a flag, off"
        elif action.default not in (None, []):
            assert default == f"`{action.default}`", (
                f"{command} {action.option_strings[0]}: page {default}, parser {action.default!r}"
            )
        elif default != "—":
            assert f"default {default}" in help_text, (
                f"{command} {action.option_strings[0]}: page says default {default!r}, "
                f"the help says {help_text!r}"
            )
    extra = set(rows) - documented
    assert not extra, f"docs/cli.md lists options emd-lab {command} does not have: {extra}"


def test_sim_json_keys_are_the_metrics() -> None:
    m = re.search(
        r"Metrics are taken after `--settle` seconds\. `--json` prints (.*?); with", TEXT, re.S
    )
    assert m
    assert set(re.findall(r"`(\w+)`", m.group(1))) == set(METRIC_KEYS)


# ---------------------------------------------------------------------- README.md
README = DOC.parents[1] / "README.md"
README_TEXT = README.read_text(encoding="utf-8")
MAX_README_LINES = 120


def test_readme_is_short_and_its_commands_exist() -> None:
    repo = README.parent
    assert len(README_TEXT.splitlines()) <= MAX_README_LINES
    for script in ("serve", "test"):
        assert f"    ./scripts/{script}\n" in README_TEXT
        assert (repo / "scripts" / script).stat().st_mode & 0o111, f"scripts/{script}"
    assert "    ./scripts/test --fast\n" in README_TEXT
    assert '"${1:-}" = "--fast"' in (repo / "scripts" / "test").read_text(encoding="utf-8")
    named = set(re.findall(r"`emd-lab ([a-z]+)", README_TEXT)) | set(
        re.findall(r"`(\w+)` \(", README_TEXT.split("**Command line**")[1].split("\n- ")[0])
    )
    commands = {c.name for c in COMMANDS}
    assert named and named <= commands, named - commands
    assert {"serve", "freq", "sim", "reproduce", "explore", "strategies"} <= named
    for link in re.findall(r"\]\(([^)#]+)\)", README_TEXT):
        assert (repo / link).exists(), f"README links to a missing {link}"


def test_readme_numbers_are_the_codes() -> None:
    """Every number the README's prose states, against where it comes from."""
    from model.timedomain.laws.registry import PAPER_LAWS
    from tests.test_architecture import MAX_LINES

    serve = {a.dest: a.default for a in subparsers()["serve"]._actions}
    url = re.search(r"http://([\d.]+):(\d+)", README_TEXT)
    assert url and (url.group(1), int(url.group(2))) == (serve["host"], serve["port"])
    words = {"two": 2, "three": 3, "four": 4, "five": 5}
    more = re.search(r"the paper's control laws and (\w+) more", README_TEXT)
    assert more and words[more.group(1)] == sum(not v for v in PAPER_LAWS.values())
    workers = re.search(r"on (\w+) pytest workers", README_TEXT)
    script = (README.parent / "scripts" / "test").read_text(encoding="utf-8")
    assert workers and f"pytest -n {words[workers.group(1)]} " in script
    lines = re.search(r"no module over (\d+)\s+lines", README_TEXT)
    assert lines and int(lines.group(1)) == MAX_LINES
    python = re.search(r"Quick start \(Python (\d+\.\d+)\)", README_TEXT)
    pyproject = (README.parent / "pyproject.toml").read_text(encoding="utf-8")
    assert python and f'requires-python = ">={python.group(1)}"' in pyproject
