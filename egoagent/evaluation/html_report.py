"""A run's report as one self-contained HTML page (``egoagent report RUN_DIR --html report.html``).

The page shows the figures of ``metrics.json`` (it is handed the very dict that file is written from), the per-type
table and an inline SVG chart of it, the failure modes, and every episode in a table that sorts by any column and
filters by text. Each failed episode links to its trace; a bounded number of them are shown in detail: the strip of
frames that ``egoagent trace video --strip`` draws (runs that perceive through the camera), or the plans and the
last steps from the trace (oracle runs, BabyAI). CSS, script and images are inline; the page loads nothing.
"""

from __future__ import annotations

import base64
import html
import json
import os
import tempfile
import urllib.parse
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from egoagent.errors import UserError
from egoagent.evaluation.metrics import FAILURE_MODES, FAULT_LABELS, episode_metrics
from egoagent.evaluation.report import METRIC_COLUMNS
from egoagent.evaluation.store import RunDir

CAMERA_MODES = ("gt-frames", "learned")  # perception modes whose episodes replay as frames
LAST_STEPS = 40  # steps of a failed oracle episode shown (the last ones: where it went wrong)
MAX_ITERATIONS = 12  # plans of a failed oracle episode shown (the first and the last ones)


@dataclass
class HtmlSummary:
    """What :func:`write_html` put on the page."""

    path: Path
    episodes: int
    failed: int
    detailed: int  # failed episodes shown with a strip or their plans and steps
    strips: int  # of those, how many with a strip of frames
    strip_errors: int  # strips that could not be drawn (the card says why)


def _e(x: Any) -> str:
    return html.escape(str(x), quote=True)


def _num(x: Any) -> str:
    return f"{x:.2f}" if isinstance(x, float) else str(x)


def pick_failed(records: Sequence[Mapping[str, Any]], n: int) -> list[Mapping[str, Any]]:
    """Up to ``n`` failed episodes, taken in turn from each failure mode (in the failure table's order), so each
    mode is shown before any shows a second episode; within a mode, in run order."""
    by_mode: dict[str, list[Mapping[str, Any]]] = {}
    for r in records:
        if not r["success"]:
            by_mode.setdefault(str(r.get("failure_mode") or "other"), []).append(r)
    order = [m for m in FAILURE_MODES if m in by_mode] + sorted(set(by_mode) - set(FAILURE_MODES))
    picked: list[Mapping[str, Any]] = []
    depth = 0
    while len(picked) < n and any(depth < len(by_mode[m]) for m in order):
        picked += [by_mode[m][depth] for m in order if depth < len(by_mode[m])][: n - len(picked)]
        depth += 1
    return picked


def strip_png(trace: Mapping[str, Any], frames: int) -> bytes:
    """The PNG strip of ``frames`` steps that ``egoagent trace video TRACE --out x.png --strip N`` writes."""
    from egoagent.evaluation.replay import trace_env
    from egoagent.sim.camera_video import write_video

    with tempfile.TemporaryDirectory(prefix="egoagent-strip-") as d:
        out = Path(d) / "strip.png"
        write_video(dict(trace), out, trace_env, frames)
        return out.read_bytes()


def _trace_href(run: RunDir, episode_id: str, page: Path) -> str:
    rel = os.path.relpath(run.trace_path(episode_id).resolve(), page.resolve().parent)
    return urllib.parse.quote(Path(rel).as_posix())


def _anchor(episode_id: str) -> str:
    return "ep-" + "".join(c if c.isalnum() else "-" for c in episode_id)


# ---- pieces of the page ---------------------------------------------------------------------------------------


def _cards(metrics: Mapping[str, Any]) -> str:
    items = [(c, _num(metrics[c]), "%") for c in METRIC_COLUMNS]
    items += [
        ("episodes", str(metrics["episodes"]), ""),
        ("failed", str(metrics["failures"]["failed"]), ""),
        ("errors", str(metrics.get("errors", 0)), ""),
        ("mean steps", _num(metrics.get("mean_steps", 0.0)), ""),
    ]
    if metrics.get("mean_reward") is not None:
        items.append(("mean reward", _num(metrics["mean_reward"]), ""))
    cells = "".join(
        f'<div class="card" data-metric="{_e(k)}"><div class="label">{_e(k)}</div>'
        f'<div class="value">{_e(v)}</div><div class="unit">{u}</div></div>'
        for k, v, u in items
    )
    return f'<div class="cards" id="overall">{cells}</div>'


