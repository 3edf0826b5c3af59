"""The ``jointlab`` command line. Each family of commands lives in ``jointlab.commands``.

User errors print one or two lines and exit with code 2; nothing prints a traceback for them.
"""

from __future__ import annotations

import errno
import os
import sys
import warnings

import typer

from jointlab import __version__
from jointlab.errors import JointlabError

HELP = (
    "A 2D discrete element laboratory for rock joints: direct shear (CNL, CNS), joint closure, "
    "UCS, Brazilian, direct tension and biaxial tests on bonded-particle specimens, and joint "
    "profiles.\n\n"
    "Start with 'jointlab demo'. examples/ holds configs of the published studies "
    "(docs/references.md); docs/cli.md explains errors, the checks before a run and progress."
)

app = typer.Typer(
    name="jointlab",
    help=HELP,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"jointlab {__version__}")
        raise typer.Exit()


@app.callback(help=HELP)
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    pass  # --version is eager: it prints and exits before any command


def _register() -> None:
    # Imported here so that each command family stays in its own module.
    from jointlab.commands import register_all

    register_all(app)


_register()


def _user_error_types() -> tuple[type[BaseException], ...]:
    from pydantic import ValidationError

    types: list[type[BaseException]] = [JointlabError, ValidationError, FileNotFoundError]
    try:  # engine input errors, when the compiled engine is installed
        from jointlab._core import CheckpointError, EngineError

        types += [EngineError, CheckpointError]
    except ImportError:
        pass
    return tuple(types)


# Operating-system errors that are the user's to fix (a folder they cannot write, a full disk, a
# path through a file), not bugs: one line naming the path, exit 2, like any other user error.
USER_OS_ERRORS = {
    errno.EACCES,
    errno.EPERM,
    errno.EROFS,
    errno.ENOSPC,
    errno.EDQUOT,
    errno.ENOTDIR,
    errno.EISDIR,
    errno.ENAMETOOLONG,
}


def main(argv: list[str] | None = None) -> None:
    """Entry point. Usage errors are click's (usage line + message, exit 2); user errors print
    one line and exit 2; anything else is a bug and keeps its traceback."""
    with warnings.catch_warnings():
        warnings.showwarning = _show_warning
        try:
            app(args=argv, prog_name="jointlab")
        except KeyboardInterrupt:
            typer.echo("aborted", err=True)
            sys.exit(130)
        except _user_error_types() as e:
            typer.echo(f"error: {_one_line(e)}", err=True)
            sys.exit(2)
        except OSError as e:
            if e.errno not in USER_OS_ERRORS:
                raise
            typer.echo(f"error: {_os_line(e)}", err=True)
            sys.exit(2)


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    # A warning to a user is one line about their input, not the source line that raised it.
    typer.echo(f"warning: {str(message).strip().splitlines()[0]}", err=True)


def _os_line(e: OSError) -> str:
    path = e.filename if e.filename is not None else "the run folder"
    reason = e.strerror or os.strerror(e.errno)
    advice = {
        errno.ENOSPC: "free some space or choose another --out",
        errno.EDQUOT: "free some space or choose another --out",
    }.get(e.errno, "choose another --out or fix the path's permissions")
    return f"cannot write {path}: {reason} ({advice})"


def _one_line(e: BaseException) -> str:
    from pydantic import ValidationError

    if isinstance(e, ValidationError):
        parts = []
        for err in e.errors()[:2]:
            loc = ".".join(str(p) for p in err["loc"]) or "config"
            parts.append(f"{loc}: {err['msg']}")
        return "; ".join(parts)
    return str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__


if __name__ == "__main__":
    main()
