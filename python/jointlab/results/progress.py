"""Progress of a long loop on the terminal (rich): a driving quantity against its target (shear
displacement, axial strain), the current and peak value of a watched quantity (shear stress,
axial stress), steps per second and time left.

``update`` is cheap enough to call every cycle: it only looks at the clock and redraws at most
``refresh_per_second`` times a second. Off a terminal (output redirected to a log file, a batch
job) there is no redrawn bar: the line is printed as plain text at the first update, then every
:data:`LOG_INTERVAL_SECONDS` and at the end, so a log shows a long run is alive without filling
up. ``enabled=False`` prints nothing anywhere (``--quiet``, a Dask worker).

::

    with Progress("shear displacement", target=5e-3, unit="mm",
                  watch="shear stress", watch_unit="MPa") as bar:
        while u < 5e-3:
            world.cycle(100)
            bar.update(u, tau, steps=world.step)
"""

from __future__ import annotations

import math
import time
from typing import Any

from jointlab.results.files import ResultsError, display_factor

# Off a terminal a progress line (and a set-up stage that repeats) is printed this often:
# about once a minute, besides the first and the last.
LOG_INTERVAL_SECONDS = 60.0


def _console(enabled: bool | None, console: Any) -> Any:
    """The console to write to, or None when ``enabled`` is False."""
    if enabled is False:
        return None
    from rich.console import Console

    return console or Console(stderr=True)


class Progress:
    """A progress line for one stage of a run."""

    def __init__(
        self,
        label: str,
        target: float,
        *,
        unit: str = "",
        start: float = 0.0,
        watch: str | None = None,
        watch_unit: str = "",
        enabled: bool | None = None,
        refresh_per_second: float = 4.0,
        console: Any = None,
        log_interval: float = LOG_INTERVAL_SECONDS,
    ):
        if not (math.isfinite(target) and math.isfinite(start)) or target == start:
            raise ResultsError(f"progress {label!r}: target {target} must differ from {start}")
        self.label = label
        self.target = float(target)
        self.start = float(start)
        self.unit, self._f = unit, display_factor(unit)
        self.watch, self.watch_unit, self._fw = watch, watch_unit, display_factor(watch_unit)
        self.current = self.start
        self.value = math.nan
        self.peak = math.nan
        self.steps = 0
        self._min_interval = 1.0 / refresh_per_second
        self._t0 = time.monotonic()
        self._last_draw = -math.inf
        self._steps0: int | None = None
        self._live = None
        self._started = False
        # Off a terminal: the console plain lines go to, and when the last one went.
        self._log = None
        self._log_interval = float(log_interval)
        self._logged_at: float | None = None
        self._logged_current: float | None = None
        console = _console(enabled, console)
        if console is not None and console.is_terminal:
            from rich.live import Live

            self._live = Live(
                "", console=console, auto_refresh=False, transient=False, redirect_stdout=False
            )
        elif console is not None:
            # A redrawn line would fill a log file with control codes: plain lines instead.
            self._log = console

    @property
    def enabled(self) -> bool:
        """Whether anything is shown: the redrawn bar on a terminal or plain lines off one."""
        return self._live is not None or self._log is not None

    @property
    def on_terminal(self) -> bool:
        return self._live is not None

    def __enter__(self) -> Progress:
        self._start()
        return self

    def _start(self) -> None:
        if self._live is not None and not self._started:
            self._live.start()
            self._started = True

    def __exit__(self, *exc: object) -> None:
        self.close()

    def update(self, current: float, value: float | None = None, *, steps: int | None = None):
        """Record the driving quantity's ``current`` value (SI), the watched ``value`` (SI) and
        the engine's step counter; redraw if enough time has passed."""
        self.current = float(current)
        if value is not None:
            self.value = float(value)
            if not (self.value <= self.peak):  # also true while peak is NaN
                self.peak = self.value if math.isfinite(self.value) else self.peak
        if steps is not None:
            if self._steps0 is None:
                self._steps0 = int(steps)
            self.steps = int(steps)
        if self._log is not None:
            now = time.monotonic()
            if self._logged_at is None or now - self._logged_at >= self._log_interval:
                self._write_log(now)
            return
        if self._live is None:
            return
        now = time.monotonic()
        if now - self._last_draw >= self._min_interval:
            self._last_draw = now
            self._draw(now)

    def _draw(self, now: float | None = None) -> None:
        from rich.text import Text

        self._start()
        # Text, not a markup string: the "[###---]" bar must not be read as a rich style tag.
        self._live.update(Text(self.render(now)), refresh=True)

    def fraction(self) -> float:
        f = (self.current - self.start) / (self.target - self.start)
        return min(max(f, 0.0), 1.0)

    def _write_log(self, now: float) -> None:
        self._logged_at, self._logged_current = now, self.current
        self._log.out(self.render(now, bar=False), highlight=False)

    def render(self, now: float | None = None, *, bar: bool = True) -> str:
        """The progress line as text (also what tests check); ``bar=False`` gives the
        percentage in place of the bar (the plain line of a log file)."""
        now = time.monotonic() if now is None else now
        elapsed = max(now - self._t0, 1e-9)
        frac = self.fraction()
        width = 24
        filled = int(round(frac * width))
        shown = f"[{'#' * filled}{'-' * (width - filled)}]" if bar else f"{frac:.0%}"
        parts = [
            f"{self.label} {shown} {self.current / self._f:.4g}/{self.target / self._f:.4g}"
            + (f" {self.unit}" if self.unit else "")
        ]
        if self.watch:
            u = f" {self.watch_unit}" if self.watch_unit else ""
            parts.append(
                f"{self.watch} {self.value / self._fw:.4g}{u} (peak {self.peak / self._fw:.4g}{u})"
            )
        if self._steps0 is not None and self.steps > self._steps0:
            parts.append(f"{(self.steps - self._steps0) / elapsed:,.0f} steps/s")
        if 0 < frac < 1:
            left = elapsed * (1 - frac) / frac
            parts.append(f"{_clock(left)} left")
        parts.append(f"{_clock(elapsed)} elapsed")
        return "  ".join(parts)

    def close(self) -> None:
        """Draw the final state and release the terminal (off one: print the last line, unless
        it is the one printed already)."""
        if self._log is not None:
            if self._logged_at is not None and self._logged_current != self.current:
                self._write_log(time.monotonic())
            self._log = None
        if self._live is not None:
            self._draw()
            self._live.stop()
            self._live = None


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:d}:{s:02d}"


