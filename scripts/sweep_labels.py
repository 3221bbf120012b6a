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


def read_dictionary(sweep_dir, name="table.columns.json"):
    """{column: {"unit": ..., "description": ...}} from table.columns.json (or another data
    dictionary of the folder: probes.columns.json); {} when absent."""
    try:
        with open(os.path.join(sweep_dir, name)) as f:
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


MODES = re.compile(r"^[a-z0-9_]+: .*; [a-z0-9_]+: ")


def modes_list(description):
    """Whether a description lists a choice's modes ("none: every follower brakes at once;
    cacc: the CACC / CACC+ law"): its first clause describes a mode, not the field."""
    return bool(MODES.match(description or ""))


def field_words(field):
    """"sampling method" for sampling.method: a field's name as words."""
    return str(field).replace(".", " ").replace("_", " ")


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
    if not entry or not entry.get("unit") or modes_list(entry.get("description")):
        return name  # a text column, or modes: the name says more than the first mode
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


#: A field's values a footnote lists before the rest are counted.
FOOTNOTE_VALUES = 6


def json_value_text(v):
    """A JSON value as a label shows it: numbers in %g, booleans lowercase, lists and objects
    compact."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "%g" % v
    if isinstance(v, (dict, list)):
        return json.dumps(v, separators=(",", ":"))
    return str(v)


def folded_values(values, unit=""):
    """"0.1, 0.2 s" or, past FOOTNOTE_VALUES, "0.1, 0.2, ... (160 values) s"."""
    texts = [json_value_text(v) for v in values]
    if len(texts) > FOOTNOTE_VALUES:
        texts = texts[:FOOTNOTE_VALUES - 1] + ["... (%d values)" % len(values)]
    unit = unit_text(unit)
    return ", ".join(texts) + (" " + unit if unit else "")


def setup_phrases(setup, shown=(), values_for=None):
    """["comms.mean_loss = 0.1", "d = 2, 4 m", ...]: the fields of a sweep's setup (summary.json's
    "setup": those that differ from their defaults) whose column is not in `shown`, with their
    values: `values_for(entry)` (the values in a figure's rows, or None to use the entry's own)."""
    out = []
    for entry in setup or []:
        if (entry.get("column") or "") in shown and entry.get("column"):
            continue
        values = values_for(entry) if values_for else None
        if values is None:
            values = [entry["value"]] if "value" in entry else list(entry.get("values") or [])
        if values:
            out.append("%s = %s" % (entry.get("field"), folded_values(values, entry.get("unit", ""))))
    return out


def strip_unit(label):
    """A label without its trailing "(unit)" (for a title that names the axis)."""
    return re.sub(r" \([^()]*\)$", "", label)


def value_label(column, dictionary, field, value, short=False):
    """A field's value labelled from the dictionary: "standstill spacing d = 4 m" (the symbol kept
    after a short field's label), "time between V2V broadcasts = 0.1 s", "sampling method =
    importance" (a choice's modes: its name as words); `short`: "d = 4 m" (legend entries). The
    field's name where the dictionary does not know it."""
    entry = dictionary.get(column) or {}
    unit = unit_text(entry.get("unit", ""))
    tail = " = %s%s" % (value, (" " + unit) if unit else "")
    if short or not entry:
        return "%s%s" % (field, tail)
    description = entry.get("description", "")
    if column == "D0":
        head = "leader's maximum deceleration D0"
    elif modes_list(description) or not first_clause(description):
        head = field_words(field)
    else:
        text = first_clause(description)
        head = "%s %s" % (text, field) if len(str(field)) <= 3 else text
    return "%s%s" % (abbreviate(head, AXIS_LABEL_CHARS), tail)
