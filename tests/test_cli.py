"""The CLI entry point itself: version, help, and usage errors without a traceback."""

import subprocess
import sys

from jointlab import __version__


def test_version(cli):
    code, out, _ = cli(["--version"])
    assert code == 0 and out.strip() == f"jointlab {__version__}"
    assert __version__ != "0.0.0+unknown", "the installed package has a version"


def test_unknown_command_exits_2(cli):
    code, out, err = cli(["no-such-command"])
    assert code == 2 and "Traceback" not in out + err


def test_console_script_runs():
    proc = subprocess.run(
        [sys.executable, "-m", "jointlab.cli", "--version"],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert proc.returncode == 0 and proc.stdout.startswith("jointlab ")
