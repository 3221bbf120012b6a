#!/usr/bin/python3
"""Writes a sweep folder's index.html: one static page a reader opens in any browser.

Usage: /usr/bin/python3 scripts/write_page.py results/<sweep> [--rows 20]

draw_sweep.py writes it when `platoon sweep`, `platoon merge` or a stability sweep finishes
(after the figures, or without them: it needs no matplotlib), and scripts/publish_results.sh runs
it on results/published/<sweep>/. A colleague reads it without the sweep file. It holds, from
what the folder has:

  header       the sweep's name, its description, n, the seed, the commit, what the command line
               changed in the sweep file (--seed, --set)
  setup        every field that differs from its default (summary.json's "setup"), with its
               meaning and unit, fixed or varied; the sweep file itself (sweep.json, copied into
               the folder), shown folded
  figures      the figures this run drew (figures/manifest.json; every figures/*.png of a folder
               without one), the SVG linked beside each; when there are none, why, as it is true
               for the copy that drew the folder (--no-figures, no matplotlib, a figure that
               failed, nothing to draw) and how this copy draws them
  probes       a search's probes (probes.csv): per search, combination and D0, every probe in the
               order the bisection ran it, its verdict, n and confidence sequence
  table        the first rows of table.csv (region.csv and checks.csv for a stability sweep),
               each column headed by its name and unit from table.columns.json (its description
               as a tooltip); the columns that hold one value in every row listed once above it
  contrasts    contrasts.csv: per contrast and D0 the paired differences with their intervals
               and each metric's verdict, and a count of the verdicts per contrast
  comparison   comparison.csv (Table I against the paper)
  provenance   table.provenance.json (or summary.json's provenance): build, run, sweep (long
               values, such as a search grid of 160 values, folded)
  files        links to the data files in the folder

No network, no scripts, no external URLs: every link is relative to the folder, so the page works
where the folder is copied. The output is a function of the folder's files alone.
"""

import argparse
import csv
import html
import json
import os
import re
import sys

