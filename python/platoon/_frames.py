"""platoon.load: a results folder (or a run's result files) as tidy frames.

  table      one row per (job, D0): every column of table.csv, typed, with every field's default
             filled in (a cell the table leaves empty at its default, a column it drops because
             no row sets it, read back from the job's experiment in summary.json), and one column
             per metric naming its interval: <metric>_interval = "Wilson", "normal" or
             "confidence sequence" (which one table.csv's _lo/_hi are, row by row)
  links      long form of the per-link columns (link_collisions_<l>, link_p_<l>, ...): one row per
             (job, D0, link), a column per quantity
  proposal   long form of importance sampling's is_proposal_mean: one row per (job, D0, follower)
  probes     a search's probes (probes.csv), contrasts: contrasts.csv, when the folder has them
  columns    {column: {"unit", "label", "description"}} from the data dictionary (the labels the
             figures use); the same is each frame's metadata

With pandas (Debian's python3-pandas) the frames are DataFrames whose .attrs hold "units",
"labels" and "descriptions"; without it each is a platoon.Table: a column name gives a numpy
array, and .units, .labels, .descriptions and .attrs are the same dictionaries.

The fields, their columns, kinds and defaults come from the registry the binary uses, so a field
added there is a column here without a change to this file.
"""

import csv
import io
import json
import os
import re

import numpy as np

from . import _engine
from . import sweep_labels

try:
    import pandas as _pd
except ImportError:  # frames as platoon.Table of numpy arrays
    _pd = None

METRICS = ("p_collision", "expected_collisions", "severity", "severity_given_collision")
LINK_COLUMN = re.compile(r"^(link_[a-z_]+?)_([1-9][0-9]*)$")
PROPOSAL_COLUMN = "is_proposal_mean"
INTERVAL_DESCRIPTION = ("the interval {m}_lo and {m}_hi are in this row: Wilson (crude P at a "
                        "fixed n), normal (estimate -/+ z se: N, S, importance-sampled P) or "
                        "confidence sequence (anytime-valid, under a precision or threshold "
                        "target)")
ID_COLUMNS = ("job_id", "job_index", "combination", "D0")


class Table:
    """A frame without pandas: named numpy arrays of equal length, with the dictionary's units,
    labels and descriptions (also in .attrs, as a DataFrame's)."""

    def __init__(self, columns, attrs):
        self._columns = dict(columns)
        self.attrs = attrs

    @property
    def columns(self):
        return list(self._columns)

    @property
    def units(self):
        return self.attrs["units"]

    @property
    def labels(self):
        return self.attrs["labels"]

    @property
    def descriptions(self):
        return self.attrs["descriptions"]

    def __getitem__(self, name):
        return self._columns[name]

    def __contains__(self, name):
        return name in self._columns

    def __len__(self):
        return len(next(iter(self._columns.values()))) if self._columns else 0

    def rows(self):
        """The rows as dicts."""
        names = self.columns
        return [dict(zip(names, values)) for values in zip(*(self._columns[n] for n in names))]

    def where(self, **equal):
        """The rows whose columns equal the values given, as a Table."""
        keep = np.ones(len(self), dtype=bool)
        for name, value in equal.items():
            keep &= np.asarray([v == value for v in self._columns[name]], dtype=bool)
        return Table({n: a[keep] for n, a in self._columns.items()}, self.attrs)

    def __repr__(self):
        return "Table(%d rows x %d columns: %s)" % (len(self), len(self._columns),
                                                    ", ".join(self.columns[:8]) +
                                                    (", ..." if len(self._columns) > 8 else ""))


