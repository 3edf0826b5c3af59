"""Progress: silent off a terminal, a sensible line on one, cheap per update."""

import io
import time

import pytest
from rich.console import Console

from jointlab.results import Progress, ResultsError


def test_plain_lines_off_a_terminal():
    # Output redirected to a file: no redrawn bar, a plain line at the first update, one every
    # log_interval and the last at the end, each a whole line of its own (no control codes).
    buf = io.StringIO()
    console = Console(file=buf, force_terminal=False, width=40)
    with Progress(
        "shear 1 MPa", 5e-3, unit="mm", watch="shear stress", watch_unit="MPa", console=console
    ) as bar:
        for i in range(100):
            bar.update(i * 5e-5, 1e6, steps=i * 10)
    assert bar.peak == 1e6 and bar.steps == 990
    lines = buf.getvalue().splitlines()
    assert len(lines) == 2, lines
    assert lines[0].startswith("shear 1 MPa 0% 0/5 mm")
    # Longer than the console's 40 columns, yet not wrapped: one line per report.
    assert lines[1].startswith("shear 1 MPa 99% 4.95/5 mm  shear stress 1 MPa (peak 1 MPa)")
    assert "steps/s" in lines[1] and "elapsed" in lines[1]
    assert "\r" not in buf.getvalue() and "\x1b" not in buf.getvalue() and "#" not in buf.getvalue()


def test_plain_lines_come_once_per_log_interval():
    buf = io.StringIO()
    bar = Progress(
        "strain", 0.01, console=Console(file=buf, force_terminal=False), log_interval=0.05
    )
    t0 = time.monotonic()
    while time.monotonic() - t0 < 0.26:
        bar.update((time.monotonic() - t0) * 0.01)
    bar.close()
    # First line at once, then one per 0.05 s, and the last: 6 to 8 in 0.26 s.
    assert 6 <= len(buf.getvalue().splitlines()) <= 8, buf.getvalue()


def test_quiet_prints_nothing(capsys):
    with Progress("shear displacement", 5e-3, unit="mm", enabled=False) as bar:
        for i in range(100):
            bar.update(i * 5e-5, 1e6, steps=i * 10)
    assert not bar.enabled
    out = capsys.readouterr()
    assert out.out == "" and out.err == ""
    assert bar.peak == 1e6 and bar.steps == 990


def test_line_on_a_terminal():
    buf = io.StringIO()
    console = Console(file=buf, force_terminal=True, width=200)
    bar = Progress(
        "shear displacement",
        5e-3,
        unit="mm",
        watch="shear stress",
        watch_unit="MPa",
        console=console,
        refresh_per_second=1000,
    )
    assert bar.enabled
    bar.update(0.0, 0.0, steps=0)
    time.sleep(0.01)
    bar.update(1e-3, 1.5e6, steps=5000)
    bar.update(2.5e-3, 1.2e6, steps=10000)
    line = bar.render()
    assert "shear displacement [" in line and "2.5/5 mm" in line
    assert "shear stress 1.2 MPa (peak 1.5 MPa)" in line
    assert "steps/s" in line and "left" in line
    bar.close()
    assert "peak 1.5 MPa" in buf.getvalue()
    assert bar.fraction() == 0.5


def test_redraws_are_rate_limited():
    console = Console(file=io.StringIO(), force_terminal=True, width=200)
    bar = Progress("strain", 0.01, console=console, refresh_per_second=4)
    draws = []
    bar._draw = lambda now=None: draws.append(now)
    t0 = time.monotonic()
    for i in range(200_000):
        bar.update(i * 5e-8, float(i), steps=i)
    elapsed = time.monotonic() - t0
    # Every update records the values; the terminal is touched at most 4 times a second.
    assert bar.peak == 199_999.0 and bar.steps == 199_999
    assert 1 <= len(draws) <= 4 * elapsed + 2


def test_disabled_and_bad_target():
    bar = Progress("strain", 0.01, enabled=False)
    bar.update(0.005, -1.0)
    assert not bar.enabled and bar.fraction() == 0.5 and bar.peak == -1.0
    with pytest.raises(ResultsError, match="must differ"):
        Progress("x", 0.0)


def test_stage_log_prints_a_throttled_line_per_stage():
    from jointlab.results.progress import StageLog

    buf = io.StringIO()
    console = Console(file=buf, force_terminal=True, width=200, color_system=None)
    log = StageLog("genesis", console=console)
    assert log.enabled
    log("expansion", {"steps": 2500})
    log("expansion", {"steps": 2750})  # within min_interval: dropped
    log("consolidation", force=True)
    text = buf.getvalue()
    assert "genesis: expansion, 2,500 steps" in text
    assert "2,750" not in text
    assert "genesis: consolidation" in text
    # Not a terminal (a log file): a line whenever the stage changes, a repeated stage once
    # per log_interval.
    buf = io.StringIO()
    log = StageLog("genesis", console=Console(file=buf, force_terminal=False))
    assert log.enabled
    for steps in (100, 200, 300):
        log("expansion", {"steps": steps})
    log("seating", {"steps": 400})
    log("consolidation under the normal stress", force=True)
    assert buf.getvalue().splitlines() == [
        "genesis: expansion, 100 steps",
        "genesis: seating, 400 steps",
        "genesis: consolidation under the normal stress",
    ]
    assert not StageLog("genesis", enabled=False).enabled
