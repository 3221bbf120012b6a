"""Short, readable labels for a sweep's figures and page, from its data dictionary.

Imported by plot_figures.py, plot_contrasts.py and write_page.py (it needs no matplotlib).
table.columns.json (written beside table.csv) gives every column a unit and a one-line
description; an axis label is that description's first clause with its unit:

  comms_beacon  "time between V2V broadcasts, a multiple of h; 0 = every step (input comms.beacon)", s
                -> "time between V2V broadcasts (s)"
  kv            "gain on each relative velocity (input kv)", 1/s
                -> "kv: gain on each relative velocity (1/s)"   (a short symbol keeps its name)

Labels that name many fields (a series "d = 4, r = 2, kv = 0.5, ...", a contrast's sides) are cut
to a bounded length with an ellipsis, so that no legend or title can widen a figure without end.
"""

import json
import os
import re
import textwrap

#: Longest axis label, in characters, before it is cut at a word.
AXIS_LABEL_CHARS = 60
#: Longest series or contrast label (a legend entry, one side of a contrast).
SERIES_LABEL_CHARS = 40


def read_dictionary(sweep_dir):
    """{column: {"unit": ..., "description": ...}} from table.columns.json ({} when absent)."""
    try:
        with open(os.path.join(sweep_dir, "table.columns.json")) as f:
            doc = json.load(f)
    except (OSError, ValueError):
        return {}
    return {c.get("name"): c for c in doc.get("columns", []) if isinstance(c, dict)}


def unit_text(unit):
    """A unit as a label shows it: m/s^2 -> m/s², nothing for "1" (dimensionless) or "" (text)."""
    if not unit or unit == "1":
        return ""
    return unit.replace("^2", "\u00b2").replace("^3", "\u00b3")


def abbreviate(text, limit=SERIES_LABEL_CHARS):
    """text cut at a word boundary to at most `limit` characters, an ellipsis marking the cut."""
    text = " ".join(str(text).split())
    if len(text) <= limit:
        return text
    cut = text[:limit - 1]
    space = max(cut.rfind(" "), cut.rfind(","))
    if space >= limit // 2:
        cut = cut[:space]
    return cut.rstrip(" ,;:=") + "\u2026"


def first_clause(description):
    """The description without its "(input x)" tail, its "mode:" head, and past its first clause."""
    text = re.sub(r"\s*\((input [^)]*|derived)\)\s*$", "", description or "").strip()
    text = re.sub(r"^[a-z_]+: ", "", text)  # "bernoulli: probability ..." names the mode it needs
    text = re.sub(r" \([^()]*\)", "", text)  # remarks in parentheses ("(vehicles.tau fixed)")
    text = re.split(r"; |, (?=a |an |the |0 |<|>)|: ", text, maxsplit=1)[0]
    return text.strip()


def axis_label(column, dictionary, fallback=None):
    """"time between V2V broadcasts (s)" for a column; `fallback` (or the column) when the
    dictionary does not know it."""
    entry = dictionary.get(column)
    name = fallback or column
    if column == "D0":
        return "D0: leader's maximum deceleration (m/s\u00b2)"
    if not entry or not entry.get("unit"):  # a text column: its name says more than its modes
        return name
    text = first_clause(entry.get("description", ""))
    if not text:
        return name
    if len(name) <= 3:  # r, d, kv, kp, hw, D0: the symbol is what readers know
        text = "%s: %s" % (name, text)
    text = abbreviate(text, AXIS_LABEL_CHARS)
    unit = unit_text(entry.get("unit", ""))
    return "%s (%s)" % (text, unit) if unit else text


def wrap(text, width):
    """text in lines of at most `width` characters (a title over a figure of bounded width)."""
    return "\n".join(textwrap.wrap(" ".join(str(text).split()), width=max(20, int(width))))


def short(text, width=SERIES_LABEL_CHARS, lines=2):
    """A series or contrast label in at most `lines` lines of `width` characters: wrapped at
    words, the last line cut with an ellipsis when more is left (labels stay distinct as far as
    they can while no label grows a legend or a title without bound)."""
    parts = textwrap.wrap(" ".join(str(text).split()), width=width) or [""]
    if len(parts) > lines:
        parts = parts[:lines - 1] + [abbreviate(" ".join(parts[lines - 1:]), width)]
    return "\n".join(parts)


def value_label(column, dictionary, field, value):
    """"d = 4 m": a field and a value with the column's unit."""
    unit = unit_text((dictionary.get(column) or {}).get("unit", ""))
    return "%s = %s%s" % (field, value, (" " + unit) if unit else "")