class Frames:
    """What platoon.load returns (module comment)."""

    def __init__(self, table, links, proposal, columns, summary=None, provenance=None,
                 probes=None, contrasts=None, folder=None, region=None):
        self.table = table
        self.links = links
        self.proposal = proposal
        self.columns = columns
        self.summary = summary or {}
        self.provenance = provenance or {}
        self.probes = probes
        self.contrasts = contrasts
        self.folder = folder
        self.region = region  # a stability sweep's region.csv (its table: checks.csv)

    def __repr__(self):
        parts = ["table: %d rows" % len(self.table), "links: %d rows" % len(self.links)]
        if len(self.proposal):
            parts.append("proposal: %d rows" % len(self.proposal))
        for name in ("probes", "contrasts", "region"):
            if getattr(self, name) is not None:
                parts.append("%s: %d rows" % (name, len(getattr(self, name))))
        return "Frames(%s%s)" % ("%s; " % self.folder if self.folder else "", ", ".join(parts))


# ----------------------------------------------------------------------------------------------
# Cells and typed columns

def _read_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    return (rows[0], rows[1:]) if rows else ([], [])


def _cell_number(text):
    if text == "NA":
        return float("nan")
    return float(text)


def _typed_cell(field, text):
    """A CSV cell of a registry field as a Python value (None when empty)."""
    if text == "":
        return None
    kind = field["kind"]
    if kind == "number":
        return _cell_number(text)
    if kind in ("integer", "unsigned_integer"):
        return int(float(text)) if ("e" in text or "." in text) else int(text)
    if kind == "boolean":
        return text == "true"
    if kind in ("number_list", "integer_list"):
        items = [t for t in text.split(";") if t != ""]
        return tuple(_cell_number(t) if kind == "number_list" else int(t) for t in items)
    return text


def _json_cell(field, value):
    """A field's value from an experiment's JSON, as _typed_cell gives it."""
    if value is None:
        return None
    if field["kind"] in ("number_list", "integer_list"):
        return tuple(value) if isinstance(value, list) else (value,)
    if field["kind"] == "number":
        return float(value)
    return value


_INT = re.compile(r"^-?[0-9]+$")


def _infer_column(cells):
    """Cells of a column the registry does not describe: ints, floats, booleans or text."""
    present = [c for c in cells if c != ""]
    if present and all(c in ("true", "false") for c in present):
        return [None if c == "" else c == "true" for c in cells]
    if present and all(_INT.match(c) for c in present):
        return [None if c == "" else int(c) for c in cells]
    try:
        return [None if c == "" else _cell_number(c) for c in cells]
    except ValueError:
        return [c if c != "" else None for c in cells]


def _array(values):
    """A numpy array for a column: float with NaN for missing numbers, int where every value is
    an int, bool where every value is a bool, object otherwise."""
    present = [v for v in values if v is not None]
    if not present:  # nothing in this table: missing numbers
        return np.full(len(values), float("nan"))
    if all(isinstance(v, bool) for v in present) and len(present) == len(values):
        return np.asarray(values, dtype=bool)
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        if len(present) == len(values):
            if all(-2 ** 63 <= v < 2 ** 63 for v in present):
                return np.asarray(values, dtype=np.int64)
            if all(0 <= v < 2 ** 64 for v in present):
                return np.asarray(values, dtype=np.uint64)
        elif all(abs(v) < 2 ** 53 for v in present):
            return np.asarray([float("nan") if v is None else float(v) for v in values])
    if present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return np.asarray([float("nan") if v is None else float(v) for v in values])
    out = np.empty(len(values), dtype=object)
    for i, v in enumerate(values):
        out[i] = v
    return out


def _frame(columns, attrs):
    """A DataFrame (pandas) or a Table of the columns {name: [values]}, with attrs."""
    arrays = {name: _array(values) for name, values in columns.items()}
    if _pd is None:
        return Table(arrays, attrs)
    df = _pd.DataFrame(arrays)
    df.attrs.update(attrs)
    return df


def _attrs(names, columns):
    return {"units": {n: columns.get(n, {}).get("unit", "") for n in names},
            "labels": {n: columns.get(n, {}).get("label", n) for n in names},
            "descriptions": {n: columns.get(n, {}).get("description", "") for n in names}}


