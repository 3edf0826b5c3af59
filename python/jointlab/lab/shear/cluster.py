"""The Dask cluster a sweep runs on: a local one, or an existing scheduler reached within a short
timeout so that a wrong address fails in seconds with one line instead of a long wait and a
traceback. Kept apart from the envelope so that the command line imports it cheaply."""

from __future__ import annotations

import os

from jointlab.errors import JointlabError

#: Seconds to wait for ``--scheduler`` to answer before the command gives up
#: (``--scheduler-timeout``).
SCHEDULER_TIMEOUT_S = 5.0


def first_line(e: BaseException) -> str:
    """``Type: first line of the message``: a failure reads as one line."""
    text = str(e).strip()
    return f"{type(e).__name__}: {text.splitlines()[0]}" if text else type(e).__name__


def connect(scheduler: str, timeout: float):
    """A client of the Dask scheduler at ``scheduler``; JointlabError (one line) when the
    address is malformed or nothing answers within ``timeout`` seconds."""
    from dask.distributed import Client

    if not timeout > 0:
        raise JointlabError(f"--scheduler-timeout: must be > 0 seconds, got {timeout}")
    try:
        return Client(scheduler, timeout=timeout)
    except ValueError as e:
        raise JointlabError(
            f"--scheduler {scheduler!r}: not a Dask scheduler address ({e})"
        ) from None
    except (OSError, TimeoutError) as e:
        raise JointlabError(
            f"--scheduler {scheduler}: no Dask scheduler answered within {timeout:g} s"
            f" ({first_line(e)}); check the address, or raise --scheduler-timeout"
        ) from None


def open_client(scheduler: str | None, timeout: float, workers: int, processes: bool = True):
    """(client, local cluster or None): ``scheduler`` when given, else a local cluster of
    ``workers`` one-thread workers."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        return connect(scheduler, timeout), None
    cluster = LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=processes, dashboard_address=None
    )
    return Client(cluster), cluster


def cores() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
