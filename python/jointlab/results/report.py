"""report.html: one page that shows a run folder: summary with units, figures, tables, VTK
series, the resolved config, provenance and every file in the folder.

The page is self-contained (inline CSS, no scripts, no network) and refers to the figures and
files by paths relative to the folder, so the folder can be moved, zipped or served as is.
"""

from __future__ import annotations

import json
import os
import warnings
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import jinja2

from jointlab.results.files import atomic_write, drop_none, summary_unit, to_plain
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
.sub { color: #666; }
table { border-collapse: collapse; margin: 0.5em 0; }
td, th { border: 1px solid #ddd; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f4f4f4; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
code, pre { font-family: ui-monospace, monospace; font-size: 0.9em; }
pre { background: #f7f7f7; padding: 0.8em; overflow-x: auto; border: 1px solid #e4e4e4; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { color: #444; font-size: 0.95em; }
.missing { color: #b00; }
</style>
</head>
<body>
<h1>{{ title }}</h1>
<p class="sub">Run folder <code>{{ folder }}</code> &middot; report written {{ written }}</p>
{% if notes %}<p>{{ notes }}</p>{% endif %}

<h2>Summary</h2>
{% if summary %}
<table>
<tr><th>quantity</th><th>value</th><th>unit</th><th>key in summary.json (SI)</th></tr>
{% for row in summary %}
<tr><td>{{ row.name }}</td><td class="num">{{ row.value }}</td><td>{{ row.unit }}</td>
<td><code>{{ row.key }}</code> = {{ row.si }}</td></tr>
{% endfor %}
</table>
{% else %}<p>No summary.</p>{% endif %}

{% if figures %}
<h2>Figures</h2>
{% for fig in figures %}
<figure>
{% if fig.exists %}<a href="{{ fig.file }}"><img src="{{ fig.file }}" alt="{{ fig.caption }}"></a>
{% else %}<p class="missing">missing figure: {{ fig.file }}</p>{% endif %}
<figcaption>{{ fig.caption }} (<code>{{ fig.file }}</code>)</figcaption>
</figure>
{% endfor %}
{% endif %}

{% if tables %}
<h2>Tables</h2>
<table>
<tr><th>table</th><th>file</th><th>rows</th><th>columns</th></tr>
{% for t in tables %}
<tr><td>{{ t.caption }}</td>
<td>{% for f in t.files %}<a href="{{ f }}">{{ f }}</a> {% endfor %}</td>
<td class="num">{{ t.rows }}</td>
<td>{% for c in t.columns %}<code>{{ c }}</code> {% endfor %}</td></tr>
{% endfor %}
</table>
{% endif %}

{% if series %}
<h2>Snapshots (open in ParaView)</h2>
<table>
<tr><th>series</th><th>snapshots</th></tr>
{% for s in series %}<tr><td><a href="{{ s.file }}">{{ s.file }}</a></td>
<td class="num">{{ s.count }}</td></tr>{% endfor %}
</table>
<p>Open a <code>.pvd</code> file in ParaView (File &rarr; Open); each snapshot is a time step
whose value is the one named in the series (time, shear displacement or strain, in SI).
For discs apply Glyph (Sphere, scale array <code>radius</code>, scale factor 2).</p>
{% endif %}

<h2>Resolved config</h2>
{% if config %}<pre>{{ config }}</pre>{% else %}<p>No config.</p>{% endif %}

<h2>Provenance</h2>
{% if provenance %}
<table>
{% for k, v in provenance %}<tr><th>{{ k }}</th><td><code>{{ v }}</code></td></tr>{% endfor %}
</table>
{% else %}<p>No provenance.json.</p>{% endif %}

<h2>Files</h2>
<table>
<tr><th>file</th><th>size</th></tr>
{% for f in files %}<tr><td><a href="{{ f.name }}">{{ f.name }}</a></td>
<td class="num">{{ f.size }}</td></tr>{% endfor %}
</table>
</body>
</html>
"""


def _fmt(value: Any) -> str:
    if value is None:
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return f"{value:,}"
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, list):
        return ", ".join(_fmt(v) for v in value)
    return str(value)


def _size(n: int) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    return str(n)


def _summary_rows(summary: Mapping[str, Any]) -> list[dict[str, str]]:
    rows = []
    for key in sorted(summary):
        value = to_plain(summary[key])
        unit, factor = summary_unit(key)
        shown = value / factor if isinstance(value, int | float) and factor != 1 else value
        if isinstance(value, bool):
            shown = value
        name = key
        for suffix in ("_pa_per_m", "_pa", "_m", "_deg", "_s", "_n_per_m", "_fraction"):
            if key.endswith(suffix):
                name = key[: -len(suffix)]
                break
        rows.append(
            {
                "key": key,
                "name": name.replace("_", " "),
                "value": _fmt(shown),
                "unit": unit,
                "si": _fmt(value) if not isinstance(value, float) else repr(value),
            }
        )
    return rows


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


def write_report(
    run: RunFolder | str | os.PathLike,
    title: str,
    summary: Mapping[str, Any] | None = None,
    config: Mapping[str, Any] | str | None = None,
    figures: Sequence[tuple[str, str]] = (),
    tables: Sequence[tuple[str, str]] = (),
    *,
    notes: str | None = None,
) -> Path:
    """Write ``report.html`` into the run folder and return its path.

    ``summary`` (SI values; default: summary.json) is shown with display units taken from each
    key's suffix (_pa in MPa, _m in mm, ...). ``config`` is a dict or TOML text (default:
    config.toml). ``figures`` are (caption, file) pairs and ``tables`` (caption, CSV file)
    pairs, files relative to the folder. A figure that does not exist is shown as missing and
    warned about rather than raised: a report must not lose the end of a long run.
    """
    root = run.root if isinstance(run, RunFolder) else Path(run)
    if summary is None and (root / "summary.json").exists():
        summary = _read_json(root / "summary.json")
    if config is None and (root / "config.toml").exists():
        config = (root / "config.toml").read_text(encoding="utf-8")
    elif isinstance(config, Mapping):
        import tomli_w

        config = tomli_w.dumps(drop_none(to_plain(dict(config))))
    provenance = []
    if (root / "provenance.json").exists():
        provenance = [(k, _fmt(v)) for k, v in _read_json(root / "provenance.json").items()]

    figs = []
    for caption, file in figures:
        exists = (root / file).is_file()
        if not exists:
            warnings.warn(f"report: figure {file} does not exist in {root}", stacklevel=2)
        figs.append({"caption": caption, "file": Path(file).as_posix(), "exists": exists})
    files = [
        {"name": p.relative_to(root).as_posix(), "size": _size(p.stat().st_size)}
        for p in sorted(root.rglob("*"))
        if p.is_file()
        and p.name != "report.html"
        and not p.name.startswith(".")
        and "checkpoint" not in p.relative_to(root).parts
    ]
    series = [{"file": p.name, "count": len(read_pvd(p))} for p in sorted(root.glob("*.pvd"))]

    env = jinja2.Environment(autoescape=True, trim_blocks=True, lstrip_blocks=True)
    html = env.from_string(_TEMPLATE).render(
        title=title,
        folder=root.name,
        written=datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
        notes=notes,
        summary=_summary_rows(summary or {}),
        figures=figs,
        tables=[_table_info(root, c, f) for c, f in tables],
        series=series,
        config=config,
        provenance=provenance,
        files=files,
    )
    return atomic_write(root / "report.html", html)
