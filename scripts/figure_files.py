"""Files the figure and page scripts write into a results folder, written so that the folder cannot
be turned against the user (issue 36), and the record of what a run drew.

Imported by plot_figures.py, plot_contrasts.py, plot_search.py, plot_fig4.py, write_page.py and
draw_sweep.py; it needs no matplotlib.

  - nothing is written through a link: a file is written to a temporary name made by mkstemp
    (unpredictable, created exclusively, O_EXCL, mode 0644 after umask) in the same folder, then
    renamed over the final name; a rename replaces a link planted there instead of following it.
    A `figures/` that is a link (or not a folder) is refused, not followed. The temporary names
    are the engine's (io/atomic_file.h: "<name>.tmp.<host>.<pid>.<random>"), so a writer killed
    midway leaves a file the next run knows as stale (its pid gone) and removes.
  - figures/manifest.json records every file a run drew (name, size, sha256): the next run removes
    the files of the last one it did not draw again (stale figures), and only those whose name is
    in the record and whose content still matches it (the tool's own files, never a user's).
"""

import errno
import hashlib
import io
import json
import os
import socket
import stat
import tempfile
import time

#: The record of what the last run drew, inside figures/.
MANIFEST = "manifest.json"
#: What the record's "tool" says, so that another program's manifest.json is never read as ours.
TOOL = "platoon"

#: The paths written by save_figure / write_bytes in this process since the last take_written().
_written = []


class UnsafeFolder(Exception):
    """A folder the scripts refuse to write into (a link, or not a folder)."""


def figures_dir(sweep_dir, name="figures"):
    """<sweep_dir>/figures, made when missing; a link or a non-folder there is refused."""
    path = os.path.join(sweep_dir, name)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        os.mkdir(path, 0o755)
        st = os.lstat(path)
    if stat.S_ISLNK(st.st_mode):
        raise UnsafeFolder("%s is a symbolic link: nothing is written through it (remove it)" % path)
    if not stat.S_ISDIR(st.st_mode):
        raise UnsafeFolder("%s is not a folder (remove it)" % path)
    return path


#: What marks a temporary name (io/atomic_file.cpp's kTmpMark).
TMP_MARK = ".tmp."
#: A temporary file of another host (whose writer cannot be asked) is stale after this long.
FOREIGN_AGE_S = 24 * 3600


def host_tag():
    """This host's name as temporary names hold it (dots, slashes and spaces as '_')."""
    return "".join("_" if c in "./ " else c for c in socket.gethostname())


