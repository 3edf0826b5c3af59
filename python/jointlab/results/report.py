"""report.html: one page that shows a run folder and stands alone.

In order: the headline (the test's main numbers against its criteria, with the sign convention),
the figures, the summary grouped by meaning with display units, the tables and VTK series, the
resolved config in the units a config is written in, provenance and the folder's files.

The page holds everything it shows: inline CSS, the figures embedded as PNG data URIs, no
scripts, no links to files. Mailed alone or opened from another folder it shows every figure;
the files it names (history.csv, the .pvd series) are listed as text, to be found beside it.
"""

from __future__ import annotations

import base64
import json
import os
import warnings
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import jinja2
from pydantic import BaseModel

from jointlab.results.display import GROUPS, config_in_units, format_value, summary_groups
from jointlab.results.files import atomic_write, drop_none, to_plain
from jointlab.results.store import RunFolder
from jointlab.results.vtk import read_pvd

_TEMPLATE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{{ title }}</title>
<style>
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 70em; color: #222;
       padding: 0 1em; line-height: 1.4; }
h1 { margin-bottom: 0.1em; } h2 { border-bottom: 1px solid #ccc; margin-top: 1.6em; }
h3 { margin: 1em 0 0.2em; font-size: 1.05em; }
.sub { color: #666; }
table { border-collapse: collapse; margin: 0.5em 0; }
td, th { border: 1px solid #ddd; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f4f4f4; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
table.headline td { font-size: 1.1em; }
code, pre { font-family: ui-monospace, monospace; font-size: 0.9em; }
pre { background: #f7f7f7; padding: 0.8em; overflow-x: auto; border: 1px solid #e4e4e4; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { color: #444; font-size: 0.95em; }
.missing, .warning { color: #b00; }
</style>
</head>
<body>
<h1>{{ title }}</h1>
<p class="sub">Run folder <code>{{ folder }}</code> &middot; report written {{ written }}</p>
{% if headline %}
<table class="headline">
{% for row in headline %}<tr><th>{{ row.label }}</th><td>{{ row.text }}</td></tr>
{% endfor %}
</table>
{% endif %}
{% for w in cautions %}<p class="warning">{{ w }}</p>
{% endfor %}
{% if notes %}<p>{{ notes }}</p>{% endif %}

{% if figures %}
<h2>Figures</h2>
{% for fig in figures %}
<figure>
{% if fig.data %}<img src="{{ fig.data }}" alt="{{ fig.caption }}">
{% else %}<p class="missing">missing figure: {{ fig.file }}</p>{% endif %}
<figcaption>{{ fig.caption }} (<code>{{ fig.file }}</code>)</figcaption>
</figure>
{% endfor %}
{% endif %}

<h2>Summary</h2>
{% if summary %}
<table>
<tr><th>quantity</th><th>value</th><th>unit</th><th>key in summary.json (SI)</th></tr>
{% for group in summary %}
<tr><th colspan="4">{{ group.title }}</th></tr>
{% for row in group.rows %}
<tr><td>{{ row.name }}</td><td class="num">{{ row.value }}</td><td>{{ row.unit }}</td>
<td><code>{{ row.key }}</code> = {{ row.si }}</td></tr>
{% endfor %}
{% endfor %}
</table>
{% else %}<p>No summary.</p>{% endif %}

{% if tables %}
<h2>Tables</h2>
<table>
<tr><th>table</th><th>files</th><th>rows</th><th>columns</th></tr>
{% for t in tables %}
<tr><td>{{ t.caption }}</td>
<td>{% for f in t.files %}<code>{{ f }}</code> {% endfor %}</td>
<td class="num">{{ t.rows }}</td>
<td>{% for c in t.columns %}<code>{{ c }}</code> {% endfor %}</td></tr>
{% endfor %}
</table>
{% endif %}

{% if series %}
<h2>Snapshots (open in ParaView)</h2>
<table>
<tr><th>series</th><th>snapshots</th></tr>
{% for s in series %}<tr><td><code>{{ s.file }}</code></td>
<td class="num">{{ s.count }}</td></tr>{% endfor %}
</table>
<p>Open a <code>.pvd</code> file of the run folder in ParaView (File &rarr; Open); each snapshot
is a time step whose value is the one named in the series (time, shear displacement or strain,
in SI). For discs apply Glyph (Sphere, scale array <code>radius</code>, scale factor 2).</p>
{% endif %}

<h2>Resolved config</h2>
{% if config %}<p>{{ config_note }}</p><pre>{{ config }}</pre>{% else %}<p>No config.</p>{% endif %}

<h2>Provenance</h2>
{% if provenance %}
<table>
{% for k, v in provenance %}<tr><th>{{ k }}</th><td><code>{{ v }}</code></td></tr>{% endfor %}
</table>
{% else %}<p>No provenance.json.</p>{% endif %}

<h2>Files in the run folder</h2>
<table>
<tr><th>file</th><th>size</th></tr>
{% for f in files %}<tr><td><code>{{ f.name }}</code></td>
<td class="num">{{ f.size }}</td></tr>{% endfor %}
</table>
</body>
</html>
"""

_CONFIG_IN_UNITS = (
    "Every field after validation, defaults filled in, quantities in the units a config is "
    "written in (config.toml beside this report holds the same values in SI)."
)
_CONFIG_SI = "config.toml as written: every field after validation, SI values, angles in rad."


def _size(n: int) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    return str(n)


def _read_json(path: Path) -> Any:
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def _table_info(root: Path, caption: str, filename: str) -> dict[str, Any]:
    path = root / filename
    files = [filename]
    parquet = Path(filename).with_suffix(".parquet")
    if (root / parquet).exists():
        files.append(parquet.as_posix())
    rows, columns = "n/a", []
    if path.exists():
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip()
            columns = header.split(",") if header else []
            rows = f"{sum(1 for _ in f):,}"
    return {"caption": caption, "files": files, "rows": rows, "columns": columns}


def embedded_image(path: Path) -> str:
    """A figure file as a data URI (PNG, or SVG by its suffix), so the page holds it."""
    mime = "image/svg+xml" if path.suffix.lower() == ".svg" else "image/png"
    return f"data:{mime};base64,{base64.b64encode(path.read_bytes()).decode('ascii')}"


def _config_text(root: Path, config: Any) -> tuple[str | None, str]:
    import tomli_w

    if config is None:
        path = root / "config.toml"
        return (path.read_text(encoding="utf-8") if path.exists() else None), _CONFIG_SI
    if isinstance(config, BaseModel):
        return tomli_w.dumps(config_in_units(config)), _CONFIG_IN_UNITS
    if isinstance(config, Mapping):
        return tomli_w.dumps(drop_none(to_plain(dict(config)))), _CONFIG_SI
    return str(config), _CONFIG_SI


def write_report(
    run: RunFolder | str | os.PathLike,
    title: str,
    summary: Mapping[str, Any] | None = None,
    config: Any = None,
    figures: Sequence[tuple[str, str]] = (),
    tables: Sequence[tuple[str, str]] = (),
    *,
    headline: Sequence[Mapping[str, str]] = (),
    cautions: Sequence[str] = (),
    groups: Sequence[tuple[str, Sequence[str]]] = GROUPS,
    notes: str | None = None,
) -> Path:
    """Write ``report.html`` into the run folder and return its path.

    ``headline``: rows ``{"label", "text"}`` shown first (the test's main results and what they
    are compared with); ``cautions``: lines shown in red under it (a peak that is only a lower
    bound). ``summary`` (SI values; default: summary.json) is shown in ``groups`` with display
    units taken from each key's suffix (_pa in MPa, _m in mm, _m_per_s in mm/s, _fraction in
    %). ``config``: the config model (shown in its own units: MPa, mm, deg), or a dict or TOML
    text (shown as given; default: config.toml). ``figures`` are (caption, file) pairs, embedded
    in the page; ``tables`` (caption, CSV file) pairs; files relative to the folder. A figure
    that does not exist is shown as missing and warned about rather than raised: a report must
    not lose the end of a long run.
    """
    root = run.root if isinstance(run, RunFolder) else Path(run)
    if summary is None and (root / "summary.json").exists():
        summary = _read_json(root / "summary.json")
    config_text, config_note = _config_text(root, config)
    provenance = []
    if (root / "provenance.json").exists():
        provenance = [(k, format_value(v)) for k, v in _read_json(root / "provenance.json").items()]

    figs = []
    for caption, file in figures:
        path = root / file
        if not path.is_file():
            warnings.warn(f"report: figure {file} does not exist in {root}", stacklevel=2)
        data = embedded_image(path) if path.is_file() else None
        figs.append({"caption": caption, "file": Path(file).as_posix(), "data": data})
    files = [
        {"name": p.relative_to(root).as_posix(), "size": _size(p.stat().st_size)}
        for p in sorted(root.rglob("*"))
        if p.is_file()
        and p.name != "report.html"
        and not p.name.startswith(".")
        and "checkpoint" not in p.relative_to(root).parts
    ]
    series = [{"file": p.name, "count": len(read_pvd(p))} for p in sorted(root.glob("*.pvd"))]

    grouped = summary_groups(summary or {}, groups)
    if not headline and grouped and grouped[0]["title"] == groups[0][0]:
        # No headline of its own: the test's strength group leads the page.
        headline = [
            {"label": r["name"], "text": f"{r['value']} {r['unit']}".strip()}
            for r in grouped[0]["rows"]
        ]
    env = jinja2.Environment(autoescape=True, trim_blocks=True, lstrip_blocks=True)
    html = env.from_string(_TEMPLATE).render(
        title=title,
        folder=root.name,
        written=datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
        headline=list(headline),
        cautions=list(cautions),
        notes=notes,
        summary=grouped,
        figures=figs,
        tables=[_table_info(root, c, f) for c, f in tables],
        series=series,
        config=config_text,
        config_note=config_note,
        provenance=provenance,
        files=files,
    )
    return atomic_write(root / "report.html", html)
