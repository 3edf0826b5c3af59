"""--help says what each command is and where its examples and docs are; studies by title."""

import re
from pathlib import Path

import pytest

from jointlab.commands.lab import TESTS

ROOT = Path(__file__).resolve().parents[1]
RUNS = ["shear", *TESTS]


def help_text(cli, argv: list[str]) -> str:
    code, out, err = cli([*argv, "--help"])
    assert code == 0, err
    # The rich help draws boxes and wraps lines: compare words only.
    return " ".join(re.sub(r"[│╭╮╰╯─]", " ", out).split())


@pytest.mark.parametrize("command", RUNS)
def test_run_commands_point_at_their_examples_and_docs(cli, command):
    text = help_text(cli, [command])
    assert "Examples: " in text and "examples/" in text and "Docs: docs/" in text
    assert "[default: no-overwrite]" in text and "--force" in text
    # Every file and doc the help names exists.
    for path in re.findall(r"(?:examples|docs)/[\w.-]+\.(?:toml|md)", text):
        assert (ROOT / path).exists(), path


def test_the_demo_says_what_it_runs_not_how_long(cli):
    text = help_text(cli, ["demo"])
    assert "few minutes" not in text
    assert "40 x 28 mm box of about 4,200 discs" in text and "1.5 mm" in text
    assert "Exploring micromechanical behaviors of soft rock joints" in text
    assert "[default: jointlab-demo]" in text


def test_the_demo_disc_count_in_its_help_is_the_estimate(cli):
    from jointlab.commands.checks import estimated_discs
    from jointlab.commands.shear import DEMO_CONFIG
    from jointlab.config import load_config
    from jointlab.lab.shear.config import ShearConfig

    n = estimated_discs(load_config(DEMO_CONFIG, ShearConfig))
    assert round(n, -2) == 4_200


@pytest.mark.parametrize(
    "argv", [[], ["profile"], ["profile", "generate"], ["profile", "estimate"], ["barton"]]
)
def test_no_internal_study_numbers(cli, argv):
    text = help_text(cli, argv)
    assert not re.search(r"paper\s*\d", text, re.IGNORECASE)
    assert "docs/" in text