def write_bytes(path, data):
    """Writes `data` to `path` atomically and without following a link at `path` (file comment)."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="%s%s%s.%d." % (os.path.basename(path), TMP_MARK,
                                                      host_tag(), os.getpid()), dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    _written.append(os.path.abspath(path))


def write_text(path, text):
    write_bytes(path, text.encode("utf-8"))


def save_figure(fig, path, **savefig_kwargs):
    """fig.savefig(path, ...) through write_bytes: the same bytes, written safely."""
    ext = os.path.splitext(path)[1].lstrip(".")
    buffer = io.BytesIO()
    fig.savefig(buffer, format=ext, **savefig_kwargs)
    write_bytes(path, buffer.getvalue())


def save_formats(fig, base, formats, metadata=None, **savefig_kwargs):
    """save_figure(fig, base + "." + ext) for each format. With bbox_inches="tight", the first
    format's save finds the tight box (a PNG first keeps the bytes it always had) and the others
    reuse it, which saves each of them a layout pass and a draw (a third of an SVG's cost).
    `metadata(ext)`: each format's metadata."""
    box = []
    tight = savefig_kwargs.get("bbox_inches") == "tight"
    for ext in formats:
        kwargs = dict(savefig_kwargs)
        if metadata is not None:
            kwargs["metadata"] = metadata(ext)
        if tight and box:
            kwargs["bbox_inches"] = box[0]
            save_figure(fig, "%s.%s" % (base, ext), **kwargs)
        elif tight:
            with _record_tight_box(box):
                save_figure(fig, "%s.%s" % (base, ext), **kwargs)
        else:
            save_figure(fig, "%s.%s" % (base, ext), **kwargs)


class _record_tight_box:
    """Records the box matplotlib's savefig(bbox_inches="tight") computes (the argument it hands
    to _tight_bbox.adjust_bbox, matplotlib 3.6), so that other formats can reuse it."""

    def __init__(self, into):
        self.into = into

    def __enter__(self):
        try:
            from matplotlib import _tight_bbox
        except ImportError:  # another matplotlib: every format finds its own box
            self.module = None
            return self
        self.module, self.real = _tight_bbox, _tight_bbox.adjust_bbox
        into, real = self.into, self.real

        def adjust_bbox(fig, bbox_inches, *args, **kwargs):
            into.append(bbox_inches)
            return real(fig, bbox_inches, *args, **kwargs)

        _tight_bbox.adjust_bbox = adjust_bbox
        return self

    def __exit__(self, *exc):
        if self.module is not None:
            self.module.adjust_bbox = self.real


def remove_stale_temporaries(folder):
    """Removes the temporary files in `folder` whose writer is gone (this host, its pid not
    running) or that are older than FOREIGN_AGE_S (another host's): what a killed writer left.
    Returns their names."""
    removed = []
    own = host_tag()
    try:
        names = os.listdir(folder)
    except OSError:
        return removed
    for name in names:
        mark = name.rfind(TMP_MARK)
        if mark < 0:
            continue
        parts = name[mark + len(TMP_MARK):].rsplit(".", 2)
        path = os.path.join(folder, name)
        try:
            st = os.lstat(path)
        except OSError:
            continue
        if not stat.S_ISREG(st.st_mode):
            continue
        stale = time.time() - st.st_mtime > FOREIGN_AGE_S
        if len(parts) == 3 and parts[0] == own and parts[1].isdigit():
            try:
                os.kill(int(parts[1]), 0)
                stale = False
            except OSError as e:
                stale = e.errno == errno.ESRCH
        if stale:
            try:
                os.unlink(path)
                removed.append(name)
            except OSError:
                pass
    return removed


def take_written():
    """The files written since the last call (absolute paths), forgetting them."""
    out = list(_written)
    del _written[:]
    return out


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def read_manifest(fig_dir):
    """The last run's record {"files": {name: {"size", "sha256"}}, ...}, or None."""
    path = os.path.join(fig_dir, MANIFEST)
    try:
        if not stat.S_ISREG(os.lstat(path).st_mode):
            return None
        with open(path) as f:
            doc = json.load(f)
    except (OSError, ValueError):
        return None
    if not isinstance(doc, dict) or doc.get("tool") != TOOL or not isinstance(doc.get("files"), dict):
        return None
    return doc


def remove_stale(fig_dir, previous, kept):
    """Removes the files of the `previous` record that are not in `kept` (names), where the file
    is still a regular file with the recorded content; returns the names removed."""
    removed = []
    if not previous:
        return removed
    for name, entry in sorted(previous["files"].items()):
        if name in kept or os.path.basename(name) != name or name == MANIFEST:
            continue
        path = os.path.join(fig_dir, name)
        try:
            st = os.lstat(path)
            if not stat.S_ISREG(st.st_mode) or st.st_size != entry.get("size"):
                continue
            if sha256(path) != entry.get("sha256"):
                continue
            os.unlink(path)
            removed.append(name)
        except OSError:
            continue
    return removed


def write_manifest(fig_dir, names, status, message=""):
    """Records the files of figures/ this run drew (`names`) with what happened: "drawn",
    "no_figures" (--no-figures), "no_matplotlib", "failed" or "none" (nothing to draw)."""
    files = {}
    for name in sorted(set(names)):
        path = os.path.join(fig_dir, name)
        try:
            if stat.S_ISREG(os.lstat(path).st_mode):
                files[name] = {"size": os.path.getsize(path), "sha256": sha256(path)}
        except OSError:
            pass
    doc = {"tool": TOOL, "status": status, "message": message, "files": files}
    write_text(os.path.join(fig_dir, MANIFEST), json.dumps(doc, indent=1, sort_keys=True) + "\n")
    return doc
