import pytest

from jointlab.cli import main


@pytest.fixture
def cli(capsys):
    """Run the ``jointlab`` command line in-process: ``cli(argv)`` returns (exit code, stdout,
    stderr)."""

    def run(argv: list[str]) -> tuple[int, str, str]:
        try:
            main(argv)
            code = 0
        except SystemExit as e:
            code = e.code if isinstance(e.code, int) else 1
        out = capsys.readouterr()
        return code, out.out, out.err

    return run
