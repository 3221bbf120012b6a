#!/usr/bin/python3
"""Writes a sweep folder's index.html: one static page a reader opens in any browser.

Usage: /usr/bin/python3 scripts/write_page.py results/<sweep> [--rows 20]

`platoon sweep`, `platoon merge` and a stability sweep run it when they finish (after the
figures, or without them: it needs no matplotlib), and scripts/publish_results.sh runs it on
results/published/<sweep>/. The page holds, from what the folder has:

  figures      every figures/*.png (the SVG linked beside it); a note when there are none
  table        the first rows of table.csv (region.csv and checks.csv for a stability sweep),
               each column headed by its name and unit from table.columns.json (its description
               as a tooltip); the columns that hold one value in every row listed once above it
  contrasts    contrasts.csv: per contrast and D0 the paired differences with their intervals
               and each metric's verdict, and a count of the verdicts per contrast
  comparison   comparison.csv (Table I against the paper)
  provenance   table.provenance.json (or summary.json's provenance): build, run, sweep
  files        links to the data files in the folder

No network, no scripts, no external URLs: every link is relative to the folder, so the page works
where the folder is copied. The output is a function of the folder's files alone.
"""

import argparse
import csv
import html
import json
import os
import sys

import sweep_labels

STYLE = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 80em; padding: 0 1em; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ccc; }
nav a { margin-right: 1em; }
figure { margin: 1em 0 2em 0; } figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #555; }
.scroll { overflow-x: auto; }
table { border-collapse: collapse; font-size: 0.8em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; white-space: nowrap; }
th { background: #f3f3f3; vertical-align: bottom; } th small { font-weight: normal; color: #666; }
td.text { text-align: left; }
.equivalent, .non_inferior { background: #e3f4e3; } .a_lower { background: #e3ecf8; }
.a_higher { background: #f8e3e3; } .inconclusive { background: #eee; }
dl.fixed { column-width: 22em; font-size: 0.85em; } dl.fixed dt { font-weight: bold; }
dl.fixed dd { margin: 0 0 0.4em 1em; }
"""

DATA_FILES = ["table.csv", "table.columns.json", "table.provenance.json", "summary.json",
              "contrasts.csv", "comparison.csv", "comparison.md", "region.csv", "checks.csv",
              "probes.csv", "probes.columns.json", "search.json"]


def esc(text):
    return html.escape(str(text), quote=True)


def read_csv(path):
    try:
        with open(path, newline="") as f:
            return list(csv.reader(f))
    except OSError:
        return []


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def cell(text):
    """A cell as the page shows it: numbers to 6 significant digits, text as is."""
    try:
        x = float(text)
    except ValueError:
        return esc(text), "text"
    if text.strip().lower() in ("nan", "inf", "-inf", "na"):
        return esc(text), "text"
    return esc("%.6g" % x), ""


def figure_order(name):
    """The paper's figures first, then the sweep's own, contrasts, generic, distributions last."""
    for rank, prefix in enumerate(["fig", "table1", "contrast_"]):
        if name.startswith(prefix):
            return (rank, name)
    if name.startswith("distributions_"):
        return (5, name)
    if name.startswith("metrics_"):
        return (4, name)
    return (3, name)


def figures_section(sweep_dir):
    fig_dir = os.path.join(sweep_dir, "figures")
    names = sorted((f for f in (os.listdir(fig_dir) if os.path.isdir(fig_dir) else [])
                    if f.endswith(".png")), key=figure_order)
    out = ['<h2 id="figures">Figures</h2>']
    if not names:
        out.append("<p>No figures in figures/: the sweep ran with --no-figures, or matplotlib "
                   "(Debian's python3-matplotlib) was not found when it finished. "
                   "<code>make figures SWEEP=&lt;name&gt;</code> draws them from the table.</p>")
        return out
    for name in names:
        stem = name[:-4]
        svg = stem + ".svg"
        link = (' (<a href="figures/%s">SVG</a>)' % esc(svg)
                if os.path.exists(os.path.join(fig_dir, svg)) else "")
        out.append('<figure id="fig-%s"><img src="figures/%s" alt="%s">'
                   '<figcaption>%s%s</figcaption></figure>' % (esc(stem), esc(name), esc(stem),
                                                               esc(name), link))
    return out


def table_html(header, rows, dictionary, id_, caption, total=None, fixed_out=True):
    """A table of `rows` under `header`; columns with one value in every row of `rows` (and
    more than three rows) are listed above it instead, with their units."""
    out = []
    if not header:
        return out
    keep = list(range(len(header)))
    fixed = []
    if fixed_out and len(rows) > 3:
        keep = []
        for j, name in enumerate(header):
            values = {r[j] if j < len(r) else "" for r in rows}
            if len(values) == 1:
                v = values.pop()
                if v != "":
                    fixed.append((name, v))
            else:
                keep.append(j)
    shown = rows[:total] if total else rows
    out.append('<p id="%s">%s</p>' % (esc(id_), caption))
    if fixed:
        out.append('<p>The same in every row:</p><dl class="fixed">')
        for name, v in fixed:
            entry = dictionary.get(name, {})
            unit = sweep_labels.unit_text(entry.get("unit", ""))
            out.append('<dt title="%s">%s</dt><dd>%s%s</dd>'
                       % (esc(entry.get("description", "")), esc(name), cell(v)[0],
                          (" " + esc(unit)) if unit else ""))
        out.append("</dl>")
    out.append('<div class="scroll"><table><thead><tr>')
    for j in keep:
        entry = dictionary.get(header[j], {})
        unit = sweep_labels.unit_text(entry.get("unit", ""))
        out.append('<th title="%s">%s<br><small>%s</small></th>'
                   % (esc(entry.get("description", "")), esc(header[j]), esc(unit or "\u00a0")))
    out.append("</tr></thead><tbody>")
    for r in shown:
        out.append("<tr>")
        for j in keep:
            text, klass = cell(r[j] if j < len(r) else "")
            if header[j].endswith("_verdict"):
                klass = "text " + esc(r[j])
            out.append('<td class="%s">%s</td>' % (klass, text) if klass else "<td>%s</td>" % text)
        out.append("</tr>")
    out.append("</tbody></table></div>")
    return out


def data_sections(sweep_dir, dictionary, max_rows):
    out = []
    tables = [("table.csv", "table")] if os.path.exists(os.path.join(sweep_dir, "table.csv")) else \
        [(f, os.path.splitext(f)[0]) for f in ("region.csv", "checks.csv")
         if os.path.exists(os.path.join(sweep_dir, f))]
    out.append('<h2 id="table">Table</h2>')
    if not tables:
        out.append("<p>No table in this folder.</p>")
    for name, id_ in tables:
        rows = read_csv(os.path.join(sweep_dir, name))
        if not rows:
            continue
        header, body = rows[0], rows[1:]
        caption = ('<a href="%s">%s</a>: rows 1 to %d of %d, %d columns%s. Hover a column for its '
                   "meaning; units are SI (a blank unit: a count, a probability, a name)."
                   % (esc(name), esc(name), min(max_rows, len(body)), len(body), len(header),
                      ' (<a href="table.columns.json">the data dictionary</a>)'
                      if dictionary else ""))
        out += table_html(header, body, dictionary, id_ + "-rows", caption, total=max_rows)
    contrasts = read_csv(os.path.join(sweep_dir, "contrasts.csv"))
    if contrasts:
        header, body = contrasts[0], contrasts[1:]
        out.append('<h2 id="contrasts">Contrasts</h2>')
        verdict_cols = [j for j, h in enumerate(header) if h.endswith("_verdict")]
        at = {h: j for j, h in enumerate(header)}
        if "contrast" in at and verdict_cols:
            counts = {}
            for r in body:
                c = counts.setdefault(r[at["contrast"]], {})
                for j in verdict_cols:
                    key = "%s %s" % (header[j][:-len("_verdict")], r[j])
                    c[key] = c.get(key, 0) + 1
            out.append("<ul>")
            for name in counts:
                out.append("<li><b>%s</b>: %s</li>" % (esc(name), esc(", ".join(
                    "%s at %d D0" % (k, v) for k, v in sorted(counts[name].items())))))
            out.append("</ul>")
        wanted = [j for j, h in enumerate(header)
                  if h in ("contrast", "a_label", "b_label", "D0", "n")
                  or h.endswith(("_diff", "_diff_lo", "_diff_hi", "_verdict"))]
        caption = ('<a href="contrasts.csv">contrasts.csv</a>: every row (%d), paired A - B on '
                   "the same samples; the verdicts per metric (the file has every column)"
                   % len(body))
        out += table_html([header[j] for j in wanted], [[r[j] for j in wanted] for r in body],
                          {}, "contrast-rows", caption, fixed_out=False)
    comparison = read_csv(os.path.join(sweep_dir, "comparison.csv"))
    if comparison:
        out.append('<h2 id="comparison">Comparison with the paper</h2>')
        out += table_html(comparison[0], comparison[1:], {}, "comparison-rows",
                          '<a href="comparison.csv">comparison.csv</a> (and <a href="comparison.md">'
                          "comparison.md</a>)", fixed_out=False)
    return out


def provenance_section(sweep_dir):
    prov = read_json(os.path.join(sweep_dir, "table.provenance.json"))
    source = "table.provenance.json"
    if not isinstance(prov, dict):
        summary = read_json(os.path.join(sweep_dir, "summary.json")) or {}
        prov = summary.get("provenance") if isinstance(summary.get("provenance"), dict) else \
            {k: v for k, v in summary.items() if not isinstance(v, (dict, list))}
        source = "summary.json"
    out = ['<h2 id="provenance">Provenance</h2>']
    if not prov:
        out.append("<p>No provenance in this folder.</p>")
        return out
    out.append('<p>From <a href="%s">%s</a>:</p><table>' % (esc(source), esc(source)))
    for k in sorted(prov):
        v = prov[k]
        text = v if isinstance(v, str) else json.dumps(v)
        out.append('<tr><th>%s</th><td class="text">%s</td></tr>' % (esc(k), esc(text)))
    out.append("</table>")
    return out


def page(sweep_dir, max_rows):
    name = os.path.basename(os.path.normpath(os.path.abspath(sweep_dir)))
    prov = read_json(os.path.join(sweep_dir, "table.provenance.json")) or {}
    name = prov.get("sweep", name) if isinstance(prov, dict) else name
    dictionary = sweep_labels.read_dictionary(sweep_dir)
    body = ["<h1>platoon sweep %s</h1>" % esc(name)]
    if isinstance(prov, dict) and prov:
        body.append("<p>%s job(s), n = %s samples per point, seed %s; commit %s, %s.</p>"
                    % tuple(esc(prov.get(k, "?")) for k in
                            ("jobs", "samples", "seed", "git_commit", "finished")))
    sections = [("figures", "Figures"), ("table", "Table")]
    if os.path.exists(os.path.join(sweep_dir, "contrasts.csv")):
        sections.append(("contrasts", "Contrasts"))
    if os.path.exists(os.path.join(sweep_dir, "comparison.csv")):
        sections.append(("comparison", "Comparison"))
    sections += [("provenance", "Provenance"), ("files", "Files")]
    body.append("<nav>" + "".join('<a href="#%s">%s</a>' % s for s in sections) + "</nav>")
    body += figures_section(sweep_dir)
    body += data_sections(sweep_dir, dictionary, max_rows)
    body += provenance_section(sweep_dir)
    body.append('<h2 id="files">Files</h2><ul>')
    for f in DATA_FILES:
        if os.path.exists(os.path.join(sweep_dir, f)):
            body.append('<li><a href="%s">%s</a></li>' % (esc(f), esc(f)))
    body.append("</ul>")
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            "<title>platoon sweep %s</title>\n<style>%s</style>\n</head>\n<body>\n%s\n</body>\n"
            "</html>\n" % (esc(name), STYLE, "\n".join(body)))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--rows", type=int, default=20, help="rows of the table shown (20)")
    args = ap.parse_args(argv)
    if not os.path.isdir(args.sweep_dir):
        print("write_page: %s is not a folder" % args.sweep_dir, file=sys.stderr)
        return 2
    text = page(args.sweep_dir, max(1, args.rows))
    path = os.path.join(args.sweep_dir, "index.html")
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