def _per_type_table(metrics: Mapping[str, Any]) -> str:
    head = "".join(f'<th class="num">{c}</th>' for c in (*METRIC_COLUMNS, "Episodes", "Failed"))
    rows = []
    for t, m in metrics["per_type"].items():
        failed = sum(m.get("failures", {}).values())
        cells = "".join(f'<td class="num" data-col="{c}">{_num(m[c])}</td>' for c in METRIC_COLUMNS)
        cells += f'<td class="num" data-col="episodes">{m["episodes"]}</td>'
        cells += f'<td class="num" data-col="failed">{failed}</td>'
        rows.append(f'<tr data-type="{_e(t)}"><th scope="row">{_e(t)}</th>{cells}</tr>')
    return (
        f'<table class="grid" id="per-type"><thead><tr><th>Task type</th>{head}</tr></thead>'
        f"<tbody>{''.join(rows)}</tbody></table>"
    )


SR_COLOUR, GC_COLOUR = "#2f6fd0", "#e3902e"


def per_type_svg(metrics: Mapping[str, Any]) -> str:
    """Horizontal bars of SR and GC per task type, 0-100 %, as inline SVG (each bar carries its value)."""
    types = list(metrics["per_type"])
    label_w = round(
        16 + 6.5 * max((len(t) for t in types), default=8)
    )  # 12 px text: about 6.5 px a character
    plot_w, row_h, top, bottom = 300, 38, 30, 28
    width, height = label_w + plot_w + 44, top + row_h * max(1, len(types)) + bottom
    out = [
        f'<svg id="per-type-chart" viewBox="0 0 {width} {height}" width="{width}" height="{height}" '
        f'style="max-width:100%;height:auto" role="img" aria-label="SR and GC per task type">'
    ]
    for tick in (0, 25, 50, 75, 100):
        x = label_w + plot_w * tick / 100
        out.append(
            f'<line x1="{x:.1f}" y1="{top - 6}" x2="{x:.1f}" y2="{height - bottom}" class="gridline"/>'
            f'<text x="{x:.1f}" y="{height - bottom + 16}" class="tick">{tick}</text>'
        )
    for i, t in enumerate(types):
        y = top + i * row_h
        out.append(
            f'<text x="{label_w - 10}" y="{y + row_h / 2 + 4:.1f}" class="ylabel">{_e(t.replace("_", " "))}</text>'
        )
        for j, (col, colour) in enumerate((("SR", SR_COLOUR), ("GC", GC_COLOUR))):
            v = float(metrics["per_type"][t][col])
            by = y + 5 + j * 14
            w = plot_w * v / 100
            out.append(
                f'<rect x="{label_w}" y="{by}" width="{w:.1f}" height="12" fill="{colour}" '
                f'data-type="{_e(t)}" data-col="{col}" data-value="{v:.2f}"><title>{_e(t)} {col} {v:.2f} %</title></rect>'
                f'<text x="{label_w + w + 5:.1f}" y="{by + 10}" class="barval">{v:.1f}</text>'
            )
    lx = label_w
    for col, colour in (("SR", SR_COLOUR), ("GC", GC_COLOUR)):
        out.append(
            f'<rect x="{lx}" y="6" width="12" height="12" fill="{colour}"/>'
            f'<text x="{lx + 17}" y="16" class="legend">{col}</text>'
        )
        lx += 60
    out.append(f'<text x="{label_w + plot_w / 2}" y="{height - 2}" class="axis">percent</text></svg>')
    return "".join(out)


def _failure_table(metrics: Mapping[str, Any]) -> str:
    f = metrics["failures"]
    rows = []
    for k, count in f["counts"].items():
        if not count:
            continue
        pct = float(f["percent"][k])
        rows.append(
            f'<tr data-mode="{_e(k)}"><th scope="row">{_e(FAILURE_MODES.get(k, k))}</th>'
            f'<td class="num" data-col="count">{count}</td><td class="num" data-col="percent">{_num(pct)}</td>'
            f'<td class="barcell"><span class="bar" style="width:{pct:.1f}%"></span></td></tr>'
        )
    if not rows:
        return '<p class="note" id="no-failures">No episode failed.</p>'
    return (
        '<table class="grid" id="failures"><thead><tr><th>Failure mode</th><th class="num">Episodes</th>'
        '<th class="num">% of failures</th><th></th></tr></thead>'
        f"<tbody>{''.join(rows)}</tbody></table>"
    )


