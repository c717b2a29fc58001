"""``fwmav report``: one self-contained HTML page of a run or a sweep (the ``report`` extra).

The page needs no network: plotly's script is inlined once (about 4.8 MB), every figure is
a plotly figure drawn as SVG (zoom, pan, values on hover), an animation is embedded as a
data URL, and the tables sort by a click on their headings with a few lines of inline
script. A run's page holds every signal group of :data:`fwmav.analysis.overlay.GROUPS` the
run recorded, its metrics table and its manifest (scenario, vehicle, parameters, version,
outcome, components); a sweep's page each metric against each swept parameter per
scenario, the runs counted by outcome and the table of every run.

A signal longer than :data:`MAX_POINTS` samples is thinned to that many (every k-th
sample) for the page; the page says so. ``timeseries.csv`` keeps every sample.
"""
from __future__ import annotations

import base64
import html
import json
from pathlib import Path

import numpy as np

from fwmav.engine.result import atomic_output
from fwmav.errors import ConfigError

MAX_POINTS = 4000
_STYLE = """
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 1100px;
       color: #222; padding: 0 1em; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ddd; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: left; }
th { background: #f2f2f2; cursor: pointer; } td.num { text-align: right;
       font-variant-numeric: tabular-nums; }
.failed { color: #b00; } .note { color: #666; font-size: 0.85em; }
.scroll { max-height: 30em; overflow: auto; }
"""
_SORT = """
document.querySelectorAll('table.sortable th').forEach(function (th, column) {
  th.addEventListener('click', function () {
    var table = th.closest('table'), body = table.tBodies[0];
    var rows = Array.prototype.slice.call(body.rows);
    var up = th.dataset.order !== 'up'; th.dataset.order = up ? 'up' : 'down';
    rows.sort(function (a, b) {
      var x = a.cells[column].dataset.v || a.cells[column].textContent;
      var y = b.cells[column].dataset.v || b.cells[column].textContent;
      var nx = parseFloat(x), ny = parseFloat(y);
      var c = (!isNaN(nx) && !isNaN(ny)) ? nx - ny : x.localeCompare(y);
      return up ? c : -c;
    });
    rows.forEach(function (row) { body.appendChild(row); });
  });
});
"""


def _plotly():
    try:
        import plotly.graph_objects as go
        import plotly.io as pio
        from plotly.offline import get_plotlyjs
        from plotly.subplots import make_subplots
    except ImportError:
        raise ConfigError("fwmav report needs plotly: pip install 'fwmav[report]'") from None
    return go, pio, make_subplots, get_plotlyjs


def write_report(directory, out, animation=None):
    """Write the report of a run or sweep ``directory`` to ``out`` (complete or absent)."""
    directory = Path(directory)
    go, pio, make_subplots, get_plotlyjs = _plotly()
    if (directory / "sweep.json").exists():
        title, body = _sweep_page(directory, go, make_subplots, pio)
    else:
        title, body = _run_page(directory, go, make_subplots, pio)
    if animation is not None:
        body += _animation(Path(animation))
    page = (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(title)}</title><style>{_STYLE}</style>"
            f"<script>{get_plotlyjs()}</script></head><body>\n{body}\n"
            f"<script>{_SORT}</script></body></html>\n")
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_output(out) as tmp:
        tmp.write_text(page, encoding="utf-8")
    return out


def _figure_html(figure, pio, name):
    return pio.to_html(figure, include_plotlyjs=False, full_html=False, div_id=name,
                       config={"displaylogo": False, "responsive": True})