# ----------------------------------------------------------------------------------------------
# The tidy table

def _field_columns():
    """{column: field} of the registry's input fields that have a column, and of the derived
    columns that show an input field and are blank at its default (sampling_method shows
    sampling.method, event_at_or_behind event.at_or_behind): their key is that field's."""
    out = {}
    for f in _engine.fields():
        if not f["column"]:
            continue
        if f["key"]:
            out[f["column"]] = f
        elif f["blank_at_default"] and f["present_mode"] and _engine.field_of(f["present_mode"]):
            out[f["column"]] = dict(f, key=f["present_mode"])
    return out


def _get_path(doc, key):
    node = doc
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def interval_kind(metric, description, sampling_method, target):
    """Which interval a row's <metric>_lo/_hi are: "confidence sequence" (anytime-valid: every
    metric under a precision or threshold target), else for P "Wilson" (crude sampling) or
    "normal" (importance sampling: the weighted estimate -/+ z se), and "normal" for N, S and S
    given a collision. (The dictionary's description of p_collision_lo names Wilson's interval
    whatever the sampling: this column is what says it row by row.)"""
    if target or "confidence sequence" in (description or "").lower():
        return "confidence sequence"
    if metric == "p_collision":
        return "normal" if sampling_method == "importance" else "Wilson"
    return "normal"


def _table_columns(header, body, dictionary, experiments, target):
    """The typed columns of a table, defaults filled in from each row's experiment, and the
    interval kinds. `experiments[i]`: the experiment JSON of row i (or None); `target`: n was
    chosen by a precision or threshold target."""
    fields = _field_columns()
    out = {}
    for j, name in enumerate(header):
        cells = [r[j] if j < len(r) else "" for r in body]
        if name in fields:
            out[name] = [_typed_cell(fields[name], c) for c in cells]
        else:
            out[name] = _infer_column(cells)
    # Every field's value, also where the table leaves it empty or left its column out.
    for column, field in fields.items():
        values = out.get(column)
        if values is None:
            if not any(e is not None and _get_path(e, field["key"]) is not None for e in experiments):
                continue
            values = [None] * len(body)
            out[column] = values
            dictionary.setdefault(column, {"unit": field["unit"],
                                           "description": "%s (input %s)" % (field["help"],
                                                                             field["key"])})
        for i, e in enumerate(experiments):
            if values[i] is None and e is not None:
                values[i] = _json_cell(field, _get_path(e, field["key"]))
    sampling = out.get("sampling_method") or [None] * len(body)
    for m in METRICS:
        lo = m + "_lo"
        if lo not in out:
            continue
        desc = dictionary.get(lo, {}).get("description", "")
        kinds = [interval_kind(m, desc, sampling[i], target) if out[lo][i] is not None else None
                 for i in range(len(body))]
        out[m + "_interval"] = kinds
        dictionary[m + "_interval"] = {"unit": "", "description": INTERVAL_DESCRIPTION.format(m=m)}
    return out


def _long_links(table_columns, dictionary):
    """One row per (row, link) of the link_<quantity>_<l> columns."""
    stems = {}
    for name in table_columns:
        m = LINK_COLUMN.match(name)
        if m:
            stems.setdefault(m.group(1), {})[int(m.group(2))] = name
    ids = [c for c in ID_COLUMNS if c in table_columns]
    out = {c: [] for c in ids + ["link"] + sorted(stems)}
    n = len(next(iter(table_columns.values()))) if table_columns else 0
    links = sorted({l for per in stems.values() for l in per})
    for i in range(n):
        for l in links:
            values = {s: table_columns[per[l]][i] if l in per else None for s, per in stems.items()}
            if all(v is None for v in values.values()):
                continue  # the row's platoon has fewer followers
            for c in ids:
                out[c].append(table_columns[c][i])
            out["link"].append(l)
            for s in stems:
                out[s].append(values[s])
    meta = {c: dictionary.get(c, {}) for c in ids}
    meta["link"] = {"unit": "1", "description": "the link: follower l and the vehicle ahead of it "
                                                "(l = 1: the leader)"}
    for s, per in stems.items():
        first = dictionary.get(per[min(per)], {})
        desc = re.sub(r"follower [0-9]+( hit the vehicle ahead of it)? ?(\([^)]*\))?",
                      "follower l\\1", first.get("description", ""))
        meta[s] = {"unit": first.get("unit", ""), "description": desc}
    return out, meta


