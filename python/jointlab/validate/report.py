"""report.html of a validation folder: the counts, the table of cases (failures first within
each group) and the curves of every run (figures/<run>.png), embedded so the file stands
alone."""

from __future__ import annotations

from pathlib import Path

import jinja2
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from jointlab.results.files import atomic_write  # noqa: E402
from jointlab.results.report import embedded_image  # noqa: E402

_TEMPLATE = """<!doctype html>
<html><head><meta charset="utf-8"><title>jointlab validate ({{ s.set }})</title>
<style>
body { font-family: sans-serif; margin: 2em; max-width: 72em; }
table { border-collapse: collapse; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; }
td.num { text-align: right; font-family: monospace; }
tr.fail td { background: #fde2e2; }
tr.pass td.verdict { color: #176117; }
figure { display: inline-block; margin: 0.5em; }
figcaption { font-size: 0.85em; }
</style></head><body>
<h1>jointlab validate: {{ s.passed }} of {{ s.cases }} cases pass ({{ s.set }} set)</h1>
<p>{{ s.runs }} runs ({{ s.runs_reused }} reused from an earlier call),
{{ "%.0f"|format(s.wall_seconds) }} s on {{ s.threads }} thread(s),
jointlab {{ s.jointlab_version }}.
Each case compares one measured number with the value of its source within its tolerance;
every run uses the default settings. Rules: rel |m - e| &le; tol |e|; abs |m - e| &le; tol;
at_most m &le; e (1 + tol); at_least m &ge; e (1 - tol).</p>
{% for group, rows in groups %}
<h2>{{ group }}</h2>
<table><tr><th>case</th><th>measured</th><th>expected</th><th>rule</th><th>tolerance</th><th></th><th>source</th></tr>
{% for row in rows %}
<tr class="{{ 'pass' if row.passed else 'fail' }}"><td>{{ row.case }}</td>
<td class="num">{{ "%.4g"|format(row.measured) }}</td>
<td class="num">{{ "%.4g"|format(row.expected) }}</td>
<td>{{ row.rule }}</td><td class="num">{{ "%g"|format(row.tolerance) }}</td>
<td class="verdict">{{ 'pass' if row.passed else 'FAIL' }}</td><td>{{ row.source }}</td></tr>
{% endfor %}</table>
{% endfor %}
<h2>Curves</h2>
{% for caption, uri in figures %}
<figure><img src="{{ uri }}" width="480"><figcaption>{{ caption }}</figcaption></figure>
{% endfor %}
</body></html>
"""


def _saved(fig, path: Path) -> Path:
    path.parent.mkdir(exist_ok=True)
    fig.savefig(path, dpi=90, bbox_inches="tight")
    plt.close(fig)
    return path


def _shear_figure(name: str, h: pd.DataFrame):
    fig, (a, b) = plt.subplots(1, 2, figsize=(8, 3))
    u = h.shear_displacement_m * 1e3
    a.plot(u, h.shear_stress_pa / 1e6, lw=1, label="tau")
    a.plot(u, h.normal_stress_pa / 1e6, lw=1, label="sigma_n")
    a.plot(u, h.normal_stress_target_pa / 1e6, lw=1, ls="--", label="sigma_n target")
    a.set(xlabel="shear displacement (mm)", ylabel="stress (MPa)", title=name)
    a.legend(fontsize=7)
    b.plot(u, h.normal_displacement_m * 1e3, lw=1)
    b.set(xlabel="shear displacement (mm)", ylabel="normal displacement (mm, dilation +)")
    fig.tight_layout()
    return fig


def _closure_figure(name: str, h: pd.DataFrame):
    fig, a = plt.subplots(figsize=(4, 3))
    a.plot(h.joint_closure_m * 1e3, h.joint_normal_stress_pa / 1e6, lw=1)
    a.set(xlabel="joint closure (mm)", ylabel="joint normal stress (MPa)", title=name)
    fig.tight_layout()
    return fig


def write_validation_report(out: Path, table: pd.DataFrame, summary: dict, lab, results) -> Path:
    groups = [
        (g, rows.sort_values("passed", kind="stable").to_dict("records"))
        for g, rows in table.groupby("group", sort=False)
    ]
    figures = []
    for run in lab:
        h = results[run.name].history
        fig = _shear_figure(run.name, h) if run.test == "shear" else _closure_figure(run.name, h)
        png = _saved(fig, Path(out) / "figures" / f"{run.name}.png")
        figures.append((run.name, embedded_image(png)))
    env = jinja2.Environment(autoescape=True)
    html = env.from_string(_TEMPLATE).render(s=summary, groups=groups, figures=figures)
    return atomic_write(Path(out) / "report.html", html)