def _fault_table(metrics: Mapping[str, Any]) -> str:
    if "faults" not in metrics:
        return ""
    f = metrics["faults"]
    rows = "".join(
        f'<tr data-fault="{_e(m)}"><th scope="row">{_e(FAULT_LABELS.get(m, m))}</th>'
        f'<td class="num" data-col="injected">{v["injected"]}</td>'
        f'<td class="num" data-col="episodes">{v["episodes"]}</td><td class="num" data-col="failed">{v["failed"]}</td></tr>'
        for m, v in f["modes"].items()
    )
    return (
        f'<section><h2>Injected faults</h2><p class="note">{f["episodes_with_faults"]} episodes hit, '
        f"{f['failed_with_faults']} of them failed.</p>"
        '<table class="grid" id="faults"><thead><tr><th>Fault mode</th><th class="num">Injected</th>'
        '<th class="num">Episodes hit</th><th class="num">Of which failed</th></tr></thead>'
        f"<tbody>{rows}</tbody></table></section>"
    )


EPISODE_COLUMNS: tuple[tuple[str, str], ...] = (
    ("Episode", "text"),
    ("Task type", "text"),
    ("Floor plan", "text"),
    ("Result", "text"),
    ("GC", "num"),
    ("Path", "num"),
    ("Expert", "num"),
    ("PLWSR", "num"),
    ("Failure mode", "text"),
    ("Wall s", "num"),
    ("Trace", "none"),
)


def _episode_rows(
    run: RunDir, records: Iterable[Mapping[str, Any]], page: Path, detailed: set[str]
) -> list[str]:
    rows = []
    for r in records:
        m = episode_metrics(r)
        ok = bool(r["success"])
        mode = "" if ok else str(r.get("failure_mode") or "other")
        gc = 100.0 * float(m["GC"] or 0.0)
        plw = m["PLWSR"]
        ep = str(r["episode_id"])
        link = f'<a href="#{_anchor(ep)}">{_e(ep)}</a>' if ep in detailed else _e(ep)
        expert = r.get("expert_path_length")
        cells = [
            (link, ep),
            (_e(r["task_type"]), r["task_type"]),
            (_e(r.get("floor_plan") or ""), r.get("floor_plan") or ""),
            (
                '<span class="ok">success</span>' if ok else '<span class="fail">failed</span>',
                "1" if ok else "0",
            ),
            (f"{r.get('gc_met', 0)}/{r.get('gc_total', 0)}", f"{gc:.4f}"),
            (str(r.get("path_length", 0)), str(r.get("path_length", 0))),
            ("" if expert is None else str(expert), "-1" if expert is None else str(expert)),
            ("" if plw is None else f"{100 * plw:.2f}", "-1" if plw is None else f"{100 * plw:.4f}"),
            (_e(FAILURE_MODES.get(mode, mode)) if mode else "", FAILURE_MODES.get(mode, mode)),
            (f"{float(r.get('wall_s') or 0):.1f}", str(r.get("wall_s") or 0)),
            (f'<a href="{_trace_href(run, ep, page)}">trace</a>', ""),
        ]
        tds = "".join(
            f'<td class="{"num" if kind == "num" else ""}" data-sort="{_e(key)}">{shown}</td>'
            for (shown, key), (_, kind) in zip(cells, EPISODE_COLUMNS, strict=True)
        )
        words = " ".join(
            [ep, r["task_type"], r.get("floor_plan") or "", "success" if ok else "failed", mode]
            + ([FAILURE_MODES.get(mode, mode)] if mode else [])
        )
        rows.append(
            f'<tr class="{"ok" if ok else "fail"}" data-failed="{0 if ok else 1}" '
            f'data-search="{_e(words.lower())}">{tds}</tr>'
        )
    return rows


def _episode_table(run: RunDir, records: Sequence[Mapping[str, Any]], page: Path, detailed: set[str]) -> str:
    head = "".join(
        f'<th class="{"num" if kind == "num" else ""}" data-kind="{kind}"'
        + ("" if kind == "none" else ' tabindex="0" aria-sort="none"')
        + f">{_e(name)}</th>"
        for name, kind in EPISODE_COLUMNS
    )
    n = len(records)
    return (
        '<div class="controls"><input id="filter" type="search" placeholder="Filter: words in any column, '
        'e.g. FloorPlan20 or not found" aria-label="filter episodes" autocomplete="off">'
        '<label><input id="failed-only" type="checkbox"> failed only</label>'
        f'<span class="count"><span id="shown">{n}</span> of {n} episodes</span></div>'
        f'<div class="scroll"><table class="grid episodes" id="episodes"><thead><tr>{head}</tr></thead>'
        f"<tbody>{''.join(_episode_rows(run, records, page, detailed))}</tbody></table></div>"
    )


