#!/usr/bin/env python3
"""The results page of a benchmark campaign: one self-contained report.html that opens from disk.

    python3 scripts/plot/report.py results/full [--ablation results/ablation] [--out FILE]

Reads the campaign folder that `wbmo benchmark` wrote (results.json, table.md, units/ for the
histories, figures/*.svg from `wbmo plot`, videos/*.mp4, rollouts.json) and, when given or when
it sits next to the campaign as ../ablation, the ablation folder (scripts/report/ablation.py).
Writes FILE (default <results>/report.html) with:
  - the campaign's config file, config hash (the resume fingerprint), versions, units, wall time;
  - Table II (table.md) and the verdicts of the initial roll-outs of every set (from the units);
  - the figures, their SVG inlined; the videos, linked relative to the page (kept next to it);
  - the ablation table;
  - every unit, whose convergence curve (best feasible F against roll-outs) is drawn on demand
    by a few lines of inline JavaScript from data embedded in the page.
Nothing is fetched from the network. A part whose input is missing is left out with a note;
the script fails (exit 1, the file named) only on unreadable input.
"""
import argparse
import html
import json
import math
import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "report"))


class ReportError(Exception):
    """Unreadable input; the message names the file."""


def load_json(path):
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError) as e:
        raise ReportError(f"{path}: {e}") from None


def esc(x):
    return html.escape(str(x), quote=True)