import figure_files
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
td.text { text-align: left; white-space: normal; overflow-wrap: anywhere; max-width: 60em; }
td.long { text-align: left; white-space: normal; overflow-wrap: anywhere; max-width: 60em; }
details summary { cursor: pointer; } pre.sweep { font-size: 0.8em; max-height: 40em; overflow: auto;
  background: #f7f7f7; padding: 0.5em; white-space: pre-wrap; overflow-wrap: anywhere; }
p.description { max-width: 60em; } .note { color: #555; font-size: 0.9em; }
.equivalent, .non_inferior { background: #e3f4e3; } .a_lower { background: #e3ecf8; }
.a_higher { background: #f8e3e3; } .inconclusive { background: #eee; }
span.below { color: #1a6b1a; } span.above { color: #a31515; } span.undecided { color: #666; }
dl.fixed { column-width: 22em; font-size: 0.85em; } dl.fixed dt { font-weight: bold; }
dl.fixed dd { margin: 0 0 0.4em 1em; }
"""

DATA_FILES = ["sweep.json", "table.csv", "table.columns.json", "table.provenance.json",
              "summary.json", "contrasts.csv", "comparison.csv", "comparison.md", "region.csv",
              "checks.csv", "probes.csv", "probes.columns.json", "search.json",
              "figures/manifest.json"]
#: A value longer than this (characters) is folded: its start shown, the whole behind a click.
LONG_VALUE = 120
#: What the page says when there are no figures, by figures/manifest.json's status.
NO_FIGURES = {
    "no_figures": "No figures: the sweep ran with --no-figures.",
    "no_matplotlib": "No figures: matplotlib was not found when the sweep finished.",
    "failed": "No figures: drawing them failed.",
    "none": "No figures: this sweep has nothing to draw.",
    "drawn": "No figures.",
}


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


def folded(text, limit=LONG_VALUE):
    """A long value folded: its start, and the whole behind a click (<details>)."""
    text = str(text)
    if len(text) <= limit:
        return esc(text)
    return ("<details><summary>%s\u2026 (%d characters)</summary>%s</details>"
            % (esc(text[:limit - 40]), len(text), esc(text)))


def value_text(v):
    """A JSON value as the page shows it: numbers in %g, lists comma-separated."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "%g" % v
    if isinstance(v, list):
        return ", ".join(value_text(x) for x in v)
    if isinstance(v, dict):
        return json.dumps(v, separators=(", ", ": "))
    return str(v)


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


def figures_section(sweep_dir, manifest):
    """The figures this run drew (`manifest`: figures/manifest.json as draw_sweep.py wrote it;
    None: every figures/*.png), or why there are none."""
    fig_dir = os.path.join(sweep_dir, "figures")
    if manifest is not None:
        names = [f for f in manifest.get("files") or [] if f.endswith(".png")
                 and os.path.exists(os.path.join(fig_dir, f))]
    else:
        names = [f for f in (os.listdir(fig_dir) if os.path.isdir(fig_dir) else [])
                 if f.endswith(".png")]
    names = sorted(names, key=figure_order)
    out = ['<h2 id="figures">Figures</h2>']
    status = (manifest or {}).get("status", "drawn")
    message = (manifest or {}).get("message", "")
    if not names:
        out.append("<p>%s</p>" % esc(NO_FIGURES.get(status, "No figures.")))
        if message:
            out.append('<p class="note">%s</p>' % esc(message))
        return out
    if status == "failed" and message:
        out.append('<p class="note">Some figures could not be drawn: %s</p>' % esc(message))
    for name in names:
        stem = name[:-4]
        svg = stem + ".svg"
        link = (' (<a href="figures/%s">SVG</a>)' % esc(svg)
                if os.path.exists(os.path.join(fig_dir, svg)) else "")
        out.append('<figure id="fig-%s"><img src="figures/%s" alt="%s">'
                   '<figcaption>%s%s</figcaption></figure>' % (esc(stem), esc(name), esc(stem),
                                                               esc(name), link))
    return out


def setup_section(sweep_dir, summary, dictionary):
    """What the sweep ran with: every field that differs from its default (summary.json's
    "setup", the registry's fields), the command line's changes, and the sweep file itself."""
    out = ['<h2 id="setup">Setup</h2>']
    setup = summary.get("setup")
    if isinstance(setup, list):
        if setup:
            out.append("<p>Every field that differs from its default (the others have theirs: "
                       "<code>platoon run --list-fields</code> lists them):</p>")
            out.append('<div class="scroll"><table><thead><tr><th>field</th><th>meaning</th>'
                       "<th>value</th><th>unit</th></tr></thead><tbody>")
            for entry in setup:
                field = entry.get("field", "")
                column = entry.get("column") or ""
                meaning = (dictionary.get(column) or {}).get("description") or entry.get("help", "")
                meaning = re.sub(r"\s*\((input [^)]*|derived)\)\s*$", "", meaning)
                unit = sweep_labels.unit_text(entry.get("unit", ""))
                if "value" in entry:
                    value = value_text(entry["value"])
                else:
                    values = entry.get("values") or []
                    count = entry.get("values_count", len(values))
                    value = "varies: %s%s" % (value_text(values),
                                              " (%d values)" % count if count > len(values) else "")
                note = " (as the sweep file writes it)" if entry.get("written") else ""
                out.append('<tr><td class="text"><code>%s</code>%s</td><td class="text">%s</td>'
                           '<td class="long">%s</td><td class="text">%s</td></tr>'
                           % (esc(field), esc(note), esc(meaning), folded(value), esc(unit)))
            out.append("</tbody></table></div>")
        else:
            out.append("<p>Every field has its default (<code>platoon run --list-fields</code>) "
                       "but the ones the axes vary.</p>")
    overrides = summary.get("overrides") or []
    if overrides:
        out.append("<p>The command line changed the sweep file: <code>%s</code> (sweep.json is "
                   "the sweep as changed).</p>" % esc(" ".join(overrides)))
    copy = os.path.join(sweep_dir, "sweep.json")
    try:
        text = open(copy, encoding="utf-8").read()
    except OSError:
        text = None
    if text is not None:
        out.append('<details><summary>The sweep file (<a href="sweep.json">sweep.json</a>, '
                   "%d lines)</summary><pre class=\"sweep\">%s</pre></details>"
                   % (len(text.splitlines()), esc(text)))
    return out


def probes_section(sweep_dir):
    """A search's probes (probes.csv): per search, a row per combination and D0 with its probes in
    the order the bisection ran them (value, verdict, n, confidence sequence)."""
    rows = read_csv(os.path.join(sweep_dir, "probes.csv"))
    if not rows:
        return []
    dictionary = sweep_labels.read_dictionary(sweep_dir, "probes.columns.json")
    header, body = rows[0], rows[1:]
    at = {h: j for j, h in enumerate(header)}
    probe_cols = ("search", "field", "D0", "probe", "value", "verdict", "met", "n", "collided",
                  "cs_lo", "cs_hi", "stopped_by", "probe_confidence", "job_id", "sequence")
    combination = [h for h in header if h not in probe_cols]
    out = ['<h2 id="probes">Probes</h2>',
           '<p><a href="probes.csv">probes.csv</a>: every probe of every search (%d). A probe is '
           "a threshold test of P at one value of the searched field; its verdict (below, above "
           "or undecided) comes from its confidence sequence [lo, hi] at n samples. Each row "
           "lists a bisection's probes in the order it ran them.</p>" % len(body)]
    searches, order = {}, []
    for r in body:
        name = r[at["search"]] if "search" in at else ""
        if name not in searches:
            searches[name] = {}
            order.append(name)
        key = tuple(r[at[h]] for h in combination) + (r[at["D0"]] if "D0" in at else "",)
        searches[name].setdefault(key, []).append(r)
    for name in order:
        cases = searches[name]
        field = next(iter(cases.values()))[0][at["field"]] if "field" in at else "value"
        out.append("<h3>%s</h3>" % esc(name))
        out.append('<div class="scroll"><table><thead><tr>')
        for h in combination + ["D0"]:
            entry = dictionary.get(h, {})
            out.append('<th title="%s">%s<br><small>%s</small></th>'
                       % (esc(entry.get("description", "")), esc(h),
                          esc(sweep_labels.unit_text(entry.get("unit", "")) or "\u00a0")))
        out.append("<th>probes, in order: %s, verdict, n, [lo, hi]</th></tr></thead><tbody>"
                   % esc(field))
        for key, probes in cases.items():
            out.append("<tr>" + "".join("<td>%s</td>" % cell(v)[0] for v in key))
            items = []
            for r in sorted(probes, key=lambda r: int(r[at["probe"]]) if "probe" in at else 0):
                g = lambda h: r[at[h]] if h in at else ""
                items.append('<span class="%s">%s. %s %s, n %s, [%s, %s]</span>'
                             % (esc(g("verdict")), esc(g("probe")), cell(g("value"))[0],
                                esc(g("verdict")), esc(g("n")), cell(g("cs_lo"))[0],
                                cell(g("cs_hi"))[0]))
            out.append('<td class="long">%s</td></tr>' % "; ".join(items))
        out.append("</tbody></table></div>")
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
        out.append('<tr><th>%s</th><td class="text">%s</td></tr>' % (esc(k), folded(text)))
    out.append("</table>")
    return out


def page(sweep_dir, max_rows, manifest=None):
    """The page's HTML; `manifest`: what draw_sweep.py drew (figures/manifest.json is read when
    None)."""
    name = os.path.basename(os.path.normpath(os.path.abspath(sweep_dir)))
    prov = read_json(os.path.join(sweep_dir, "table.provenance.json")) or {}
    summary = read_json(os.path.join(sweep_dir, "summary.json")) or {}
    if not isinstance(summary, dict):
        summary = {}
    name = prov.get("sweep", name) if isinstance(prov, dict) else name
    dictionary = sweep_labels.read_dictionary(sweep_dir)
    if manifest is None:
        manifest = figure_files.read_manifest(os.path.join(sweep_dir, "figures"))
    body = ["<h1>platoon sweep %s</h1>" % esc(name)]
    if summary.get("description"):
        body.append('<p class="description">%s</p>' % esc(summary["description"]))
    if isinstance(prov, dict) and prov:
        body.append("<p>%s job(s), n = %s samples per point, seed %s; commit %s, %s.</p>"
                    % tuple(folded(prov.get(k, "?"), 80) for k in
                            ("jobs", "samples", "seed", "git_commit", "finished")))
    sections = [("setup", "Setup"), ("figures", "Figures"), ("table", "Table")]
    if os.path.exists(os.path.join(sweep_dir, "probes.csv")):
        sections.append(("probes", "Probes"))
    if os.path.exists(os.path.join(sweep_dir, "contrasts.csv")):
        sections.append(("contrasts", "Contrasts"))
    if os.path.exists(os.path.join(sweep_dir, "comparison.csv")):
        sections.append(("comparison", "Comparison"))
    sections += [("provenance", "Provenance"), ("files", "Files")]
    body.append("<nav>" + "".join('<a href="#%s">%s</a>' % s for s in sections) + "</nav>")
    body += setup_section(sweep_dir, summary, dictionary)
    body += figures_section(sweep_dir, manifest)
    data = data_sections(sweep_dir, dictionary, max_rows)
    at = next((i for i, line in enumerate(data) if line.startswith('<h2 id="contrasts"')), len(data))
    body += data[:at] + probes_section(sweep_dir) + data[at:]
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


def write(sweep_dir, manifest=None, max_rows=20):
    """Writes <sweep_dir>/index.html through figure_files (never through a link planted there,
    from an unpredictable temporary name)."""
    figure_files.write_text(os.path.join(sweep_dir, "index.html"), page(sweep_dir, max_rows, manifest))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--rows", type=int, default=20, help="rows of the table shown (20)")
    args = ap.parse_args(argv)
    if not os.path.isdir(args.sweep_dir):
        print("write_page: %s is not a folder" % args.sweep_dir, file=sys.stderr)
        return 2
    write(args.sweep_dir, None, max(1, args.rows))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
