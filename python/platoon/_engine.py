"""The engine in this process: the extension module, the field registry, command lines.

Everything here is driven by the registry the binary uses (engine/io/field_registry.cpp, read
through the module), so a field added there is a keyword of platoon.run and platoon.sweep, a
column of the tidy frames and an entry of platoon.fields() without a change to this package.
"""

import json
import numbers
import os

from . import _platoon


class InputError(ValueError):
    """Bad input: what `platoon` reports with exit status 2, naming the field."""


_platoon.set_input_error(InputError)

_registry = None
_flags = {}


def registry():
    """{"fields": [...], "spellings": [...], "defaults": {...}} (cached)."""
    global _registry
    if _registry is None:
        _registry = json.loads(_platoon.registry_json())
    return _registry


def command_flags(subcommand):
    """The long flags of a subcommand, without dashes (cached)."""
    if subcommand not in _flags:
        _flags[subcommand] = list(_platoon.command_flags(subcommand))
    return _flags[subcommand]


def fields():
    """Every field of the registry: a dict each (key, flag, column, kind, unit, help, default,
    choices, allowed), in the order of the table's columns."""
    return [dict(f) for f in registry()["fields"]]


def defaults():
    """The default experiment as JSON (what `platoon run --dump-default` prints, without _doc)."""
    return json.loads(json.dumps(registry()["defaults"]))


def nearest(name, candidates):
    """The candidate nearest to name, by the rule the binary's suggestions follow."""
    return _platoon.nearest(name, list(candidates))


def key_of(name):
    """The registry key a keyword names: a key ("comms.mean_loss"), a flag in Python spelling
    ("mean_loss", "pmf_sigma", "radar_period"), or a key with "__" for "." ("pmf__sigma"); None
    when it names no field."""
    by_key = {f["key"]: f for f in registry()["fields"] if f["key"]}
    for s in registry()["spellings"]:
        by_key.setdefault(s["key"], by_key.get(s["canonical"]))
    if name in by_key:
        return name
    dotted = name.replace("__", ".")
    if dotted in by_key:
        return dotted
    flag = name.replace("_", "-")
    for f in registry()["fields"]:
        if f["flag"] and f["flag"] == flag and f["key"]:
            return f["key"]
    for s in registry()["spellings"]:
        if s["flag"] == flag:
            return s["key"]
    return None


def field_of(key):
    for f in registry()["fields"]:
        if f["key"] == key:
            return f
    return None


def unknown_name(name, candidates, what):
    """The InputError for a keyword that names nothing, with the nearest name suggested."""
    near = nearest(name, candidates)
    return InputError("%s: unknown %s %r (did you mean %r?)" % (name, what, name, near))


def python_names():
    """Every keyword spelling of a field: keys and flags in Python spelling."""
    names = []
    for f in registry()["fields"]:
        if f["key"]:
            names.append(f["key"])
        if f["flag"]:
            names.append(f["flag"].replace("-", "_"))
    return names


def flag_text(value):
    """A Python value as one flag value: numbers in JSON number syntax (shortest round trip),
    lists comma-separated, text as is."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))  # shortest round trip: "0.1", "7.0", "1e-05"
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        return flag_text(value.tolist())
    if isinstance(value, (list, tuple, range)):
        return ",".join(flag_text(v) for v in value)
    raise InputError("%r: a flag value must be a number, a string or a list of them" % (value,))


def json_value(value):
    """A Python value as the JSON a sweep file would hold (numpy converted)."""
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, tuple):
        return [json_value(v) for v in value]
    if isinstance(value, list):
        return [json_value(v) for v in value]
    if isinstance(value, dict):
        return {k: json_value(v) for k, v in value.items()}
    return value


def command(args, progress=None):
    """Runs `platoon ARGS` in this process; returns (exit status, standard output)."""
    return _platoon.command([str(a) for a in args], progress)