def markdown_table(lines):
    """HTML of a Markdown table given as its '|' lines (header, separator, rows)."""
    rows = [[c.strip() for c in l.strip().strip("|").split("|")] for l in lines if l.strip()]
    if len(rows) < 2:
        return ""
    head, body = rows[0], [r for r in rows[2:]]
    out = ["<table><thead><tr>"]
    out += [f"<th>{esc(c)}</th>" for c in head]
    out.append("</tr></thead><tbody>")
    for r in body:
        out.append("<tr>" + "".join(f"<td>{esc(c)}</td>" for c in r) + "</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def table_ii(folder):
    path = folder / "table.md"
    if not path.exists():
        return "<p class=note>No table.md in this folder.</p>"
    lines = path.read_text().splitlines()
    table = [l for l in lines if l.startswith("|")]
    notes = [l for l in lines if l and not l.startswith("|") and not l.startswith("#")]
    return markdown_table(table) + "".join(f"<p class=note>{esc(n)}</p>" for n in notes)


def initial_verdicts(results):
    """One row per set: its initial F and whether the start is feasible (from the units)."""
    seen = {}
    for u in results["units"]:
        seen.setdefault(u["set"], u)
    out = ["<table><thead><tr><th>set</th><th>initial verdict</th><th>initial F</th></tr>"
           "</thead><tbody>"]
    for name, u in seen.items():
        ok = u.get("feasible_start")
        f = u.get("F_initial")
        out.append(f"<tr><td>{esc(name)}</td><td>{'feasible' if ok else 'INFEASIBLE'}</td>"
                   f"<td>{'' if f is None else f'{f:.3f}'}</td></tr>")
    out.append("</tbody></table>")
    return "".join(out)


def rollout_pair(folder):
    """The initial and the best roll-out of the trajectory set (rollouts.json), margins included."""
    path = folder / "rollouts.json"
    if not path.exists():
        return ""
    r = load_json(path)
    names = sorted(set(r.get("initial", {}).get("margins", {})) |
                   set(r.get("best", {}).get("margins", {})))
    out = ["<table><thead><tr><th>roll-out</th><th>F</th><th>feasible</th><th>outcome</th>"]
    out += [f"<th>{esc(n)}</th>" for n in names]
    out.append("</tr></thead><tbody>")
    for key in ("initial", "best"):
        if key not in r:
            continue
        x = r[key]
        label = key if key == "initial" else f"best ({x.get('unit', '')})"
        cost = x["cost"] if "cost" in x else x["F"]  # task::EvaluationJson; "F" before session 6
        out.append(f"<tr><td>{esc(label)}</td><td>{cost:.3f}</td><td>{x['feasible']}</td>"
                   f"<td>{esc(x.get('outcome', ''))}</td>")
        out += [f"<td>{x['margins'].get(n, float('nan')):+.4f}</td>" for n in names]
        out.append("</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def figures(folder):
    fig_dir = folder / "figures"
    svgs = sorted(fig_dir.glob("*.svg")) if fig_dir.is_dir() else []
    if not svgs:
        return "<p class=note>No figures/*.svg: run <code>wbmo plot</code> on this folder.</p>"
    out = []
    for svg in svgs:
        text = svg.read_text()
        start = text.find("<svg")
        if start < 0:
            raise ReportError(f"{svg}: not an SVG file")
        out.append(f"<figure>{text[start:]}<figcaption>{esc(svg.stem)}</figcaption></figure>")
    return "".join(out)


def videos(folder, page_dir):
    vid_dir = folder / "videos"
    mp4 = sorted(vid_dir.glob("*.mp4")) if vid_dir.is_dir() else []
    if not mp4:
        return "<p class=note>No videos in this folder.</p>"
    out = []
    for v in mp4:
        rel = os.path.relpath(v, page_dir)
        out.append(f"<figure><video controls preload=none src=\"{esc(rel)}\"></video>"
                   f"<figcaption><a href=\"{esc(rel)}\">{esc(v.name)}</a></figcaption></figure>")
    return "".join(out)


def ablation(folder):
    if folder is None or not folder.is_dir():
        return "<p class=note>No ablation folder.</p>"
    import ablation as ab  # scripts/report/ablation.py

    return markdown_table(ab.table_lines(folder))


def convergence_points(history):
    """Best feasible F so far, at the roll-outs where it changes (and at the last one)."""
    pts, best = [], math.inf
    fs, ok = history.get("f", []), history.get("feasible", [])
    for i, (f, good) in enumerate(zip(fs, ok)):
        if good and f is not None and f < best:
            best = f
            pts.append([i + 1, f])
    if pts and pts[-1][0] != len(fs):
        pts.append([len(fs), best])
    return pts


def units(folder, results):
    data, rows = [], []
    for k, u in enumerate(results["units"]):
        path = folder / "units" / u["set"] / u["algorithm"] / f"seed-{u['seed']}.json"
        pts = convergence_points(load_json(path).get("history", {})) if path.exists() else []
        data.append({"id": u["id"], "points": pts})
        i = "" if u.get("I") is None else f"{100 * u['I']:.2f} %"
        f = "" if u.get("F_star") is None else f"{u['F_star']:.3f}"
        rows.append(f"<tr class=unit data-k={k}><td>{esc(u['id'])}</td><td>{esc(u['label'])}</td>"
                    f"<td>{f}</td><td>{i}</td><td>{u['evaluations']}</td>"
                    f"<td>{u['infeasible_evaluations']}</td><td>{esc(u['status'])}</td></tr>")
    table = ("<table id=units><thead><tr><th>unit</th><th>algorithm</th><th>F*</th><th>I</th>"
             "<th>roll-outs</th><th>unsafe</th><th>status</th></tr></thead><tbody>" +
             "".join(rows) + "</tbody></table>")
    blob = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    return table, f"<script type=application/json id=curves>{blob}</script>"


SCRIPT = """
const curves = JSON.parse(document.getElementById('curves').textContent);
function plot(points) {
  const W = 520, H = 220, L = 60, B = 30;
  if (!points.length) return '<p class=note>no feasible roll-out</p>';
  const xs = points.map(p => Math.log10(p[0])), ys = points.map(p => p[1]);
  const x0 = 0, x1 = Math.max(1, Math.max(...xs));
  let y0 = Math.min(...ys), y1 = Math.max(...ys);
  if (y1 - y0 < 1e-9) { y0 -= 1; y1 += 1; }
  const X = x => L + (W - L - 10) * (x - x0) / (x1 - x0);
  const Y = y => 10 + (H - B - 10) * (y1 - y) / (y1 - y0);
  let d = '';
  points.forEach((p, i) => {
    const x = X(Math.log10(p[0])), y = Y(p[1]);
    if (i) d += ' H' + x.toFixed(1);
    d += (i ? ' V' : 'M' + x.toFixed(1) + ',') + y.toFixed(1);
  });
  return `<svg width=${W} height=${H} class=curve><path d="${d}" fill=none stroke=#d62 stroke-width=2/>` +
    `<line x1=${L} y1=${H - B} x2=${W - 10} y2=${H - B} stroke=#444 />` +
    `<line x1=${L} y1=10 x2=${L} y2=${H - B} stroke=#444 />` +
    `<text x=${L - 4} y=14 text-anchor=end>${y1.toFixed(1)}</text>` +
    `<text x=${L - 4} y=${H - B} text-anchor=end>${y0.toFixed(1)}</text>` +
    `<text x=${L} y=${H - 10}>1</text>` +
    `<text x=${W - 10} y=${H - 10} text-anchor=end>${Math.round(10 ** x1)} roll-outs (log)</text>` +
    `<text x=${(L + W) / 2} y=${H - 10} text-anchor=middle>best feasible F so far</text></svg>`;
}
document.querySelectorAll('tr.unit').forEach(tr => tr.addEventListener('click', () => {
  const next = tr.nextElementSibling;
  if (next && next.classList.contains('curve-row')) { next.remove(); return; }
  const row = document.createElement('tr');
  row.className = 'curve-row';
  row.innerHTML = '<td colspan=7>' + plot(curves[+tr.dataset.k].points) + '</td>';
  tr.after(row);
}));
"""

STYLE = """
body { font-family: sans-serif; margin: 2em; max-width: 1400px; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
th { background: #eee; } td:first-child, th:first-child { text-align: left; }
tr.unit { cursor: pointer; } tr.unit:hover { background: #fe9; }
figure { display: inline-block; margin: 0.5em; vertical-align: top; }
figure svg { max-width: 700px; height: auto; } video { max-width: 480px; }
.note { color: #555; font-size: 0.9em; } pre { background: #f6f6f6; padding: 0.5em; }
.curve text { font-size: 11px; }
"""


def build(folder, ablation_dir, out):
    results = load_json(folder / "results.json")
    c = results.get("campaign", {})
    wall = c.get("unit_wall_seconds_sum")
    wall_text = "" if wall is None else f"{wall / 3600:.2f} h summed over units"
    units_table, curves = units(folder, results)
    meta = [("problem", c.get("problem", "")), ("config file", c.get("config_file", "")),
            ("config hash (resume fingerprint)", c.get("config_hash", "")),
            ("created", c.get("created", "")),
            ("units finished", f"{c.get('units_finished', len(results['units']))} of "
                               f"{c.get('units_total', '?')}"),
            ("wall time", wall_text)]
    parts = [
        "<!DOCTYPE html><html><head><meta charset=utf-8>",
        f"<title>wbmo report: {esc(folder.name)}</title><style>{STYLE}</style></head><body>",
        f"<h1>wbmo campaign report: {esc(folder)}</h1>",
        "<table>" + "".join(f"<tr><th>{esc(k)}</th><td>{esc(v)}</td></tr>" for k, v in meta) +
        "</table>",
        "<h2>Versions</h2><pre>" + esc(json.dumps(c.get("versions", {}), indent=1)) + "</pre>",
        "<h2>Table II</h2>", table_ii(folder),
        "<h2>Initial roll-outs</h2>", initial_verdicts(results), rollout_pair(folder),
        "<h2>Figures</h2>", figures(folder),
        "<h2>Videos</h2>", videos(folder, out.parent.resolve()),
        "<h2>Ablation</h2>", ablation(ablation_dir),
        "<h2>Units</h2><p class=note>Click a unit for its convergence curve.</p>", units_table,
        "<h2>Campaign spec</h2><pre>" + esc(json.dumps(c.get("spec", {}), indent=1)) + "</pre>",
        curves, f"<script>{SCRIPT}</script></body></html>",
    ]
    out.write_text("".join(parts))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("results", help="results folder of `wbmo benchmark`")
    p.add_argument("--ablation", help="ablation folder (default: ../ablation when it exists)")
    p.add_argument("--out", help="output file (default: <results>/report.html)")
    args = p.parse_args()
    folder = Path(args.results)
    ablation_dir = Path(args.ablation) if args.ablation else folder.resolve().parent / "ablation"
    if args.ablation and not ablation_dir.is_dir():
        print(f"report.py: {ablation_dir}: no such folder", file=sys.stderr)
        return 1
    out = Path(args.out) if args.out else folder / "report.html"
    try:
        build(folder, ablation_dir, out)
    except ReportError as e:
        print(f"report.py: {e}", file=sys.stderr)
        return 1
    print(f"report.py: wrote {out} ({out.stat().st_size // 1024} KiB)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