def _long_proposal(table_columns, dictionary):
    """One row per (row, follower) of is_proposal_mean's ';'-joined means."""
    ids = [c for c in ID_COLUMNS if c in table_columns]
    out = {c: [] for c in ids + ["follower", "proposal_mean"]}
    cells = table_columns.get(PROPOSAL_COLUMN)
    meta = {c: dictionary.get(c, {}) for c in ids}
    meta["follower"] = {"unit": "1", "description": "the follower (1: behind the leader)"}
    meta["proposal_mean"] = {"unit": "m/s^2", "description":
                             "importance sampling: the mean D of the follower's proposal q_l"}
    if cells is None:
        return out, meta
    for i, cell in enumerate(cells):
        if cell is None:
            continue
        items = [cell] if isinstance(cell, (int, float)) else str(cell).split(";")
        for k, item in enumerate(items, 1):
            for c in ids:
                out[c].append(table_columns[c][i])
            out["follower"].append(k)
            out["proposal_mean"].append(float(item))
    return out, meta


def _labelled(dictionary):
    """{column: {"unit", "label", "description"}}: the dictionary with the figures' labels."""
    plain = {c: {"unit": d.get("unit", ""), "description": d.get("description", "")}
             for c, d in dictionary.items()}
    for c, d in plain.items():
        d["label"] = sweep_labels.axis_label(c, plain) if d["unit"] else c
    return plain


def _frames(header, body, dictionary, experiments, target=False, **extra):
    columns = _table_columns(header, body, dictionary, experiments, target)
    if PROPOSAL_COLUMN in columns:  # ';'-joined: kept as text in the wide table
        cells = [r[header.index(PROPOSAL_COLUMN)] for r in body]
        columns[PROPOSAL_COLUMN] = [c if c != "" else None for c in cells]
    links, link_meta = _long_links(columns, dictionary)
    proposal, proposal_meta = _long_proposal(columns, dictionary)
    meta = _labelled(dictionary)
    table = _frame(columns, _attrs(list(columns), meta))
    links_frame = _frame(links, _attrs(list(links), _labelled(link_meta)))
    proposal_frame = _frame(proposal, _attrs(list(proposal), _labelled(proposal_meta)))
    return Frames(table, links_frame, proposal_frame, meta, **extra)


# ----------------------------------------------------------------------------------------------
# Sources: a sweep folder, a run's files

def _read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _dictionary_file(path):
    doc = _read_json(path) or {}
    return {c["name"]: {"unit": c.get("unit", ""), "description": c.get("description", "")}
            for c in doc.get("columns", []) if isinstance(c, dict) and "name" in c}


def _plain_frame(path, dictionary_path=None):
    """A CSV file beside the table (probes.csv, contrasts.csv) as a frame, or None."""
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        header, body = _read_csv(f.read())
    dictionary = _dictionary_file(dictionary_path) if dictionary_path else {}
    columns = {name: _infer_column([r[j] if j < len(r) else "" for r in body])
               for j, name in enumerate(header)}
    meta = _labelled({n: dictionary.get(n, {"unit": "", "description": ""}) for n in header})
    return _frame(columns, _attrs(header, meta))