def _plan_and_steps(trace: Mapping[str, Any]) -> str:
    its = list(trace.get("iterations") or [])
    shown = its if len(its) <= MAX_ITERATIONS else its[: MAX_ITERATIONS // 2] + its[-MAX_ITERATIONS // 2 :]
    rows = []
    for i, it in enumerate(shown):
        if len(its) > MAX_ITERATIONS and i == MAX_ITERATIONS // 2:
            rows.append(
                f'<tr class="gap"><td colspan="5">... {len(its) - MAX_ITERATIONS} iterations left out ...</td></tr>'
            )
        call = it.get("call") or {}
        plan = "; ".join(str(p) for p in it.get("plan") or []) or str(call.get("reason") or "")
        rows.append(
            f'<tr><td class="num">{_e(it.get("index", ""))}</td><td>{_e(it.get("mode", ""))}</td>'
            f'<td>{_e(call.get("status", ""))}</td><td class="num">{_e(it.get("steps_before", ""))}</td>'
            f'<td class="plan">{_e(plan)}</td></tr>'
        )
    parts = []
    if rows:
        parts.append(
            f"<h4>Plans ({len(its)} iterations)</h4>"
            '<table class="grid small"><thead><tr><th>#</th><th>mode</th><th>status</th><th>at step</th>'
            f"<th>plan</th></tr></thead><tbody>{''.join(rows)}</tbody></table>"
        )
    steps = list(trace.get("steps") or [])
    if steps:
        tail = steps[-LAST_STEPS:]
        lines = []
        for s in tail:
            ok = bool(s.get("success", True))
            act = f"{s.get('action') or '(none sent)'} {s.get('target') or ''}".rstrip()
            note = f"  {s['error']}" if s.get("error") else ""
            plan = f"  [{s['plan_step']}]" if s.get("plan_step") else ""
            text = f"{'ok ' if ok else 'ERR'} {s.get('index', '')!s:>4}  {act:<34}{plan}{note}"
            lines.append(f'<span class="err">{_e(text)}</span>' if not ok else _e(text))
        what = f"last {len(tail)} of {len(steps)}" if len(steps) > len(tail) else f"all {len(steps)}"
        parts.append(f'<h4>Steps ({what})</h4><pre class="steps">{chr(10).join(lines)}</pre>')
    return "".join(parts) or '<p class="note">The trace holds no plan and no step.</p>'


def _detail_card(
    run: RunDir, r: Mapping[str, Any], page: Path, camera: bool, strip_frames: int
) -> tuple[str, bool, bool]:
    """One failed episode's card; (html, drew a strip, a strip failed)."""
    ep = str(r["episode_id"])
    mode = str(r.get("failure_mode") or "other")
    trace: dict[str, Any] = {}
    problem = None
    try:
        trace = json.loads(run.trace_path(ep).read_text())
    except (OSError, ValueError) as e:
        problem = f"its trace cannot be read ({type(e).__name__})"
    result = trace.get("result") or {}
    reason = result.get("reason") or r.get("error") or ""
    head = (
        f'<div class="card-head"><h3>{_e(ep)}</h3><span class="tag">{_e(FAILURE_MODES.get(mode, mode))}</span>'
        f'<a href="{_trace_href(run, ep, page)}">trace JSON</a></div>'
        f'<p class="meta">{_e(r["task_type"])}{" on " + _e(r["floor_plan"]) if r.get("floor_plan") else ""}'
        f" - goal conditions {r.get('gc_met', 0)}/{r.get('gc_total', 0)}, {r.get('path_length', 0)} steps"
        f"{'' if r.get('expert_path_length') is None else ' (expert ' + str(r['expert_path_length']) + ')'}"
        f", {r.get('failures', 0)} refused actions</p>"
        + (f'<p class="reason">{_e(reason)}</p>' if reason else "")
    )
    goal = trace.get("goal") or (trace.get("task") or {}).get("goal")
    if goal:
        head += f'<p class="goal"><span>goal</span> <code>{_e(goal)}</code></p>'
    body, drew, failed = "", False, False
    if problem:
        body = f'<p class="note">Not shown: {_e(problem)}.</p>'
    elif camera:
        try:
            png = strip_png(trace, strip_frames)
            b64 = base64.b64encode(png).decode("ascii")
            body = (
                f'<img class="strip" alt="strip of {strip_frames} frames of {_e(ep)}" '
                f'src="data:image/png;base64,{b64}"><p class="caption">{strip_frames} steps from start to end, '
                "as <code>egoagent trace video --strip</code> draws them: the camera's view beside the map "
                "(path in blue, pose in red, what is detected in green).</p>"
            )
            drew = True
        except Exception as e:  # noqa: BLE001 - one episode that cannot be replayed leaves the rest of the page
            failed = True
            first = str(e).splitlines()[0] if str(e) else ""
            body = f'<p class="note">The strip could not be drawn ({_e(type(e).__name__)}: {_e(first)}).</p>'
            body += _plan_and_steps(trace)
    else:
        body = _plan_and_steps(trace)
    if result.get("error"):  # the episode raised: its traceback
        body += (
            f'<details><summary>traceback</summary><pre class="steps">{_e(result["error"])}</pre></details>'
        )
    return f'<article class="detail" id="{_anchor(ep)}">{head}{body}</article>', drew, failed


# ---- the page -------------------------------------------------------------------------------------------------

CSS = """
:root{--fg:#1d2330;--muted:#5d6778;--line:#dfe3ea;--bg:#f6f7f9;--ok:#1d7a46;--fail:#b3261e;--acc:#2f6fd0}
*{box-sizing:border-box}
body{margin:0;font:14px/1.45 system-ui,-apple-system,"Segoe UI",Roboto,"Helvetica Neue",Arial,sans-serif;
 color:var(--fg);background:var(--bg)}
header{background:#1f2a3c;color:#fff;padding:18px 28px}
header h1{margin:0 0 4px;font-size:20px;font-weight:600}
header .sub{color:#c6cfdd;font-size:13px}
header .sub span{margin-right:14px;white-space:nowrap}
main{max-width:1180px;margin:0 auto;padding:8px 28px 40px}
section{background:#fff;border:1px solid var(--line);border-radius:8px;padding:14px 18px;margin:16px 0}
h2{font-size:16px;margin:0 0 10px;font-weight:600}
h3{font-size:14px;margin:0;font-family:ui-monospace,SFMono-Regular,Menlo,Consolas,monospace}
h4{font-size:13px;margin:12px 0 6px;color:var(--muted);font-weight:600}
.cards{display:grid;grid-template-columns:repeat(auto-fit,minmax(112px,1fr));gap:10px;margin:16px 0}
.card{background:#fff;border:1px solid var(--line);border-radius:8px;padding:10px 12px}
.card .label{font-size:11px;text-transform:uppercase;letter-spacing:.05em;color:var(--muted)}
.card .value{font-size:24px;font-weight:600;font-variant-numeric:tabular-nums;display:inline}
.card .unit{display:inline;margin-left:2px;color:var(--muted)}
.two{display:flex;flex-wrap:wrap;gap:24px;align-items:flex-start}
.two>:first-child{flex:0 1 auto;min-width:0}
.two>:last-child{flex:0 0 auto;max-width:100%}
table.grid{border-collapse:collapse;width:100%;font-variant-numeric:tabular-nums}
.grid th,.grid td{padding:5px 8px;border-bottom:1px solid var(--line);text-align:left;vertical-align:top}
.grid thead th{font-size:12px;color:var(--muted);font-weight:600;border-bottom:2px solid var(--line);
 white-space:nowrap}
.grid tbody th{font-weight:500}
.grid .num{text-align:right}
.grid.small{font-size:12px}
.barcell{width:35%}
.bar{display:block;height:10px;background:var(--fail);opacity:.75;border-radius:2px}
svg text{font:12px system-ui,-apple-system,"Segoe UI",Roboto,Arial,sans-serif;fill:var(--fg)}
svg .ylabel{text-anchor:end}
svg .tick,svg .axis{text-anchor:middle;fill:var(--muted);font-size:11px}
svg .barval{font-size:11px;fill:var(--muted)}
svg .gridline{stroke:var(--line);stroke-width:1}
.controls{display:flex;gap:16px;align-items:center;margin-bottom:10px;flex-wrap:wrap}
#filter{flex:1 1 320px;padding:7px 10px;border:1px solid #c5ccd8;border-radius:6px;font:inherit}
.count{color:var(--muted)}
.scroll{max-height:560px;overflow:auto;border:1px solid var(--line);border-radius:6px}
.episodes thead th{position:sticky;top:0;background:#fff;z-index:1}
.episodes th[data-kind="text"],.episodes th[data-kind="num"]{cursor:pointer;user-select:none}
.episodes th[aria-sort="ascending"]::after{content:" \\25B2";font-size:9px}
.episodes th[aria-sort="descending"]::after{content:" \\25BC";font-size:9px}
.episodes tbody tr:hover{background:#f2f6fc}
.episodes td:first-child{font-family:ui-monospace,SFMono-Regular,Menlo,Consolas,monospace;font-size:12px}
.ok{color:var(--ok)} .fail{color:var(--fail)}
tr.ok,tr.fail{color:inherit}
span.ok,span.fail{font-weight:600}
a{color:var(--acc);text-decoration:none} a:hover{text-decoration:underline}
.detail{border-top:1px solid var(--line);padding:14px 0}
.detail:first-of-type{border-top:0;padding-top:4px}
.card-head{display:flex;gap:12px;align-items:baseline;flex-wrap:wrap}
.tag{background:#fbe9e7;color:var(--fail);border-radius:10px;padding:1px 9px;font-size:12px}
.meta,.reason,.goal{margin:4px 0;color:var(--muted)}
.reason{color:var(--fg)}
.goal code{font-size:11px;word-break:break-all}
.goal span{font-size:11px;text-transform:uppercase;letter-spacing:.05em}
img.strip{display:block;width:100%;max-width:960px;height:auto;border:1px solid var(--line);border-radius:4px;margin-top:6px}
pre.steps{background:#f7f8fa;border:1px solid var(--line);border-radius:6px;padding:8px 10px;font-size:12px;
 max-height:320px;overflow:auto;margin:0}
pre.steps .err{color:var(--fail);font-weight:600}
.plan{font-family:ui-monospace,SFMono-Regular,Menlo,Consolas,monospace;font-size:11px;word-break:break-word}
tr.gap td{color:var(--muted);text-align:center}
.note{color:var(--muted)}
details summary{cursor:pointer;color:var(--muted);margin:8px 0 4px}
.caption{color:var(--muted);font-size:12px;margin:4px 0 0}
footer{color:var(--muted);font-size:12px;text-align:center;padding:0 0 24px}
"""

SCRIPT = """
(function(){
  var table=document.getElementById('episodes');
  var body=table.tBodies[0];
  var rows=Array.prototype.slice.call(body.rows);
  var heads=Array.prototype.slice.call(table.tHead.rows[0].cells);
  var box=document.getElementById('filter'), only=document.getElementById('failed-only');
  var shown=document.getElementById('shown');
  function filter(){
    var terms=box.value.toLowerCase().split(/\\s+/).filter(Boolean), n=0;
    rows.forEach(function(r){
      var hay=r.getAttribute('data-search');
      var keep=(!only.checked||r.getAttribute('data-failed')==='1')&&
        terms.every(function(t){return hay.indexOf(t)>=0;});
      r.hidden=!keep; if(keep){n++;}
    });
    shown.textContent=String(n);
  }
  function sortBy(i){
    var th=heads[i], kind=th.getAttribute('data-kind');
    var dir=th.getAttribute('aria-sort')==='ascending'?-1:1;
    heads.forEach(function(h){if(h.hasAttribute('aria-sort')){h.setAttribute('aria-sort','none');}});
    th.setAttribute('aria-sort',dir===1?'ascending':'descending');
    var keyed=rows.map(function(r,j){
      var v=r.cells[i].getAttribute('data-sort');
      return {r:r,j:j,v:kind==='num'?parseFloat(v):v.toLowerCase()};
    });
    keyed.sort(function(a,b){
      var c=kind==='num'?a.v-b.v:(a.v<b.v?-1:a.v>b.v?1:0);
      return c!==0?dir*c:a.j-b.j;
    });
    keyed.forEach(function(k){body.appendChild(k.r);});
    rows=keyed.map(function(k){return k.r;});
  }
  heads.forEach(function(th,i){
    if(th.getAttribute('data-kind')==='none'){return;}
    th.addEventListener('click',function(){sortBy(i);});
    th.addEventListener('keydown',function(e){if(e.key==='Enter'||e.key===' '){e.preventDefault();sortBy(i);}});
  });
  box.addEventListener('input',filter);
  only.addEventListener('change',filter);
  filter();
})();
"""


def _run_line(metrics: Mapping[str, Any], manifest: Mapping[str, Any]) -> str:
    info = metrics.get("run", {})
    cfg = manifest.get("config") or {}
    bits = [
        str(info.get("source") or ""),
        f"{metrics['episodes']} of {info.get('planned_episodes', '?')} episodes",
        f"env {(cfg.get('env') or {}).get('name', '?')}",
        f"perception {(cfg.get('agent') or {}).get('perception', '?')}",
        f"planner {(cfg.get('planner') or {}).get('name', '?')}",
        "ground-truth goals" if info.get("gt_goal") else "goals from the language module",
    ]
    if info.get("git_commit"):
        bits.append(f"commit {info['git_commit']}")
    if manifest.get("created"):
        bits.append(f"started {manifest['created']}")
    return " ".join(f"<span>{_e(b)}</span>" for b in bits if b)


def write_html(
    run: RunDir, metrics: Mapping[str, Any], out: Path, *, details: int = 4, strip_frames: int = 6
) -> HtmlSummary:
    """Write the report page of ``run`` to ``out``. ``metrics`` is what ``metrics.json`` holds (the page shows
    those figures); ``details`` bounds the failed episodes shown with a strip of ``strip_frames`` frames (runs
    that perceive through the camera) or with their plans and steps (the others)."""
    if details < 0 or strip_frames < 1:
        raise UserError("--details must be 0 or more and --strip 1 or more", "e.g. --details 8 --strip 6")
    out = Path(out)
    if not out.parent.is_dir():
        raise UserError(
            f"directory {out.parent} does not exist", "give --html a path in an existing directory"
        )
    manifest = run.manifest()
    records = run.records()
    perception = ((manifest.get("config") or {}).get("agent") or {}).get("perception", "oracle")
    picked = pick_failed(records, details)
    cards, strips, strip_errors = [], 0, 0
    for r in picked:
        camera = perception in CAMERA_MODES and r.get("env", "alfred") == "alfred"
        card, drew, failed = _detail_card(run, r, out, camera, strip_frames)
        cards.append(card)
        strips += drew
        strip_errors += failed
    name = str((metrics.get("run") or {}).get("name") or run.path.name)
    failed_n = int(metrics["failures"]["failed"])
    if failed_n:
        left = failed_n - len(picked)
        how = "a strip of frames" if perception in CAMERA_MODES else "its plans and last steps"
        intro = (
            f"{len(picked)} of {failed_n} failed episodes, each with {how}, taken in turn from each failure mode"
            + (f"; {left} more in the table above (raise --details to show them)." if left else ".")
        )
        detail_html = f'<p class="note">{_e(intro)}</p>{"".join(cards)}'
    else:
        detail_html = '<p class="note">No episode failed.</p>'
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<link rel="icon" href="data:,">
<title>{_e(name)} - egoagent run report</title>
<style>{CSS}</style></head>
<body>
<header><h1>egoagent run report: {_e(name)}</h1><div class="sub">{_run_line(metrics, manifest)}</div></header>
<main>
{_cards(metrics)}
<section><h2>Per task type</h2><div class="two"><div>{_per_type_table(metrics)}</div>
<div>{per_type_svg(metrics)}</div></div></section>
<section><h2>Failure modes <span class="note">({failed_n} failed episodes)</span></h2>{_failure_table(metrics)}</section>
{_fault_table(metrics)}
<section><h2>Episodes</h2>{_episode_table(run, records, out, {str(r["episode_id"]) for r in picked})}</section>
<section><h2>Failed episodes</h2>{detail_html}</section>
</main>
<footer>Figures in percent (SR, GC and their path-length-weighted forms), computed from the run's records: the
numbers of metrics.json. Written by <code>egoagent report {_e(run.path.name)} --html</code>.</footer>
<script>{SCRIPT}</script>
</body></html>
"""
    tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    tmp.write_text(page, encoding="utf-8")
    tmp.replace(out)
    return HtmlSummary(out, len(records), failed_n, len(picked), strips, strip_errors)