def _table(rows, header, sortable=True):
    """An HTML table; numbers right-aligned and sorted by value."""
    out = [f"<table class=\"{'sortable' if sortable else ''}\"><thead><tr>"]
    out += [f"<th>{html.escape(str(h))}</th>" for h in header]
    out.append("</tr></thead><tbody>")
    for row in rows:
        out.append("<tr>")
        for value in row:
            if isinstance(value, (int, float, np.integer, np.floating)) and \
                    not isinstance(value, bool):
                text = "" if not np.isfinite(value) else f"{value:.6g}"
                out.append(f"<td class=\"num\" data-v=\"{text}\">{text}</td>")
            else:
                out.append(f"<td>{html.escape(str(value))}</td>")
        out.append("</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def _run_page(directory, go, make_subplots, pio):
    from fwmav.analysis.overlay import GROUPS
    from fwmav.output import load
    result = load(directory)
    record = result.metadata
    entry = record["scenarios"][0]
    title = f"{result.label} on {result.vehicle}"
    state = "" if result.succeeded else " class=\"failed\""
    parts = [f"<h1>{html.escape(title)}</h1>",
             f"<p{state}>Outcome: <b>{html.escape(entry.get('outcome', ''))}</b> — "
             f"{html.escape(result.message)} (t reached {result.t_stop:g} s)</p>"]
    manifest = [("scenario", entry.get("name")), ("label", result.label),
                ("vehicle", result.vehicle), ("attitude controller", result.attitude_controller),
                ("duration (s)", entry.get("duration")), ("rtol", entry.get("rtol")),
                ("parameters", json.dumps(record.get("parameters", {}))),
                ("metrics window (s)", record.get("window")),
                ("fwmav version", record.get("fwmav_version")),
                ("created", record.get("created")), ("command", record.get("command")),
                ("solver", json.dumps(entry.get("stats", {})))]
    parts += ["<h2>Manifest</h2>", _table(manifest, ("field", "value"), sortable=False)]
    components = entry.get("components") or {}
    if components:
        rows = [(role, json.dumps(value)[:300]) for role, value in components.items()]
        parts += ["<details><summary>components and the values their laws received"
                  "</summary>", _table(rows, ("component", "values"), sortable=False),
                  "</details>"]
    metrics = directory / "metrics.csv"
    if metrics.is_file():
        import pandas as pd
        table = pd.read_csv(metrics)
        parts += ["<h2>Metrics</h2>", _table(table.itertuples(index=False), table.columns)]
    every = max(1, -(-result.t.size // MAX_POINTS))
    parts.append("<h2>Signals</h2>")
    if every > 1:
        parts.append(f"<p class=\"note\">{result.t.size} samples, drawn every {every}th "
                     f"here; timeseries.csv holds them all.</p>")
    t = result.t[::every]
    for group, (names, unit, tracking) in GROUPS.items():
        if not all(n in result.names for n in names):
            continue
        figure = make_subplots(rows=len(names), cols=1, shared_xaxes=True,
                               vertical_spacing=0.04)
        for row, name in enumerate(names, start=1):
            figure.add_trace(go.Scatter(x=t, y=_finite(result[name][::every]), name=name,
                                        mode="lines", line={"width": 1.2}), row=row, col=1)
            if tracking and f"{name}_ref" in result.names:
                figure.add_trace(go.Scatter(x=t, y=_finite(result[f"{name}_ref"][::every]),
                                            name=f"{name} desired", mode="lines",
                                            line={"dash": "dash", "width": 1.0}),
                                 row=row, col=1)
            if group.endswith("inputs"):
                applied = name.replace("u_", "u_applied_")
                figure.add_trace(go.Scatter(x=t, y=_finite(result[applied][::every]),
                                            name=f"{applied}", mode="lines",
                                            line={"dash": "dot", "width": 1.0}),
                                 row=row, col=1)
            figure.update_yaxes(title_text=f"{name} ({unit})", row=row, col=1)
        figure.update_xaxes(title_text="time (s)", row=len(names), col=1)
        figure.update_layout(title=group.replace("_", " "), height=170 * len(names) + 90,
                             margin={"l": 70, "r": 20, "t": 50, "b": 40},
                             template="plotly_white", hovermode="x unified")
        parts.append(_figure_html(figure, pio, f"plot-{group}"))
    return title, "\n".join(parts)


def _finite(values):
    return np.where(np.isfinite(values), values, None)


def _sweep_page(directory, go, make_subplots, pio):
    import pandas as pd
    from fwmav.analysis.sweep_figures import is_grid, parameter_columns, scenario_name
    path = directory / "results.parquet"
    try:
        table = pd.read_parquet(path)
    except (OSError, ValueError) as exc:
        raise ConfigError(f"{path}: cannot read the sweep's results ({exc}); run the sweep "
                          f"again to complete it") from None
    record = json.loads((directory / "sweep.json").read_text(encoding="utf-8"))
    failed = int((table["status"] != 0).sum())
    title = f"sweep {directory.resolve().name}: {len(table)} runs"
    parts = [f"<h1>{html.escape(title)}</h1>",
             f"<p>{len(table)} runs of {table['scenario'].nunique()} scenarios, "
             f"{failed} failed; specification {html.escape(str(record.get('spec')))}.</p>"]
    files = [(f.get("what"), f.get("path"), str(f.get("sha256", ""))[:16])
             for f in record.get("files", [])]
    parts += ["<h2>Manifest</h2>", _table(files, ("input", "path", "sha256"), sortable=False)]
    params = parameter_columns(table) or ["run_id"]
    grid = is_grid(table, params)
    metrics = [m for m in ("attitude_rms_error", "position_rms_error",
                           "attitude_max_error", "position_max_error") if m in table]
    parts.append("<h2>Metrics against the swept parameters</h2>")
    for metric in metrics:
        figure = make_subplots(rows=1, cols=len(params), shared_yaxes=True,
                               subplot_titles=params)
        for k, scenario in enumerate(sorted(table["scenario"].unique())):
            group = table[(table["scenario"] == scenario) & (table["status"] == 0)]
            for column, param in enumerate(params, start=1):
                data = group.sort_values(param)
                if grid:
                    data = data.groupby(param, as_index=False)[metric].median()
                figure.add_trace(go.Scatter(
                    x=data[param], y=data[metric], name=scenario_name(scenario),
                    legendgroup=scenario, showlegend=column == 1,
                    mode="lines+markers" if grid else "markers",
                    marker={"color": f"hsl({(k * 67) % 360}, 60%, 45%)", "size": 6}),
                    row=1, col=column)
        figure.update_yaxes(title_text=metric, type="log", row=1, col=1)
        figure.update_layout(title=f"{metric}" + (" (median over the other parameters)"
                                                  if grid else ""),
                             height=380, template="plotly_white",
                             margin={"l": 70, "r": 20, "t": 70, "b": 40})
        parts.append(_figure_html(figure, pio, f"plot-{metric}"))
    outcome = table["outcome"] if "outcome" in table else table["status"].astype(str)
    counts = pd.crosstab(table["scenario"], outcome)
    kinds = sorted(counts.columns, key=lambda kind: (kind != "ok", str(kind)))
    figure = go.Figure([go.Bar(y=[scenario_name(s) for s in counts.index], x=counts[kind],
                               name=str(kind), orientation="h",
                               marker={"color": "#2ca02c"} if kind == "ok" else None)
                        for kind in kinds])
    figure.update_layout(barmode="stack", title="runs by outcome", template="plotly_white",
                         height=160 + 40 * len(counts), xaxis_title="runs",
                         margin={"l": 160, "r": 20, "t": 50, "b": 40})
    parts += ["<h2>Failures by reason</h2>", _figure_html(figure, pio, "plot-failures")]
    shown = [c for c in ("run_id", "scenario", *params, "outcome", "t_stop", *metrics,
                         "wall_time", "reason") if c in table]
    parts += ["<h2>Runs</h2><p class=\"note\">Click a heading to sort.</p>",
              "<div class=\"scroll\">",
              _table(table[shown].itertuples(index=False), shown), "</div>"]
    return title, "\n".join(parts)


def _animation(path):
    kind = path.suffix.lower()
    if kind not in (".mp4", ".gif") or not path.is_file():
        raise ConfigError(f"--animation {path}: give an .mp4 or .gif file that fwmav "
                          f"animate wrote")
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    if kind == ".mp4":
        tag = (f"<video controls loop muted width=\"800\" "
               f"src=\"data:video/mp4;base64,{data}\"></video>")
    else:
        tag = f"<img alt=\"animation\" width=\"480\" src=\"data:image/gif;base64,{data}\">"
    return f"\n<h2>Animation</h2>\n{tag}\n"