def load_sweep(folder):
    with open(os.path.join(folder, "table.csv"), newline="") as f:
        header, body = _read_csv(f.read())
    dictionary = _dictionary_file(os.path.join(folder, "table.columns.json"))
    summary = _read_json(os.path.join(folder, "summary.json")) or {}
    by_id = {j.get("id"): j.get("experiment") for j in summary.get("jobs") or [] if isinstance(j, dict)}
    at = header.index("job_id") if "job_id" in header else None
    experiments = [by_id.get(r[at]) if at is not None and at < len(r) else None for r in body]
    target = bool(summary.get("precision") or summary.get("threshold"))
    return _frames(header, body, dictionary, experiments, target, summary=summary,
                   provenance=_read_json(os.path.join(folder, "table.provenance.json")),
                   probes=_plain_frame(os.path.join(folder, "probes.csv"),
                                       os.path.join(folder, "probes.columns.json")),
                   contrasts=_plain_frame(os.path.join(folder, "contrasts.csv")),
                   folder=folder)


def frames_of_run(doc, csv_text):
    """The frames of a `platoon run` result: its JSON document and CSV text."""
    header, body = _read_csv(csv_text)
    runs = doc.get("runs") if isinstance(doc.get("runs"), list) else [doc]
    experiments, labels = [], []
    for k, r in enumerate(runs):
        e = r.get("experiment") or {}
        d0 = e.get("D0") or []
        count = len(d0) if isinstance(d0, list) else 1
        experiments += [e] * count
        labels += [(doc.get("combinations") or [None] * len(runs))[k]] * count
    if len(experiments) != len(body):  # a design search's probes, or an unknown layout
        experiments = [runs[0].get("experiment")] * len(body)
        labels = [None] * len(body)
    target = any(("precision" in r and r["precision"]) or ("threshold" in r and r["threshold"])
                 for r in runs)
    dictionary = {}
    for name in header:
        try:
            unit, description = _engine._platoon.column_doc(name, bool(target))
            dictionary[name] = {"unit": unit, "description": description}
        except Exception:  # a column the dictionary does not know (a search's probes)
            dictionary[name] = {"unit": "", "description": ""}
    if any(labels):
        header = ["combination"] + header
        body = [[labels[i] or ""] + r for i, r in enumerate(body)]
        dictionary["combination"] = {"unit": "", "description":
                                     "the combination of the run's lists this row belongs to"}
    return _frames(header, body, dictionary, experiments, bool(target),
                   provenance=doc.get("provenance"))


def load_stability(folder):
    """A stability sweep's folder: its checks (checks.csv) as the table, its region.csv."""
    table = _plain_frame(os.path.join(folder, "checks.csv"))
    empty = _frame({}, _attrs([], {}))
    return Frames(table, empty, empty, {}, summary=_read_json(os.path.join(folder, "summary.json")),
                  region=_plain_frame(os.path.join(folder, "region.csv")), folder=folder)


def load(path):
    """The tidy frames of a results folder (results/<sweep>/), of a run's result files (PREFIX,
    meaning PREFIX.json and PREFIX.csv, or a folder holding result.json), as the module comment
    says. A stability sweep's folder gives its checks as the table and its region."""
    path = os.fspath(path)
    if os.path.isdir(path) and os.path.exists(os.path.join(path, "table.csv")):
        return load_sweep(path)
    if os.path.isdir(path) and os.path.exists(os.path.join(path, "checks.csv")):
        return load_stability(path)
    prefix = os.path.join(path, "result") if os.path.isdir(path) else path
    if prefix.endswith(".json") or prefix.endswith(".csv"):
        prefix = os.path.splitext(prefix)[0]
    if os.path.exists(prefix + ".json") and os.path.exists(prefix + ".csv"):
        with open(prefix + ".json") as f:
            doc = json.load(f)
        with open(prefix + ".csv", newline="") as f:
            text = f.read()
        frames = frames_of_run(doc, text)
        frames.folder = prefix
        return frames
    raise FileNotFoundError("%s: neither a results folder (table.csv) nor a run's result files "
                            "(PREFIX.json and PREFIX.csv)" % path)