class StageLog:
    """One line per stage of a run's set-up (specimen genesis, consolidation), so a user sees
    that the minute before the progress bar is being spent on something. On a terminal at most
    one every ``min_interval`` seconds; off one (a log file) a line whenever the stage changes
    and, while it repeats, one every ``log_interval`` seconds. Silent with ``enabled=False``."""

    def __init__(
        self,
        label: str,
        *,
        enabled: bool | None = None,
        min_interval: float = 2.0,
        console=None,
        log_interval: float = LOG_INTERVAL_SECONDS,
    ):
        self.label = label
        self._console = _console(enabled, console)
        self._terminal = self._console is not None and self._console.is_terminal
        self.min_interval = float(min_interval if self._terminal else log_interval)
        self._last = -math.inf
        self._stage: str | None = None

    @property
    def enabled(self) -> bool:
        return self._console is not None

    def __call__(self, stage: str, info: dict | None = None, *, force: bool = False) -> None:
        """A genesis-style progress callback: (stage name, dict of numbers). ``force`` prints
        even within ``min_interval`` of the last line (a new stage of the run itself)."""
        if self._console is None:
            return
        now = time.monotonic()
        new_stage = not self._terminal and stage != self._stage
        if now - self._last < self.min_interval and not (force or new_stage):
            return
        self._last, self._stage = now, stage
        steps = (info or {}).get("steps")
        text = f"{self.label}: {stage}" + (f", {int(steps):,} steps" if steps is not None else "")
        if self._terminal:
            self._console.print(f"[dim]{text}[/dim]", highlight=False)
        else:
            self._console.out(text, highlight=False)
