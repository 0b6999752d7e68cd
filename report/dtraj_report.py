#!/usr/bin/python3
"""dtraj report OUTDIR: the plots and the HTML page of a run's output folder.

Run by `dtraj report OUTDIR` (app/cmd_report.cpp) as
    /usr/bin/python3 report/dtraj_report.py OUTDIR
It reads the tables `dtraj run` wrote (summary.csv, events.csv, trajectories/,
statistics/, paraview/scene.vtp) and writes into OUTDIR/report/:

    impact_<surface>.png     impact density on the ground and on each surface hit,
                             over the scene outline projected on the same plane
    envelope.png             cross-range percentile bands against downrange, per release
    probabilities.png        hit and zone probabilities of all samples, 95 % Wilson intervals
    probabilities_groups.png the same per debris class and per release
    trajectories.png         the recorded histories in three views (top, side, front)
    end_reasons.png          how the samples ended
    precision.png            a precision-driven run: each target's interval at the stop against its goal
    report.html              one self-contained page with all of them embedded,
                             with the run's provenance (manifest.json) first

Any input may be missing (no surfaces, statistics disabled, no histories, an
interrupted run): that plot is left out and the page says why. Every file is
written under a temporary name in the same folder and renamed into place.

Only the standard library, numpy and matplotlib (Debian's python3-matplotlib).
"""

import base64
import csv
import datetime
import html
import io
import json
import math
import os
import re
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

DPI = 110
MAX_TRAJECTORIES = 60        # histories drawn (the first ones by sample number)
MAX_POINTS_PER_TRACK = 4000  # rows of one history drawn (evenly thinned beyond)
MAX_IMPACT_DOTS = 3000       # impact points drawn on one map (every k-th beyond: samples are independent)
MAX_FILES_LISTED = 300
CREASE_DEG = 25.0            # scene edges between faces bent less than this are not drawn
MAX_FILES_PER_FOLDER = 12    # a folder with more is one line of the list
MIN_MAP_SPAN_M = 2.0         # smallest extent of an impact map's view

STYLE = {
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "figure.titlesize": 12,
    "legend.fontsize": 8,
    "legend.frameon": False,
    "axes.grid": True,
    "grid.alpha": 0.25,
    "grid.linewidth": 0.6,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.axisbelow": True,
    "image.cmap": "viridis",
}

OUTLINE_COLOR = "0.55"
OUTLINE_OWN_COLOR = "0.25"
ERROR_ENDS = {"non_finite", "max_steps", "out_of_table", "exited_domain", "out_of_range", "max_contacts"}


class NotARun(Exception):
    pass


# --------------------------------------------------------------------------- reading


# column suffixes of a US-units case and their SI ones, with the factor to SI
US_TO_SI = (("_ftps", "_mps", 0.3048), ("_ft", "_m", 0.3048), ("_slug", "_kg", 14.59390293720636))


def si_text(v, factor):
    try:
        return repr(float(v) * factor)
    except ValueError:
        return v


class Table:
    """A CSV table read as columns: text as str, numbers as float (nan where empty)."""

    def __init__(self, path):
        with open(path, newline="", encoding="utf-8", errors="replace") as f:
            rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
        if not rows:
            raise ValueError("empty file")
        self.path = path
        self.header = [h.strip() for h in rows[0]]
        body = [r for r in rows[1:] if len(r) == len(self.header)]
        self.skipped = len(rows) - 1 - len(body)  # a cut-off last line, say
        self.rows = body
        self.cols = {}
        for j, name in enumerate(self.header):
            self.cols[name] = [r[j] for r in body]
        # a US-units case's summary and histories (x_ft, vx_ftps): their SI columns too, so that
        # every plot reads metres (the events, zones and statistics are SI already)
        for name in self.header:
            for us, si, factor in US_TO_SI:
                if name.endswith(us) and name[:-len(us)] + si not in self.cols:
                    self.cols[name[:-len(us)] + si] = [si_text(v, factor) for v in self.cols[name]]

    def __len__(self):
        return len(self.rows)

    def has(self, *names):
        return all(n in self.cols for n in names)

    def text(self, name):
        return self.cols[name]

    def num(self, name):
        out = np.empty(len(self.rows))
        for i, s in enumerate(self.cols[name]):
            try:
                out[i] = float(s)
            except ValueError:
                out[i] = math.nan
        return out

    def records(self):
        return [dict(zip(self.header, r)) for r in self.rows]


def read_table(path, need=(), notes=None, what=None):
    """The table at PATH, or None (with a note) when it is missing or unreadable."""
    rel = what or path
    if not os.path.isfile(path):
        if notes is not None:
            notes.append("%s: not present" % rel)
        return None
    try:
        t = Table(path)
    except (OSError, ValueError, csv.Error) as e:
        if notes is not None:
            notes.append("%s: unreadable (%s)" % (rel, e))
        return None
    missing = [n for n in need if n not in t.cols]
    if missing:
        if notes is not None:
            notes.append("%s: lacks the column(s) %s" % (rel, ", ".join(missing)))
        return None
    return t


MANIFEST_FORMAT = "dtraj-run 1"


def read_manifest(path):
    """(the manifest as a dict, None) or (None, why there is none)."""
    if not os.path.isfile(path):
        return None, ("This folder has no manifest.json: it was written by a dtraj without run manifests (or the run "
                      "ended before writing it), so its build, inputs' hashes and stopping rule are not recorded.")
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            m = json.load(f)
    except (OSError, ValueError) as e:
        return None, "manifest.json is unreadable (%s): no provenance to show." % e
    if not isinstance(m, dict) or m.get("format") != MANIFEST_FORMAT:
        got = m.get("format") if isinstance(m, dict) else None
        return None, ("manifest.json is not a run manifest (format %r, expected %r; a shard's or checkpoint's "
                      "manifest?): no provenance to show." % (got, MANIFEST_FORMAT))
    return m, None


def fnum(s, default=math.nan):
    try:
        return float(s)
    except (TypeError, ValueError):
        return default


class Scene:
    """The facility triangles of paraview/scene.vtp, and their outline edges."""

    def __init__(self, path):
        root = ET.parse(path).getroot()
        piece = root.find("./PolyData/Piece")
        if piece is None:
            raise ValueError("no PolyData Piece")
        pts = piece.find("./Points/DataArray")
        if pts is None:
            raise ValueError("no Points")
        self.points = np.array(pts.text.split(), dtype=float).reshape(-1, 3)
        conn = offs = None
        for a in piece.findall("./Polys/DataArray"):
            if a.get("Name") == "connectivity":
                conn = np.array(a.text.split(), dtype=np.int64)
            elif a.get("Name") == "offsets":
                offs = np.array(a.text.split(), dtype=np.int64)
        if conn is None or offs is None:
            raise ValueError("no Polys")
        starts = np.concatenate([[0], offs[:-1]])
        if np.all(offs - starts == 3):
            self.tris = conn.reshape(-1, 3)
        else:  # fan-split any polygon
            tris = []
            for s, e in zip(starts, offs):
                for k in range(s + 1, e - 1):
                    tris.append((conn[s], conn[k], conn[k + 1]))
            self.tris = np.array(tris, dtype=np.int64).reshape(-1, 3)
        self.surface = np.zeros(len(self.tris), dtype=int)
        for a in piece.findall("./CellData/DataArray"):
            if a.get("Name") == "surface":
                s = np.array(a.text.split(), dtype=float).astype(int)
                if len(s) == len(self.tris):
                    self.surface = s
        self._edges = self._feature_edges()

    def _feature_edges(self):
        """Edges that outline the scene: boundary edges and creases (a quad's
        diagonal between two coplanar triangles, or the seams of a faceted
        cylinder, are left out; the triangles' winding does not matter). (E, 2) point
        indices and the surface index of each edge."""
        p, t = self.points, self.tris
        if len(t) == 0:
            return np.zeros((0, 2), dtype=np.int64), np.zeros(0, dtype=int)
        n = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
        ln = np.linalg.norm(n, axis=1)
        n = n / np.where(ln > 0, ln, 1.0)[:, None]
        e = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
        owner = np.concatenate([np.arange(len(t))] * 3)
        key = np.sort(e, axis=1)
        order = np.lexsort((key[:, 1], key[:, 0]))
        key, owner = key[order], owner[order]
        same = np.all(key[1:] == key[:-1], axis=1)
        keep = np.ones(len(key), dtype=bool)
        # a pair of triangles sharing an edge: keep one copy, and only for a crease
        # between them or between two surfaces
        idx = np.nonzero(same)[0]
        a, b = owner[idx], owner[idx + 1]
        # smooth: under CREASE_DEG between the faces (a cylinder's facets), same surface
        flat = (np.abs(np.einsum("ij,ij->i", n[a], n[b])) > math.cos(math.radians(CREASE_DEG))) & \
            (self.surface[a] == self.surface[b])
        keep[idx + 1] = False
        keep[idx[flat]] = False
        return key[keep], self.surface[owner[keep]]

    def segments(self, u, v, only=None):
        """Outline edges projected on the plane of axes u and v: (E, 2, 2)."""
        e, s = self._edges
        if only is not None:
            e = e[s == only]
        q = np.stack([self.points @ np.asarray(u, float), self.points @ np.asarray(v, float)], axis=1)
        return q[e]

    def surface_indices(self):
        return sorted(set(self.surface.tolist()))


def draw_outline(ax, scene, u, v, own=None, label=True):
    if scene is None:
        return
    if own is None:
        ax.add_collection(LineCollection(scene.segments(u, v), colors=OUTLINE_COLOR, linewidths=0.6, zorder=2,
                                         label="scene outline" if label else None))
        return
    for s in scene.surface_indices():
        mine = s == own
        ax.add_collection(LineCollection(scene.segments(u, v, only=s), colors=OUTLINE_OWN_COLOR if mine else OUTLINE_COLOR,
                                         linewidths=0.8 if mine else 0.5, alpha=1.0 if mine else 0.7, zorder=2))


# --------------------------------------------------------------------------- output


def write_atomic(path, data):
    """DATA into a temporary file of its own beside PATH, then renamed onto it
    (as io/atomic_file.hpp does), with the permissions of a new file."""
    folder, name = os.path.split(path)
    fd, tmp = tempfile.mkstemp(dir=folder or ".", prefix="." + name + ".", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.remove(tmp)
        except OSError:
            pass
        raise


class Report:
    def __init__(self, out_dir):
        self.out = out_dir
        self.dir = os.path.join(out_dir, "report")
        self.plots = []   # (section, file name, caption, png bytes)
        self.notes = {}   # section -> [text]

    def note(self, section, text):
        self.notes.setdefault(section, []).append(text)

    def save(self, fig, section, name, caption):
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=DPI, bbox_inches="tight", pad_inches=0.15,
                    metadata={"Software": "dtraj report (matplotlib %s)" % matplotlib.__version__})
        plt.close(fig)
        data = buf.getvalue()
        write_atomic(os.path.join(self.dir, name), data)
        self.plots.append((section, name, caption, data))


def in_out(*parts):
    return os.path.join(*parts)


def thin(n, limit):
    """Indices of at most LIMIT of N items, evenly spread, first and last kept."""
    if n <= limit:
        return np.arange(n)
    return np.unique(np.linspace(0, n - 1, limit).round().astype(int))


def plural(n, word, words=None):
    return "%d %s" % (n, word if n == 1 else (words or word + "s"))


def fmt_p(p):
    if not np.isfinite(p):
        return "–"
    if p == 0:
        return "0"
    if p >= 0.001:
        return "%.4f" % p
    return "%.3g" % p


# --------------------------------------------------------------------------- context


class Run:
    """What the run's folder holds, read once."""

    def __init__(self, out_dir):
        self.out = out_dir
        self.read_notes = []
        self.summary = read_table(in_out(out_dir, "summary.csv"), need=("id", "end_reason"))
        if self.summary is None:
            raise NotARun("no readable summary.csv with the columns id and end_reason (not a `dtraj run` output folder)")
        self.events = read_table(in_out(out_dir, "events.csv"), need=("sample", "surface", "x_m", "y_m", "z_m"))
        st = in_out(out_dir, "statistics")
        self.prob = read_table(in_out(st, "probabilities.csv"),
                               need=("group", "group_name", "event", "name", "count", "samples", "p", "lo95", "hi95"))
        self.envelope = read_table(in_out(st, "envelope.csv"),
                                   need=("release", "downrange_m", "reference_m", "reached", "q0.5_m", "q5_m", "q25_m",
                                         "q50_m", "q75_m", "q95_m", "q99.5_m"))
        self.planes = read_table(in_out(st, "impact_planes.csv"),
                                 need=("surface", "ux", "uy", "uz", "vx", "vy", "vz", "u0_m", "v0_m", "bin_m", "nu", "nv",
                                       "impacts", "samples"))
        self.scene = None
        self.scene_note = None
        vtp = in_out(out_dir, "paraview", "scene.vtp")
        if os.path.isfile(vtp):
            try:
                self.scene = Scene(vtp)
            except (ET.ParseError, ValueError, OSError) as e:
                self.scene_note = "paraview/scene.vtp is unreadable (%s): no scene outline" % e
        else:
            self.scene_note = "no paraview/scene.vtp (no [[surfaces]], or ParaView output off): no scene outline"
        # surface names in case order: the "hit" rows of group all, ground first
        self.surface_names = []
        if self.prob is not None:
            for r in self.prob.records():
                if r["group"] == "all" and r["event"] == "hit" and r["name"] != "ground":
                    self.surface_names.append(r["name"])
        self.samples = len(self.summary)
        self.samples_total = self.samples
        if self.prob is not None and len(self.prob):
            n = fnum(self.prob.text("samples")[0])
            if np.isfinite(n):
                self.samples_total = max(self.samples, int(n))  # records the statistics counted
        self.case = os.path.basename(os.path.normpath(os.path.abspath(out_dir)))
        # the paired 3-DOF shadow ([statistics] shadow_3dof): None without it
        self.shadow = read_table(in_out(st, "shadow.csv"),
                                 need=("event", "name", "samples", "k_6dof", "p_6dof", "k_3dof", "p_3dof", "only_6dof",
                                       "only_3dof", "difference", "lo95", "hi95", "mcnemar_p"))
        self.shadow_samples = read_table(in_out(st, "shadow_samples.csv"), need=("sample", "event", "name", "only_in"))
        # what the results rest on (run/provenance.hpp): None in a folder written before manifests
        self.manifest, self.manifest_note = read_manifest(in_out(out_dir, "manifest.json"))
        # a precision-driven run's targets (run/precision.hpp, TargetTable)
        self.targets = read_table(in_out(st, "targets.csv"),
                                  need=("event", "name", "goal", "goal_value", "count", "samples", "p", "lo", "hi",
                                        "confidence_per_look", "confidence", "met"))
        # the run id every statistics table carries in its last column
        self.table_run_ids = {}
        for name, t in (("probabilities.csv", self.prob), ("targets.csv", self.targets)):
            if t is not None and t.has("run_id") and len(t):
                self.table_run_ids[name] = t.text("run_id")[0]

    def surface_index(self, name):
        try:
            return self.surface_names.index(name)
        except ValueError:
            return None


# --------------------------------------------------------------------------- 1. impact maps


def axis_label(axis, role):
    names = {(1, 0, 0): "x", (0, 1, 0): "y", (0, 0, 1): "z", (-1, 0, 0): "−x", (0, -1, 0): "−y", (0, 0, -1): "−z"}
    key = tuple(int(round(c)) if abs(c - round(c)) < 1e-6 else None for c in axis)
    if key in names:
        return "%s: %s (m)" % (role, names[key])
    return "%s along (%s) (m)" % (role, ", ".join("%.2f" % (c + 0.0) if abs(c) >= 0.005 else "0" for c in axis))


def impact_points(run, surface):
    """The impact points of SURFACE (world frame, (N, 3)): the contacts of the
    events table, or the ground ends of the summary."""
    if surface == "ground":
        s = run.summary
        if not s.has("x_m", "y_m", "z_m"):
            return np.zeros((0, 3))
        m = np.array([r == "ground" for r in s.text("end_reason")], dtype=bool)
        return np.stack([s.num("x_m"), s.num("y_m"), s.num("z_m")], axis=1)[m]
    e = run.events
    if e is None:
        return np.zeros((0, 3))
    m = np.array([r == surface for r in e.text("surface")], dtype=bool)
    return np.stack([e.num("x_m"), e.num("y_m"), e.num("z_m")], axis=1)[m]


def unrolled_points(run, surface, radius):
    """The contacts of moving SURFACE in its own frame, unrolled: (radius * azimuth, station), (N, 2)."""
    e = run.events
    if e is None or not e.has("x_S_m", "y_S_m", "z_S_m"):
        return np.zeros((0, 2))
    m = np.array([r == surface for r in e.text("surface")], dtype=bool)
    az = np.mod(np.arctan2(e.num("y_S_m"), e.num("x_S_m")), 2 * np.pi)
    return np.stack([radius * az, e.num("z_S_m")], axis=1)[m]


def draw_zones(ax, run, surface, u, v):
    """The zones of `surface` as dashed rectangles: their boxes' extent on the map's plane."""
    zones = read_table(in_out(run.out, "statistics", "zones.csv"),
                       need=("name", "surface", "min_x_m", "min_y_m", "min_z_m", "max_x_m", "max_y_m", "max_z_m"))
    if zones is None:
        return
    for z in zones.records():
        if z["surface"] != surface:
            continue
        lo = np.array([fnum(z["min_x_m"]), fnum(z["min_y_m"]), fnum(z["min_z_m"])])
        hi = np.array([fnum(z["max_x_m"]), fnum(z["max_y_m"]), fnum(z["max_z_m"])])
        if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
            continue
        corners = np.array([[x, y, w] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for w in (lo[2], hi[2])])
        cu, cv = corners @ u, corners @ v
        ax.add_patch(plt.Rectangle((cu.min(), cv.min()), cu.max() - cu.min(), cv.max() - cv.min(), fill=False,
                                   ls="--", lw=1.2, ec="tab:red", zorder=4))
        ax.annotate("zone " + z["name"], (cu.min(), cv.max()), xytext=(2, 2), textcoords="offset points",
                    fontsize=8, color="tab:red", zorder=5)


def plot_impacts(run, rep):
    sec = "Impact maps"
    if run.planes is None:
        rep.note(sec, "No impact maps: statistics/impact_planes.csv is missing or unreadable (statistics off?).")
        return
    if run.scene_note:
        rep.note(sec, run.scene_note + ".")
    ground_axes = None
    for r in run.planes.records():
        if r["surface"] == "ground":
            ground_axes = (np.array([fnum(r["ux"]), fnum(r["uy"]), fnum(r["uz"])]),
                           np.array([fnum(r["vx"]), fnum(r["vy"]), fnum(r["vz"])]))
    for r in run.planes.records():
        name = r["surface"]
        impacts, nu, nv = int(fnum(r["impacts"], 0)), int(fnum(r["nu"], 0)), int(fnum(r["nv"], 0))
        samples = int(fnum(r["samples"], run.samples_total))
        if impacts <= 0 or nu <= 0 or nv <= 0:
            rep.note(sec, "No impacts on %s: no map." % ("the ground" if name == "ground" else "surface “%s”" % name))
            continue
        u = np.array([fnum(r["ux"]), fnum(r["uy"]), fnum(r["uz"])])
        v = np.array([fnum(r["vx"]), fnum(r["vy"]), fnum(r["vz"])])
        u0, v0, b = fnum(r["u0_m"]), fnum(r["v0_m"]), fnum(r["bin_m"])
        safe = re.sub(r"[^A-Za-z0-9_-]", "_", name)
        bins = read_table(in_out(run.out, "statistics", "impacts_%s.csv" % safe), need=("iu", "iv", "density_per_m2"))
        if bins is None:
            rep.note(sec, "No map of %s: statistics/impacts_%s.csv is missing or unreadable." % (name, safe))
            continue
        dens = np.full((nv, nu), np.nan)
        iu, iv, dd = bins.num("iu"), bins.num("iv"), bins.num("density_per_m2")
        ok = np.isfinite(iu) & np.isfinite(iv) & (iu >= 0) & (iu < nu) & (iv >= 0) & (iv < nv)
        dens[iv[ok].astype(int), iu[ok].astype(int)] = dd[ok]
        dens = np.ma.masked_where(~(dens > 0), dens)

        unrolled = r.get("frame", "W") == "unrolled"
        if unrolled:  # a moving surface in its own frame: arc length r * azimuth against station
            radius = fnum(r.get("radius_m", "nan"), 1.0)
            pts = unrolled_points(run, name, radius)
            pts = pts[np.all(np.isfinite(pts), axis=1)]
            pu, pv = pts[:, 0], pts[:, 1]
        else:
            pts = impact_points(run, name)
            pts = pts[np.all(np.isfinite(pts), axis=1)]
            pu, pv = pts @ u, pts @ v

        fig, ax = plt.subplots(figsize=(7.6, 6.0))
        ue, ve = u0 + b * np.arange(nu + 1), v0 + b * np.arange(nv + 1)
        if dens.count() > 0:
            lo, hi = float(dens.min()), float(dens.max())
            norm = LogNorm(vmin=lo, vmax=hi) if hi > lo else LogNorm(vmin=lo / 3.0, vmax=lo * 3.0)
            mesh = ax.pcolormesh(ue, ve, dens, norm=norm, shading="flat", alpha=0.9, zorder=1)
            cb = fig.colorbar(mesh, ax=ax, shrink=0.85, pad=0.02)
            cb.set_label("impacts per m² per body")
        if not unrolled:
            draw_outline(ax, run.scene, u, v, own=None if name == "ground" else run.surface_index(name))
            draw_zones(ax, run, name, u, v)
        if len(pts):
            k = thin(len(pts), MAX_IMPACT_DOTS)
            many = len(pts) > 300
            ax.scatter(pu[k], pv[k], s=2.5 if many else 8, c="k", alpha=0.35 if many else 0.6, linewidths=0, zorder=3,
                       label="impact points" + (" (%d of %d)" % (len(k), len(pts)) if len(k) < len(pts) else ""))
        # view: the grid and the points, with a margin
        lo_u, hi_u = min(ue[0], pu.min() if len(pu) else ue[0]), max(ue[-1], pu.max() if len(pu) else ue[-1])
        lo_v, hi_v = min(ve[0], pv.min() if len(pv) else ve[0]), max(ve[-1], pv.max() if len(pv) else ve[-1])
        # at least MIN_MAP_SPAN_M across: one lone impact gets a tiny bin
        w = max(hi_u - lo_u, hi_v - lo_v, b)
        m = 0.08 * w
        cu, cv = 0.5 * (lo_u + hi_u), 0.5 * (lo_v + hi_v)
        half_u = max(0.5 * (hi_u - lo_u) + m, 0.5 * MIN_MAP_SPAN_M)
        half_v = max(0.5 * (hi_v - lo_v) + m, 0.5 * MIN_MAP_SPAN_M)
        ax.set_xlim(cu - half_u, cu + half_u)
        ax.set_ylim(cv - half_v, cv + half_v)
        ax.ticklabel_format(useOffset=False)
        ax.set_aspect("equal", adjustable="datalim")
        plan = ground_axes is not None and np.allclose(u, ground_axes[0]) and np.allclose(v, ground_axes[1])
        if unrolled:
            ax.set_xlabel("arc length r × azimuth about its frame's z axis, r = %.3g m (m)" % radius)
            ax.set_ylabel("station z_S in its own frame (m)")
        elif plan:
            ax.set_xlabel(axis_label(u, "downrange"))
            ax.set_ylabel(axis_label(v, "cross-range"))
        else:
            ax.set_xlabel(axis_label(u, "u"))
            ax.set_ylabel(axis_label(v, "v"))
        ax.grid(False)
        where = "the ground" if name == "ground" else "surface “%s”" % name
        ax.set_title("Impacts on %s: %s of %s, %.3g m bins" % (where, plural(impacts, "contact"), plural(samples, "sample"), b))
        if len(pts):
            ax.legend(loc="lower right", markerscale=3)
        if b * max(nu, nv) < 0.25 * MIN_MAP_SPAN_M:
            rep.note(sec, "The impacts on %s cover under %.3g m: the grid of %.3g m bins is a speck on its map." %
                     (where, b * max(nu, nv), b))
        rep.save(fig, sec, "impact_%s.png" % safe,
                 "Impact density on %s (%s), %s over %s samples%s." %
                 (where, "unrolled in its own frame" if unrolled else "plan" if plan else "wall plane",
                  plural(impacts, "contact"), samples, "" if unrolled else "; scene outline in grey"))


# --------------------------------------------------------------------------- 2. envelopes


def plot_envelopes(run, rep):
    sec = "Cross-range envelopes"
    env = run.envelope
    if env is None:
        rep.note(sec, "No envelopes: statistics/envelope.csv is missing or unreadable (statistics or envelopes off?).")
        return
    if len(env) == 0:
        rep.note(sec, "No envelopes: statistics/envelope.csv is empty (envelopes off, or no stations).")
        return
    rel = env.text("release")
    order = []
    for r in rel:
        if r not in order:
            order.append(r)
    if "all" in order:
        order.remove("all")
        order.append("all")
    cols = {k: env.num(k) for k in ("downrange_m", "reference_m", "reached", "q0.5_m", "q5_m", "q25_m", "q50_m",
                                     "q75_m", "q95_m", "q99.5_m")}
    rel = np.array(rel, dtype=object)
    n = len(order)
    ncol = min(n, 3)
    nrow = (n + ncol - 1) // ncol
    fig = plt.figure(figsize=(4.4 * ncol + 0.6, 4.8 * nrow))
    outer = fig.add_gridspec(nrow, ncol, hspace=0.32, wspace=0.3, top=1 - 0.5 / (4.8 * nrow))
    color = "C0"
    drawn = 0
    for i, name in enumerate(order):
        rr, cc = divmod(i, ncol)
        inner = outer[rr, cc].subgridspec(2, 1, height_ratios=[3, 1], hspace=0.1)
        ax = fig.add_subplot(inner[0])
        ax2 = fig.add_subplot(inner[1], sharex=ax)
        m = rel == name
        d = cols["downrange_m"][m]
        reached = cols["reached"][m]
        q = {k: cols[k][m] for k in cols}
        ok = (reached > 0) & np.isfinite(q["q50_m"])
        if not ok.any():
            ax.text(0.5, 0.5, "no sample reached a downrange station", transform=ax.transAxes, ha="center",
                    va="center", color="0.4")
            ax.set_title("all releases pooled" if name == "all" else "release " + name)
            ax.set_xticks([])
            ax.set_yticks([])
            ax2.set_visible(False)
            continue
        last = np.nonzero(ok)[0].max()
        sl = slice(0, last + 1)
        dd = d[sl]
        for lo, hi, a, lab in (("q0.5_m", "q99.5_m", 0.18, "99 %"), ("q5_m", "q95_m", 0.30, "90 %"),
                               ("q25_m", "q75_m", 0.45, "50 %")):
            ax.fill_between(dd, q[lo][sl], q[hi][sl], color=color, alpha=a, linewidth=0, label=lab + " band")
        ax.plot(dd, q["q50_m"][sl], color="C3", lw=1.4, label="median")
        ax.axhline(0, color="0.3", lw=0.7, ls=":")
        nmax = int(np.nanmax(reached)) if np.isfinite(reached).any() else 0
        ax.set_title("%s (%s)" % ("all releases pooled" if name == "all" else "release " + name,
                                  plural(nmax, "sample")))
        if cc == 0:
            ax.set_ylabel("cross-range deviation (m)")
        plt.setp(ax.get_xticklabels(), visible=False)
        if i == 0:
            ax.legend(loc="upper left", ncol=2)
        # the reference's own cross-range, and how many samples reached each station
        ref = q["reference_m"][sl]
        if np.isfinite(ref).any():
            ax2.plot(dd, ref, color="k", ls="--", lw=1.1, label="reference")
            if cc == 0:
                ax2.legend(loc="upper left", fontsize=7)
        else:
            for other in order:
                if other == "all":
                    continue
                mo = rel == other
                ro = cols["reference_m"][mo]
                lim = min(len(ro), last + 1)
                ax2.plot(cols["downrange_m"][mo][:lim], ro[:lim], ls="--", lw=0.9, label=other)
            if 1 < len(order) <= 7:
                ax2.legend(loc="upper left", fontsize=7, ncol=2, title="references", title_fontsize=7)
        if cc == 0:
            ax2.set_ylabel("reference\ncross-range (m)")
        ax2.set_xlabel("downrange (m)")
        tw = ax2.twinx()
        tw.step(dd, reached[sl], where="mid", color="C2", lw=0.8, alpha=0.8)
        tw.set_ylim(0, max(nmax, 1) * 1.1)
        tw.grid(False)
        tw.spines["right"].set_visible(True)
        tw.tick_params(axis="y", colors="C2", labelsize=7)
        if cc == ncol - 1 or i == n - 1:
            tw.set_ylabel("samples\nreaching", color="C2", fontsize=7)
        drawn += 1
    fig.suptitle("Cross-range deviation from the nominal 3-DOF reference against downrange:%s50/90/99 %% bands, "
                 "%s" % (" " if ncol > 1 else "\n", plural(run.samples_total, "sample")), y=0.995 if ncol > 1 else 1.02)
    if drawn == 0:
        plt.close(fig)
        rep.note(sec, "No envelopes: no sample reached any downrange station.")
        return
    rep.save(fig, sec, "envelope.png",
             "Percentile bands (q25–q75, q5–q95, q0.5–q99.5) of the cross-range deviation about each release's "
             "nominal 3-DOF reference, the median in red; lower panels: the reference's own cross-range (dashed) "
             "and the samples reaching each station (green).")


# --------------------------------------------------------------------------- 3. probabilities


def prob_rows(run, group, events=("hit", "zone")):
    out = []
    for r in run.prob.records():
        if r["group"] == group and r["event"] in events:
            out.append(r)
    return out


def use_log(values):
    v = np.asarray([x for x in values if np.isfinite(x) and x > 0])
    return len(v) > 0 and v.max() / v.min() >= 100


def log_floor(values):
    """Left end of a log probability axis: below the smallest positive value."""
    v = np.asarray([x for x in values if np.isfinite(x) and x > 0])
    return v.min() / 3 if len(v) else 1e-6


def hbars(ax, y, p, lo, hi, color, height, labels, floor=None, label=None):
    """Horizontal bars of P with asymmetric error bars [LO, HI]; on a log axis
    (FLOOR given) bars start at FLOOR and zeros sit on it."""
    p, lo, hi = np.asarray(p, float), np.asarray(lo, float), np.asarray(hi, float)
    log = floor is not None
    if log:
        base = floor
        pp = np.where(p > 0, p, floor)
        ll = np.where(lo > 0, lo, floor)
    else:
        base = 0
        pp, ll = p, lo
    ax.barh(y, pp - base, left=base, height=height, color=color, alpha=0.85, label=label, zorder=2)
    err = np.vstack([np.maximum(pp - ll, 0), np.maximum(hi - pp, 0)])
    ax.errorbar(pp, y, xerr=err, fmt="none", ecolor="k", elinewidth=0.9, capsize=2.5, zorder=3)
    for yy, h, t in zip(y, hi, labels):
        ax.annotate(t, (h, yy), xytext=(4, 0), textcoords="offset points", va="center", fontsize=7, color="0.2")
    return base


def plot_probabilities(run, rep):
    sec = "Probabilities"
    if run.prob is None:
        rep.note(sec, "No probability charts: statistics/probabilities.csv is missing or unreadable (statistics off?).")
        return
    rows = prob_rows(run, "all")
    if not rows:
        rep.note(sec, "No hit or zone probabilities in statistics/probabilities.csv.")
    else:
        p = [fnum(r["p"]) for r in rows]
        lo = [fnum(r["lo95"]) for r in rows]
        hi = [fnum(r["hi95"]) for r in rows]
        names = ["%s: %s" % ("hit" if r["event"] == "hit" else "zone", r["name"]) for r in rows]
        kn = ["%d/%d" % (int(fnum(r["count"], 0)), int(fnum(r["samples"], 0))) for r in rows]
        log = use_log(p + hi)
        floor = log_floor(p + lo + hi) if log else None
        colors = ["C0" if r["event"] == "hit" else "C1" for r in rows]
        fig, ax = plt.subplots(figsize=(7.6, 1.2 + 0.38 * len(rows)))
        y = np.arange(len(rows))[::-1]
        hbars(ax, y, p, lo, hi, colors, 0.65, kn, floor)
        ax.set_yticks(y)
        ax.set_yticklabels(names)
        finish_prob_axis(ax, floor, hi)
        ax.grid(axis="y", visible=False)
        n = int(fnum(rows[0]["samples"], 0))
        ax.set_title("Hit and zone probabilities, all %s, with 95 %% Wilson intervals" % plural(n, "sample"))
        rep.save(fig, sec, "probabilities.png",
                 "Probability that a sample hits each surface (or the ground) and each zone, with its 95 % Wilson "
                 "score interval; k/n at the right of each bar.")

    groups = [(g, "per debris class" if g == "debris" else "per release") for g in ("debris", "release")]
    panels = []
    for g, title in groups:
        rs = prob_rows(run, g)
        members = []
        for r in rs:
            if r["group_name"] not in members:
                members.append(r["group_name"])
        if len(members) >= 1 and rs:
            panels.append((g, title, rs, members))
    if not panels:
        rep.note(sec, "No per-class or per-release probabilities in statistics/probabilities.csv.")
        return
    ncat = max(len({(r["event"], r["name"]) for r in rs}) for _, _, rs, _ in panels)
    nmem = max(len(m) for _, _, _, m in panels)
    fig, axes = plt.subplots(1, len(panels), figsize=(6.4 * len(panels), 1.4 + ncat * (0.22 * nmem + 0.3)),
                             squeeze=False)
    for ax, (g, title, rs, members) in zip(axes[0], panels):
        cats = []
        for r in rs:
            c = (r["event"], r["name"])
            if c not in cats:
                cats.append(c)
        by = {(r["event"], r["name"], r["group_name"]): r for r in rs}
        allv = [fnum(r["p"]) for r in rs] + [fnum(r["hi95"]) for r in rs]
        log = use_log(allv)
        floor = log_floor(allv + [fnum(r["lo95"]) for r in rs]) if log else None
        h = 0.8 / len(members)
        his = []
        for j, mname in enumerate(members):
            y, p, lo, hi, kn = [], [], [], [], []
            for i, c in enumerate(cats):
                r = by.get((c[0], c[1], mname))
                if r is None:
                    continue
                y.append(len(cats) - 1 - i + 0.4 - (j + 0.5) * h)
                p.append(fnum(r["p"]))
                lo.append(fnum(r["lo95"]))
                hi.append(fnum(r["hi95"]))
                kn.append("%d/%d" % (int(fnum(r["count"], 0)), int(fnum(r["samples"], 0))))
            his += hi
            hbars(ax, np.array(y), p, lo, hi, "C%d" % (j % 10), h * 0.9, kn, floor, label=mname)
        ax.set_yticks(np.arange(len(cats))[::-1])
        ax.set_yticklabels(["%s: %s" % c for c in cats])
        finish_prob_axis(ax, floor, his)
        ax.grid(axis="y", visible=False)
        ax.set_title("Hit and zone probabilities %s" % title)
        ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), title="debris class" if g == "debris" else "release",
                  fontsize=7, title_fontsize=8)
    fig.suptitle("Probabilities by group, 95 %% Wilson intervals (%s)" % plural(run.samples_total, "sample"))
    fig.tight_layout()
    rep.save(fig, sec, "probabilities_groups.png",
             "The same probabilities for each debris class and each release, with k/n of the group.")


def plot_release_times(run, rep):
    """Hit probability against release time (the lift-off question: when is shedding riskiest)."""
    sec = LIFTOFF
    rows = prob_rows(run, "release_time", events=("hit",)) if run.prob is not None else []
    rows = [r for r in rows if r["name"] != "ground"]
    if not rows:
        rep.note(sec, "No release-time probabilities (the releases share one time, or statistics are off).")
        return
    names = []
    for r in rows:
        if r["name"] not in names:
            names.append(r["name"])
    fig, ax = plt.subplots(figsize=(7.6, 4.2))
    for j, name in enumerate(names):
        rs = [r for r in rows if r["name"] == name]
        lo_t = np.array([fnum(r["group_name"].split(":")[0]) for r in rs])
        hi_t = np.array([fnum(r["group_name"].split(":")[1]) for r in rs])
        mid = 0.5 * (lo_t + hi_t)
        p = np.array([fnum(r["p"]) for r in rs])
        lo = np.array([fnum(r["lo95"]) for r in rs])
        hi = np.array([fnum(r["hi95"]) for r in rs])
        ax.errorbar(mid, p, yerr=[p - lo, hi - p], xerr=0.5 * (hi_t - lo_t), fmt="o-", ms=3, capsize=2,
                    color="C%d" % (j % 10), label=name)
    ax.set_xlabel("release time [s]")
    ax.set_ylabel("P(hit)")
    ax.set_ylim(bottom=0)
    ax.legend(title="surface", fontsize=8)
    ax.set_title("Hit probability by release time, with 95 % Wilson intervals")
    rep.save(fig, sec, "release_times.png",
             "Probability that a sample released in each release-time bin hits each surface; the bars are the bins' "
             "widths and the 95 % Wilson intervals.")


def plot_energies(run, rep):
    sec = LIFTOFF
    ev = run.events
    if ev is None or len(ev) == 0 or not ev.has("kinetic_energy_J"):
        rep.note(sec, "No contact energies (no events).")
        return
    surf = ev.text("surface")
    ke = ev.num("kinetic_energy_J")
    names = [n for n in dict.fromkeys(surf)]
    fig, ax = plt.subplots(figsize=(7.6, 4.0))
    good = ke[np.isfinite(ke) & (ke > 0)]
    if good.size == 0:
        plt.close(fig)
        rep.note(sec, "No positive contact energies.")
        return
    bins = np.logspace(np.log10(good.min()), np.log10(good.max()) + 1e-9, 40)
    for j, name in enumerate(names):
        v = np.array([k for k, s in zip(ke, surf) if s == name and np.isfinite(k) and k > 0])
        if v.size:
            ax.hist(v, bins=bins, histtype="step", color="C%d" % (j % 10), label="%s (%d)" % (name, v.size))
    en = read_table(in_out(run.out, "statistics", "energies.csv"), need=("threshold_J",))
    threshold = fnum(en.text("threshold_J")[0]) if en is not None and len(en) else math.nan
    if np.isfinite(threshold) and threshold > 0:
        ax.axvline(threshold, color="tab:red", ls="--", lw=1.2, label="damage threshold %.3g J" % threshold)
    ax.set_xscale("log")
    ax.set_xlabel("kinetic energy at contact, relative to the surface [J]")
    ax.set_ylabel("contacts")
    ax.legend(fontsize=8)
    ax.set_title("Contact energies per surface")
    rep.save(fig, sec, "energies.png",
             "Distribution of the contacts' kinetic energy in the surface's frame (statistics/energies.csv holds its "
             "percentiles per class and the count above the damage threshold).")


def driver_rows(run):
    """statistics/drivers.csv's records, or None."""
    t = read_table(in_out(run.out, "statistics", "drivers.csv"),
                   need=("event", "name", "parameter", "samples_with_event", "first_order_index", "null_sd", "rank",
                         "q50_event", "q50_all", "category", "category_share_event", "category_share_all"))
    return None if t is None else t.records()


def hit_samples(run, name):
    """The sample numbers that hit NAME (a surface, or "ground": ended on it), as the statistics count a hit."""
    if name == "ground":
        return {int(k) for k, e in zip(run.summary.num("sample"), run.summary.text("end_reason"))
                if e == "ground" and np.isfinite(k)}
    if run.events is None:
        return set()
    return {int(k) for k, s in zip(run.events.num("sample"), run.events.text("surface")) if s == name and np.isfinite(k)}


def plot_drivers(run, rep):
    sec = DRIVERS
    recs = driver_rows(run)
    if not recs:
        rep.note(sec, "No statistics/drivers.csv rows (not a Monte Carlo run, or no event some but not all samples had).")
        return
    if not run.summary.has("sample"):
        rep.note(sec, "summary.csv has no sample column: no distributions drawn.")
        return
    events = list(dict.fromkeys(r["name"] for r in recs if r["event"] == "hit"))[:8]
    if not events:
        rep.note(sec, "No hit event some but not all samples had.")
        return
    sample = run.summary.num("sample")
    fig, axes = plt.subplots(len(events), 3, figsize=(11.0, 2.5 * len(events) + 0.6), squeeze=False)
    for i, name in enumerate(events):
        hit = hit_samples(run, name)
        mask = np.array([np.isfinite(k) and int(k) in hit for k in sample])
        top = sorted((r for r in recs if r["event"] == "hit" and r["name"] == name), key=lambda r: fnum(r["rank"]))[:3]
        for j in range(3):
            ax = axes[i][j]
            if j >= len(top):
                ax.axis("off")
                continue
            r = top[j]
            par = r["parameter"]
            title = "%s: %s  S = %.3f" % (name, par, fnum(r["first_order_index"]))
            ax.set_title(title, fontsize=9)
            if not run.summary.has(par):
                ax.text(0.5, 0.5, "no column %s in summary.csv" % par, ha="center", va="center", transform=ax.transAxes)
                continue
            if r["category"]:  # a release or debris class: each category's share
                vals = run.summary.text(par)
                cats = list(dict.fromkeys(vals))
                n_all, n_hit = max(len(vals), 1), max(int(mask.sum()), 1)
                share_all = [sum(v == c for v in vals) / n_all for c in cats]
                share_hit = [sum(v == c for v, m in zip(vals, mask) if m) / n_hit for c in cats]
                x = np.arange(len(cats))
                ax.bar(x - 0.2, share_all, 0.4, color="0.7", label="all samples")
                ax.bar(x + 0.2, share_hit, 0.4, color="tab:red", label="hits")
                ax.set_xticks(x)
                ax.set_xticklabels(cats, fontsize=7, rotation=20)
                ax.set_ylabel("share")
            else:
                v = run.summary.num(par)
                good = np.isfinite(v)
                if not good.any():
                    continue
                bins = np.histogram_bin_edges(v[good], bins=30)
                ax.hist(v[good], bins=bins, density=True, color="0.75", label="all samples")
                hv = v[good & mask]
                if hv.size:
                    ax.hist(hv, bins=bins, density=True, histtype="step", lw=1.6, color="tab:red",
                            label="hits (%d)" % hv.size)
                ax.set_xlabel(par)
                ax.set_ylabel("density")
            if i == 0 and j == 0:
                ax.legend(fontsize=7)
    fig.suptitle("What drives a hit: the three inputs with the largest first-order index, among hits against all")
    fig.tight_layout()
    rep.save(fig, sec, "drivers.png",
             "For each surface hit (and the ground), the drawn inputs with the largest first-order index S of the hit "
             "(the share of the hit's variance that the input explains alone): their distribution among the samples "
             "that hit against all samples. statistics/drivers.csv ranks every input of every event.")


def drivers_table(run):
    recs = driver_rows(run)
    if not recs:
        return "<p class=note>No statistics/drivers.csv rows: no table.</p>"
    out = ["<table><tr><th class=l>event</th><th class=l>name</th><th>k</th><th>rank</th><th class=l>parameter</th>"
           "<th>S</th><th>null sd</th><th>median (event)</th><th>median (all)</th></tr>"]
    for r in recs:
        if fnum(r["rank"]) > 3:
            continue
        if r["category"]:
            med_e = "%s %.0f %%" % (r["category"], 100 * fnum(r["category_share_event"]))
            med_a = "%.0f %%" % (100 * fnum(r["category_share_all"]))
        else:
            med_e, med_a = "%.4g" % fnum(r["q50_event"]), "%.4g" % fnum(r["q50_all"])
        out.append("<tr><td class=l>%s</td><td class=l>%s</td><td>%d</td><td>%d</td><td class=l>%s</td><td>%.3f</td>"
                   "<td>%.3f</td><td>%s</td><td>%s</td></tr>" %
                   (esc(r["event"]), esc(r["name"]), int(fnum(r["samples_with_event"], 0)), int(fnum(r["rank"], 0)),
                    esc(r["parameter"]), fnum(r["first_order_index"]), fnum(r["null_sd"]), esc(med_e), esc(med_a)))
    out.append("</table><p class=meta>The three inputs with the largest first-order index S of each event (S: the "
               "share of the event indicator's variance the input explains alone, from the ensemble's own samples in "
               "equal-count bins, bias-corrected so that an input that does nothing gives about 0, within a few "
               "null sd). A categorical input shows its most frequent category among the event's samples and its "
               "share of them and of all samples. statistics/drivers.csv has every input and the quantiles.</p>")
    return "\n".join(out)


def plot_moving_impacts(run, rep):
    """Impacts on a moving surface in its own frame, unrolled: station (z_S) against azimuth."""
    sec = LIFTOFF
    ev = run.events
    if ev is None or len(ev) == 0 or not ev.has("x_S_m", "z_S_m", "azimuth_S_deg"):
        return
    surf = ev.text("surface")
    # the moving surfaces: those statistics/impact_planes.csv maps in their own frame
    planes = run.planes.records() if run.planes is not None else []
    names = [r["surface"] for r in planes if r.get("frame") == "unrolled"]
    if not names:
        rep.note(sec, "No moving surface was hit: no unrolled impact map.")
        return
    ke = ev.num("kinetic_energy_J")
    fig, axes = plt.subplots(1, len(names), figsize=(6.4 * len(names), 5.0), squeeze=False)
    for ax, name in zip(axes[0], names):
        sel = np.array([s == name for s in surf])
        sc = ax.scatter(ev.num("azimuth_S_deg")[sel], ev.num("z_S_m")[sel], c=np.log10(np.maximum(ke[sel], 1e-3)),
                        s=6, cmap="viridis")
        fig.colorbar(sc, ax=ax, label="log10 kinetic energy [J]")
        ax.set_xlim(0, 360)
        ax.set_xticks(range(0, 361, 45))
        ax.set_xlabel("azimuth about the surface frame's z axis [deg]")
        ax.set_ylabel("station z_S [m]")
        ax.set_title("%s: %d contacts in its own frame" % (name, int(sel.sum())))
    rep.save(fig, sec, "moving_impacts.png",
             "Contacts on each moving surface (a rising vehicle) in the surface's own frame, unrolled: station against "
             "azimuth, coloured by the energy relative to the surface.")


def finish_prob_axis(ax, floor, hi):
    if floor is not None:
        ax.set_xscale("log")
        ax.set_xlim(floor, min(1.0, max([h for h in hi if np.isfinite(h)] + [1e-9])) * 3.0)
        ax.set_xlabel("probability (log scale; p = 0 drawn down to the axis, interval to its upper bound)")
    else:
        ax.set_xlim(0, 1.12)
        ax.set_xlabel("probability")


# --------------------------------------------------------------------------- 4. trajectories


def sample_key(path):
    m = re.search(r"(\d+)$", os.path.splitext(os.path.basename(path))[0])
    return (0, int(m.group(1)), path) if m else (1, 0, path)


def plot_trajectories(run, rep):
    sec = "Sample trajectories"
    tdir = in_out(run.out, "trajectories")
    if not os.path.isdir(tdir):
        rep.note(sec, "No trajectories/ folder (histories off, or none selected: [output] history_samples).")
        return
    files = sorted((in_out(tdir, f) for f in os.listdir(tdir) if f.endswith(".csv")), key=sample_key)
    if not files:
        rep.note(sec, "trajectories/ holds no history.")
        return
    if run.scene_note:
        rep.note(sec, run.scene_note + ".")
    # the histories the summary lists come first (files of earlier runs may linger)
    ids = set(run.summary.text("id"))
    listed = [f for f in files if os.path.splitext(os.path.basename(f))[0] in ids]
    files = listed or files
    total = len(files)
    files = files[:MAX_TRAJECTORIES]
    tracks = []
    bad = []
    for f in files:
        t = read_table(f, need=("x_m", "y_m", "z_m"))
        if t is None or len(t) == 0:
            bad.append(os.path.basename(f))
            continue
        p = np.stack([t.num("x_m"), t.num("y_m"), t.num("z_m")], axis=1)
        p = p[np.all(np.isfinite(p), axis=1)]
        if len(p) == 0:
            bad.append(os.path.basename(f))
            continue
        tracks.append((os.path.splitext(os.path.basename(f))[0], p[thin(len(p), MAX_POINTS_PER_TRACK)]))
    if bad:
        rep.note(sec, "Unreadable or empty histories left out: %s." % ", ".join(bad[:20]))
    if not tracks:
        rep.note(sec, "No readable history in trajectories/.")
        return
    allp = np.concatenate([p for _, p in tracks])
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    span = max(float((hi - lo).max()), 1.0)
    if run.scene is not None and len(run.scene.points):
        # the scene's corners near the flights (a tower top, say) stay in view
        sp = run.scene.points
        near = np.all((sp >= lo - 0.5 * span) & (sp <= hi + 0.5 * span), axis=1)
        if near.any():
            lo, hi = np.minimum(lo, sp[near].min(axis=0)), np.maximum(hi, sp[near].max(axis=0))
            span = max(float((hi - lo).max()), 1.0)
    lo, hi = lo - 0.06 * span, hi + 0.06 * span
    views = [("Top view (x–y)", 0, 1), ("Side view (x–z)", 0, 2), ("Front view (y–z)", 1, 2)]
    names = "xyz"
    fig, axes = plt.subplots(1, 3, figsize=(15.5, 5.2))
    eye = np.eye(3)
    for ax, (title, a, b) in zip(axes, views):
        draw_outline(ax, run.scene, eye[a], eye[b], label=False)
        for k, (name, p) in enumerate(tracks):
            c = "C%d" % (k % 10)
            ax.plot(p[:, a], p[:, b], color=c, lw=0.9, alpha=0.9, label=name if ax is axes[0] else None)
            ax.plot(p[0, a], p[0, b], "o", ms=3.5, mfc="white", mec=c, mew=0.9)
            ax.plot(p[-1, a], p[-1, b], "X", ms=6, color=c, mec="k", mew=0.4)
        ax.set_xlim(lo[a], hi[a])
        ax.set_ylim(lo[b], hi[b])
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("%s (m)" % names[a])
        ax.set_ylabel("%s (m)" % names[b])
        ax.set_title(title)
    if len(tracks) <= 12:
        axes[0].legend(loc="best", fontsize=7, ncol=2 if len(tracks) > 6 else 1)
    shown = "%d of %d" % (len(tracks), total) if len(tracks) < total else "%d" % len(tracks)
    fig.suptitle("Sample trajectories: %s %s of %s (○ release, ✕ end; scene outline grey)" %
                 (shown, "history" if len(tracks) == 1 else "histories", plural(run.samples_total, "sample")))
    fig.tight_layout()
    rep.save(fig, sec, "trajectories.png",
             "The recorded histories (trajectories/*.csv) in plan, side and front view; circles mark the releases, "
             "crosses the ends.")


# --------------------------------------------------------------------------- 5. end reasons


def plot_end_reasons(run, rep):
    sec = "End reasons"
    reasons = run.summary.text("end_reason")
    if not reasons:
        rep.note(sec, "summary.csv has no rows (an interrupted run before any sample finished?).")
        return
    counts = {}
    for r in reasons:
        counts[r] = counts.get(r, 0) + 1
    items = sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))
    fig, ax = plt.subplots(figsize=(max(5.0, 1.1 * len(items) + 2.5), 3.8))
    x = np.arange(len(items))
    colors = ["C3" if k in ERROR_ENDS else "C0" for k, _ in items]
    ax.bar(x, [v for _, v in items], color=colors, alpha=0.85, width=0.65)
    n = len(reasons)
    for xx, (k, v) in zip(x, items):
        ax.annotate("%d (%.1f %%)" % (v, 100.0 * v / n), (xx, v), xytext=(0, 3), textcoords="offset points",
                    ha="center", fontsize=8)
    pad = max(0.6, (3 - len(items)) / 2 + 0.6)  # a lone bar stays a bar, not a wall
    ax.set_xlim(-pad, len(items) - 1 + pad)
    ax.set_xticks(x)
    ax.set_xticklabels([k for k, _ in items], rotation=20 if len(items) > 4 else 0)
    ax.set_ylabel("samples")
    ax.set_ylim(0, max(v for _, v in items) * 1.15)
    ax.grid(axis="x", visible=False)
    ax.set_title("End reasons of %s" % plural(n, "sample"))
    rep.save(fig, sec, "end_reasons.png",
             "How the samples ended (summary.csv end_reason); red: ends that leave the model (domain, table, errors).")


# --------------------------------------------------------------------------- 6-DOF against its 3-DOF shadow


SHADOW = "6-DOF against 3-DOF"


def shadow_rows(run):
    """The hit and zone rows of shadow.csv, and the end reasons that happened in either mode."""
    out = []
    for r in run.shadow.records():
        if r["event"] in ("hit", "zone", "energy") or fnum(r["k_6dof"], 0) + fnum(r["k_3dof"], 0) > 0:
            out.append(r)
    return out


def plot_shadow(run, rep):
    sec = SHADOW
    if run.shadow is None:
        return  # no shadow run: the section is not on the page
    rows = [r for r in shadow_rows(run) if r["event"] in ("hit", "zone")]
    if rows:
        fig, ax = plt.subplots(figsize=(7.8, 1.3 + 0.5 * len(rows)))
        y = np.arange(len(rows))[::-1].astype(float)
        p6 = np.array([fnum(r["p_6dof"]) for r in rows])
        p3 = np.array([fnum(r["p_3dof"]) for r in rows])
        ax.barh(y + 0.2, p6, height=0.38, color="C0", alpha=0.85, label="6-DOF", zorder=2)
        ax.barh(y - 0.2, p3, height=0.38, color="C7", alpha=0.85, label="3-DOF shadow", zorder=2)
        for yy, r, a, b in zip(y, rows, p6, p3):
            ax.annotate("only 6-DOF %d, only 3-DOF %d, McNemar p %s" % (
                int(fnum(r["only_6dof"], 0)), int(fnum(r["only_3dof"], 0)), fmt_p(fnum(r["mcnemar_p"]))),
                (max(a, b), yy), xytext=(4, 0), textcoords="offset points", va="center", fontsize=7, color="0.2")
        ax.set_yticks(y)
        ax.set_yticklabels(["%s: %s" % (r["event"], r["name"]) for r in rows])
        ax.set_xlim(0, max(1e-3, float(np.nanmax(np.concatenate([p6, p3])))) * 1.9)
        ax.set_xlabel("probability")
        ax.grid(axis="y", visible=False)
        ax.legend(loc="lower right")
        n = int(fnum(rows[0]["samples"], 0))
        ax.set_title("Each event in 6-DOF and as a 3-DOF point mass, %s paired" % plural(n, "sample"))
        rep.save(fig, sec, "shadow.png",
                 "P(event) of the 6-DOF flights and of their 3-DOF shadows (the same release and translational "
                 "parameters); the discordant samples and McNemar's exact two-sided p-value at the right "
                 "(statistics/shadow.csv, shadow_samples.csv).")
    s = run.summary
    if s.has("x_m", "y_m", "shadow_x_m", "shadow_y_m", "sample"):
        differ = set()
        if run.shadow_samples is not None:
            for r in run.shadow_samples.records():
                if r["event"] == "hit" and r["name"] != "ground":
                    differ.add(int(fnum(r["sample"], -1)))
        x6, y6, x3, y3 = s.num("x_m"), s.num("y_m"), s.num("shadow_x_m"), s.num("shadow_y_m")
        sample = s.num("sample")
        mark = np.array([int(k) in differ if np.isfinite(k) else False for k in sample], dtype=bool)
        fig, ax = plt.subplots(figsize=(7.4, 5.6))
        ax.scatter(x3, y3, s=4, color="C7", alpha=0.5, label="3-DOF shadow end", zorder=2)
        ax.scatter(x6, y6, s=4, color="C0", alpha=0.5, label="6-DOF end", zorder=3)
        if mark.any():
            for i in np.flatnonzero(mark)[:500]:
                ax.plot([x3[i], x6[i]], [y3[i], y6[i]], color="C3", lw=0.5, alpha=0.6, zorder=4)
            ax.scatter(x6[mark], y6[mark], s=14, facecolors="none", edgecolors="C3", lw=0.8, zorder=5,
                       label="a facility surface hit in one mode only (%d)" % int(mark.sum()))
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(loc="best", markerscale=2)
        ax.set_title("End points in both modes")
        rep.save(fig, sec, "shadow_ends.png",
                 "End points of the 6-DOF flights and of their 3-DOF shadows (summary.csv x_m, y_m and shadow_x_m, "
                 "shadow_y_m), plan view; red: the samples that hit a facility surface in one mode only, joined to "
                 "their shadow's end.")


def shadow_table(run):
    if run.shadow is None:
        return ""
    out = ["<table><tr><th class=l>event</th><th class=l>name</th><th>n</th><th>P 6-DOF</th><th>P 3-DOF</th>"
           "<th>only 6-DOF</th><th>only 3-DOF</th><th>difference</th><th>95 % low</th><th>95 % high</th>"
           "<th>McNemar p</th></tr>"]
    for r in shadow_rows(run):
        out.append("<tr><td class=l>%s</td><td class=l>%s</td><td>%d</td><td>%s</td><td>%s</td><td>%d</td><td>%d</td>"
                   "<td>%s</td><td>%s</td><td>%s</td><td>%s</td></tr>" % (
                       esc(r["event"]), esc(r["name"]), int(fnum(r["samples"], 0)), fmt_p(fnum(r["p_6dof"])),
                       fmt_p(fnum(r["p_3dof"])), int(fnum(r["only_6dof"], 0)), int(fnum(r["only_3dof"], 0)),
                       "%.4f" % fnum(r["difference"]), "%.4f" % fnum(r["lo95"]), "%.4f" % fnum(r["hi95"]),
                       fmt_p(fnum(r["mcnemar_p"]))))
    out.append("</table><p class=meta>The difference is P 6-DOF − P 3-DOF over the samples flown in both modes, with "
               "Newcombe's hybrid score interval for paired proportions; McNemar's exact test counts the samples that "
               "had the event in one mode only (statistics/shadow_samples.csv lists them).</p>")
    return "\n".join(out)


# --------------------------------------------------------------------------- 6. provenance and precision


PROVENANCE = "Provenance"
PRECISION = "Precision"


def get(d, *keys, default=None):
    """d[k1][k2]... or DEFAULT where a level is missing (a manifest from another dtraj)."""
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return default
        d = d[k]
    return d


def short_hash(h, n=12):
    h = str(h or "")
    return h[:n] + "…" if len(h) > n else h


def fmt_seconds(s):
    s = fnum(s)
    if not np.isfinite(s):
        return "–"
    if s < 100:
        return "%.3g s" % s
    return "%.0f s (%s)" % (s, str(datetime.timedelta(seconds=int(round(s)))))


def stop_reason(m):
    """The stopping rule in words, from the manifest's stopping object."""
    st = get(m, "stopping", default={}) or {}
    rule, by = st.get("rule"), st.get("stopped_by")
    if rule == "precision":
        rule_text = "precision-driven: looks until the interval of every target meets its goal, at most %s samples" % (
            get(st, "max_samples", default="?"))
    elif rule == "fixed":
        rule_text = "fixed size: every sample of the ensemble"
    else:
        rule_text = str(rule)
    why = {"targets": "every target met", "max_samples": "max_samples reached before every target was met",
           "samples": "every sample flown", "interrupted": "interrupted (Ctrl-C or a stop) before the end"}.get(by, by)
    return rule_text, ("met" if st.get("met") else "not met"), why


def provenance_html(run):
    m = run.manifest
    if m is None:
        out = ["<p class=note>%s</p>" % esc(run.manifest_note)]
        if run.table_run_ids:
            out.append("<p class=meta>The statistics tables name the run %s.</p>" %
                       esc(", ".join(sorted(set(run.table_run_ids.values())))))
        return "\n".join(out)
    rule_text, met, why = stop_reason(m)
    samples = get(m, "samples")
    finished = get(m, "samples_finished")
    rows = [
        ("run id", "<code>%s</code>" % esc(get(m, "run_id", default="–"))),
        ("dtraj", "%s, %s build, %s, -march=%s, SIMD %s" % tuple(esc(get(m, "dtraj", k, default="?")) for k in (
            "version", "build_type", "compiler", "arch", "simd_target"))),
        ("case", "%s (name %s)" % (esc(get(m, "case", "path", default="?")), esc(get(m, "case", "name", default="?")))),
        ("case SHA-256", "<code>%s</code>" % esc(get(m, "case", "sha256", default="–"))),
        ("how", esc(get(m, "how", default="–"))),
        ("seed", esc(get(m, "seed")) if get(m, "monte_carlo") else "– (no Monte Carlo ensemble: each release once)"),
        ("samples", "%s flown, %s finished%s" % (esc(samples), esc(finished),
                                                   ", interrupted" if get(m, "interrupted") else "")),
        ("stopping rule", esc(rule_text)),
        ("stopping", "%s: %s" % (esc(met), esc(why))),
        ("started, finished (UTC)", "%s, %s" % (esc(get(m, "started_utc", default="?")),
                                                esc(get(m, "finished_utc", default="?")))),
        ("wall time", "%s (flight %s)" % (fmt_seconds(get(m, "wall_time_s")), fmt_seconds(get(m, "flight_s")))),
        ("threads", esc(get(m, "threads", default="?"))),
        ("machine", "%s, %s cores, host %s" % (esc(get(m, "machine", "cpu", default="?")),
                                              esc(get(m, "machine", "cores", default="?")),
                                              esc(get(m, "machine", "host", default="?")))),
    ]
    out = ["<table class=kv>"]
    for k, v in rows:
        out.append("<tr><th class=l>%s</th><td class=l>%s</td></tr>" % (esc(k), v))
    out.append("</table>")
    inputs = get(m, "inputs", default=[]) or []
    if inputs:
        out.append("<p class=meta>The case reads %s, hashed when the run started:</p>" % plural(len(inputs), "input file"))
        out.append("<table><tr><th class=l>input</th><th>bytes</th><th class=l>SHA-256</th></tr>")
        for i in inputs:
            out.append("<tr><td class=l>%s</td><td>%s</td><td class=l><code>%s</code></td></tr>" % (
                esc(get(i, "path", default="?")), esc(get(i, "bytes", default="?")), esc(get(i, "sha256", default="?"))))
        out.append("</table>")
    else:
        out.append("<p class=meta>The case reads no other file.</p>")
    imp = get(m, "importance_sampling")
    if imp:  # the proposals the samples were drawn from, the weights' size, and an automatic proposal's pilots
        out.append("<p class=meta>Importance-sampled: every statistic is weighted by the samples' likelihood ratios "
                   "(Kish's effective sample size of the weights: %s of %s).</p>" % (
                       esc("%.4g" % get(imp, "ess", default=float("nan"))), esc(samples)))
        pilots = get(imp, "auto", "pilots", default=[]) or []
        if pilots:
            out.append("<p class=meta>Proposals found by the cross-entropy method (%s toward %s %s): %s samples with "
                       "the event.</p>" % (plural(len(pilots), "pilot"), esc(get(imp, "auto", "event", default="?")),
                                           esc(get(imp, "auto", "name", default="?")),
                                           esc(", ".join("%s of %s" % (get(p_, "events"), get(p_, "samples"))
                                                         for p_ in pilots))))
        out.append("<table><tr><th class=l>proposal (SI)</th></tr>")
        for p_ in get(imp, "proposals", default=[]) or []:
            out.append("<tr><td class=l><code>%s</code></td></tr>" % esc(p_))
        out.append("</table>")
    rid = get(m, "run_id")
    other = sorted({v for v in run.table_run_ids.values() if v != rid})
    if other:
        out.append("<p class=note>The statistics tables name the run %s, not this manifest's %s: they were written by "
                   "another run into this folder.</p>" % (esc(", ".join(other)), esc(rid)))
    out.append("<p class=meta>From manifest.json. The run id is a hash of the dtraj version, the ensemble size, the "
               "seed, the case text and every input's SHA-256: runs that fly the same samples share it (resumed, "
               "merged, MPI), and every statistics table ends with a run_id column naming it.</p>")
    return "\n".join(out)


def target_rows(run):
    """The targets as dicts (targets.csv, or the manifest's when the table is missing)."""
    if run.targets is not None:
        rows = []
        for r in run.targets.records():
            rows.append({"event": r["event"], "name": r["name"], "goal": r["goal"], "goal_value": fnum(r["goal_value"]),
                         "count": fnum(r["count"], 0), "samples": fnum(r["samples"], 0), "p": fnum(r["p"]),
                         "lo": fnum(r["lo"]), "hi": fnum(r["hi"]), "met": r["met"].strip() in ("1", "true")})
        return rows
    rows = []
    for t in get(run.manifest, "stopping", "targets", default=[]) or []:
        goal = "half_width" if "half_width" in t else "rel_half_width"
        rows.append({"event": get(t, "event", default="?"), "name": get(t, "name", default="?"), "goal": goal,
                     "goal_value": fnum(get(t, goal)), "count": fnum(get(t, "count"), 0),
                     "samples": fnum(get(t, "samples"), 0), "p": fnum(get(t, "p")), "lo": fnum(get(t, "lo")),
                     "hi": fnum(get(t, "hi")), "met": bool(get(t, "met"))})
    return rows


def is_precision(run):
    return run.targets is not None or get(run.manifest, "stopping", "rule") == "precision"


def goal_text(r):
    if r["goal"] == "rel_half_width":
        return "±%g %% of the estimate" % (100 * r["goal_value"])
    return "±%g" % r["goal_value"]


def allowed_half_width(r):
    return r["goal_value"] * r["p"] if r["goal"] == "rel_half_width" else r["goal_value"]


def precision_html(run):
    rows = target_rows(run)
    st = get(run.manifest, "stopping", default={}) or {}
    out = []
    looks = st.get("looks") or []
    reached = int(fnum(st.get("looks_reached"), 0))
    if looks:
        shown_looks = ", ".join(("<b>%d</b>" if i == reached - 1 else "%d") % n for i, n in enumerate(looks))
        _, met, why = stop_reason(run.manifest)
        flown = esc(get(run.manifest, "samples_finished" if reached == 0 else "samples", default="?"))
        where = ("No look reached (%s samples finished)" % flown if reached == 0 else
                 "Stopped after look %d of %d at %s samples" % (reached, len(looks), flown))
        out.append("<p>%s: %s. Looks planned (samples): %s.</p>" % (where, esc(why), shown_looks))
        out.append("<p class=meta>Each look's interval is the exact (Clopper–Pearson) interval at %.4g %% "
                   "(1 − α/J, J = %d looks), so the interval where the run stopped covers with at least %.4g %% "
                   "whichever look stopped it (Bonferroni over the planned looks; docs/physics.md §12).</p>" % (
                       100 * fnum(st.get("per_look_confidence")), len(looks), 100 * fnum(st.get("confidence"))))
    elif run.manifest is None:
        out.append("<p class=note>No manifest.json: the look schedule is not known.</p>")
    if not rows:
        out.append("<p class=note>No statistics/targets.csv: no targets to show.</p>")
        return "\n".join(out)
    out.append("<table><tr><th class=l>event</th><th class=l>name</th><th class=l>goal</th><th>k</th><th>n</th>"
               "<th>p</th><th>low</th><th>high</th><th>half width</th><th>allowed</th><th class=l>met</th></tr>")
    for r in rows:
        out.append("<tr><td class=l>%s</td><td class=l>%s</td><td class=l>%s</td><td>%d</td><td>%d</td><td>%s</td>"
                   "<td>%s</td><td>%s</td><td>%s</td><td>%s</td><td class=l>%s</td></tr>" % (
                       esc(r["event"]), esc(r["name"]), esc(goal_text(r)), int(r["count"]), int(r["samples"]),
                       fmt_p(r["p"]), fmt_p(r["lo"]), fmt_p(r["hi"]), fmt_p((r["hi"] - r["lo"]) / 2),
                       fmt_p(allowed_half_width(r)), "yes" if r["met"] else "no"))
    out.append("</table><p class=meta>statistics/targets.csv: the interval of the last look reached; a relative goal "
               "allows a half width of that fraction of the estimate (never met while no sample has the event). The "
               "probabilities table below has the 95 % Wilson intervals of the same samples, as a fixed-size run "
               "of that size would.</p>")
    return "\n".join(out)


def plot_precision(run, rep):
    if not is_precision(run):
        return  # a fixed-size run: the section is not on the page
    rows = target_rows(run)
    if not rows:
        return
    fig, axes = plt.subplots(len(rows), 1, figsize=(7.4, 0.6 + 1.3 * len(rows)), squeeze=False)
    for ax, r in zip(axes[:, 0], rows):
        p, lo, hi = r["p"], r["lo"], r["hi"]
        allowed = allowed_half_width(r)
        ax.set_yticks([0])
        ax.set_yticklabels(["%s: %s" % (r["event"], r["name"])])
        ax.grid(axis="y", visible=False)
        if not np.isfinite(p):
            ax.text(0.5, 0, "no look reached", ha="center", va="center", transform=ax.get_yaxis_transform())
            continue
        color = "C2" if r["met"] else "C3"
        mid = 0.5 * (lo + hi)  # met: the interval fits in a band of the allowed half width about its middle
        if np.isfinite(allowed):
            ax.axvspan(mid - allowed, mid + allowed, ymin=0.2, ymax=0.8, color="0.85", zorder=1,
                       label="allowed width: %s" % goal_text(r))
        ax.errorbar([p], [0], xerr=[[p - lo], [hi - p]], fmt="o", color=color, capsize=5, lw=2, zorder=3,
                    label="estimate and interval at the stop (%s)" % ("met" if r["met"] else "not met"))
        a = allowed if np.isfinite(allowed) else 0.0
        span = max(hi - lo, 2 * a, 1e-9)
        x0, x1 = min(lo, mid - a) - 0.25 * span, max(hi, mid + a) + 0.25 * span
        ax.set_xlim(max(0.0, x0) if x1 - max(0.0, x0) > 0 else 0.0, min(1.0, x1))
        ax.set_ylim(-1, 1.9)
        ax.legend(loc="upper center", fontsize=7, ncol=2)
        ax.set_title("%d of %d samples" % (int(r["count"]), int(r["samples"])), fontsize=8, loc="left")
    axes[-1, 0].set_xlabel("probability")
    fig.tight_layout()
    rep.save(fig, PRECISION, "precision.png",
             "Each target's estimate and exact interval at the look that stopped the run (green: met, red: not met) "
             "against the width its goal allows (grey, centred on the interval: a target is met when its interval "
             "fits inside); statistics/targets.csv.")


# --------------------------------------------------------------------------- 7. HTML


CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,Helvetica,Arial,sans-serif;margin:0;color:#222;background:#fafafa}
main{max-width:1180px;margin:0 auto;padding:1.2em 1.6em 3em}
h1{font-size:1.5em;margin:.2em 0 .1em} h2{font-size:1.15em;margin:1.8em 0 .5em;border-bottom:1px solid #ddd;padding-bottom:.2em}
.meta{color:#666;font-size:.9em}
figure{margin:.8em 0 1.4em;background:#fff;border:1px solid #e3e3e3;border-radius:4px;padding:.6em}
figure img{max-width:100%;height:auto;display:block;margin:0 auto}
figcaption{font-size:.85em;color:#555;margin-top:.4em}
.note{font-size:.88em;color:#7a5b00;background:#fff8e1;border-left:3px solid #f0c040;padding:.3em .7em;margin:.3em 0}
table{border-collapse:collapse;font-size:.85em;background:#fff}
th,td{border:1px solid #ddd;padding:.25em .6em;text-align:right} th{background:#f0f0f0}
td.l,th.l{text-align:left}
ul.files{columns:2;font-size:.82em;font-family:ui-monospace,Menlo,Consolas,monospace}
nav a{margin-right:1em;font-size:.9em}
code{font-family:ui-monospace,Menlo,Consolas,monospace;font-size:.92em;word-break:break-all}
table.kv th{width:13em}
"""


def esc(s):
    return html.escape(str(s), quote=True)


def prob_table(run):
    if run.prob is None:
        return "<p class=note>statistics/probabilities.csv is not present: no table.</p>"
    recs = [r for r in run.prob.records() if r["group"] == "all"]
    if not recs:
        return "<p class=note>No rows of group “all” in statistics/probabilities.csv.</p>"
    out = ["<table><tr><th class=l>event</th><th class=l>name</th><th>k</th><th>n</th><th>p</th>"
           "<th>95 % low</th><th>95 % high</th></tr>"]
    for r in recs:
        if r["event"] == "end" and fnum(r["count"], 0) == 0 and r["name"] not in ("out_of_table_excursion",):
            continue  # the end reasons that did not happen (all but the excursions)
        out.append("<tr><td class=l>%s</td><td class=l>%s</td><td>%d</td><td>%d</td><td>%s</td><td>%s</td><td>%s</td></tr>" %
                   (esc(r["event"]), esc(r["name"]), int(fnum(r["count"], 0)), int(fnum(r["samples"], 0)),
                    fmt_p(fnum(r["p"])), fmt_p(fnum(r["lo95"])), fmt_p(fnum(r["hi95"]))))
    out.append("</table><p class=meta>End reasons with no sample are left out of the table "
               "(statistics/probabilities.csv has every row, also per debris class and release).</p>")
    return "\n".join(out)


def file_list(out_dir):
    entries = []
    for root, dirs, files in os.walk(out_dir):
        dirs.sort()
        rel_root = os.path.relpath(root, out_dir)
        if rel_root == "report" or rel_root.startswith("report" + os.sep):
            continue
        for f in sorted(files):
            if f.endswith(".tmp") or f == ".dtraj.lock":
                continue
            p = os.path.join(root, f)
            try:
                size = os.path.getsize(p)
            except OSError:
                continue
            entries.append((os.path.normpath(os.path.join(rel_root, f)), size))
    entries.sort(key=lambda e: (e[0].count(os.sep), e[0]))
    return entries


def human(n):
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return ("%d %s" % (n, unit)) if unit == "B" else ("%.1f %s" % (n, unit))
        n /= 1024.0


LIFTOFF = "Release times, energies, impacts on moving surfaces"
DRIVERS = "What drives a hit"
SECTIONS = [PROVENANCE, PRECISION, "End reasons", "Probabilities", DRIVERS, SHADOW, "Impact maps", LIFTOFF, "Cross-range envelopes",
            "Sample trajectories"]


def write_html(run, rep):
    parts = ["<!DOCTYPE html><html lang=en><head><meta charset=utf-8>",
             "<meta name=viewport content='width=device-width,initial-scale=1'>",
             "<title>dtraj report: %s</title><style>%s</style></head><body><main>" % (esc(run.case), CSS),
             "<h1>dtraj report: %s</h1>" % esc(run.case),
             "<p class=meta>%s · %s finished%s%s · written %s</p>" % (
                 esc(os.path.abspath(run.out)), plural(run.samples, "sample"),
                 (" of %d" % run.samples_total) if run.samples_total != run.samples else "",
                 (" · run %s" % esc(get(run.manifest, "run_id"))) if run.manifest else "",
                 esc(datetime.datetime.now().strftime("%Y-%m-%d %H:%M")))]
    sections = [sec for sec in SECTIONS
                if (sec != SHADOW or run.shadow is not None)      # the shadow only when flown
                and (sec != PRECISION or is_precision(run))]      # the targets only when set
    parts.append("<nav>" + "".join("<a href='#s%d'>%s</a>" % (i, esc(s)) for i, s in enumerate(sections)) +
                 "<a href='#table'>Probability table</a><a href='#drivers'>Drivers table</a>"
                 "<a href='#files'>Files</a></nav>")
    for i, sec in enumerate(sections):
        parts.append("<h2 id='s%d'>%s</h2>" % (i, esc(sec)))
        if sec == SHADOW:
            parts.append(shadow_table(run))
        elif sec == PROVENANCE:
            parts.append(provenance_html(run))
        elif sec == PRECISION:
            parts.append(precision_html(run))
        for note in rep.notes.get(sec, []):
            parts.append("<p class=note>%s</p>" % esc(note))
        for s, name, caption, data in rep.plots:
            if s != sec:
                continue
            b64 = base64.b64encode(data).decode("ascii")
            parts.append("<figure><img alt='%s' src='data:image/png;base64,%s'><figcaption>%s "
                         "<span class=meta>(report/%s)</span></figcaption></figure>" % (esc(name), b64, esc(caption), esc(name)))
        if sec == "Probabilities" and sec not in rep.notes and not any(s == sec for s, *_ in rep.plots):
            parts.append("<p class=note>Nothing to draw.</p>")
    parts.append("<h2 id='table'>Probabilities, all samples (95 % Wilson score intervals)</h2>")
    parts.append(prob_table(run))
    parts.append("<h2 id='drivers'>DRIVERS: what drives each event (first-order index of its indicator)</h2>")
    parts.append(drivers_table(run))
    for note in run.read_notes:
        parts.append("<p class=note>%s</p>" % esc(note))
    entries = file_list(run.out)
    by_dir = {}
    for rel, size in entries:
        by_dir.setdefault(os.path.dirname(rel), []).append((rel, size))
    parts.append("<h2 id='files'>Files in the output folder</h2><ul class=files>")
    listed, done = 0, set()
    for rel, size in entries:
        d = os.path.dirname(rel)
        group = by_dir[d]
        if len(group) > MAX_FILES_PER_FOLDER:  # a folder of frames, say: one line
            if d not in done:
                done.add(d)
                parts.append("<li>%s/: %d files (%s … %s) <span class=meta>(%s)</span></li>" % (
                    esc(d), len(group), esc(os.path.basename(group[0][0])), esc(os.path.basename(group[-1][0])),
                    human(sum(sz for _, sz in group))))
            continue
        if listed < MAX_FILES_LISTED:
            parts.append("<li>%s <span class=meta>(%s)</span></li>" % (esc(rel), human(size)))
        listed += 1
    if listed > MAX_FILES_LISTED:
        parts.append("<li>… and %d more</li>" % (listed - MAX_FILES_LISTED))
    parts.append("</ul><p class=meta>The PNG files of this page are in report/ beside it.</p></main></body></html>\n")
    write_atomic(os.path.join(rep.dir, "report.html"), "\n".join(parts).encode("utf-8"))


# --------------------------------------------------------------------------- main


def shown(text, limit=200):
    """TEXT for a one-line message: control characters as \\xNN (a file's bytes
    or a path must not drive the terminal or break the line), at most LIMIT
    characters."""
    out = "".join("\\x%02x" % ord(c) if ord(c) < 0x20 or ord(c) == 0x7f else c for c in str(text))
    return out if len(out) <= limit else out[:limit] + "..."


def error(where, what):
    # the form every dtraj command uses (README, "Command line")
    print("dtraj: error: %s: %s" % (shown(where), shown(what, 400)), file=sys.stderr)
    return 1


def main(argv):
    if len(argv) != 2:
        print("usage: dtraj_report.py OUTDIR", file=sys.stderr)
        return 2
    out = argv[1]
    try:
        if not os.path.isdir(out):
            raise NotARun("not a folder (expected a run's output folder)")
        run = Run(out)
    except NotARun as e:
        return error(out, e)
    rep = Report(out)
    try:
        os.makedirs(rep.dir, exist_ok=True)
    except OSError as e:
        return error(rep.dir, "cannot create the report folder: %s" % (e.strerror or e))
    plt.rcParams.update(STYLE)
    for sec, fn in ((PRECISION, plot_precision), ("End reasons", plot_end_reasons), ("Probabilities", plot_probabilities),
                    (DRIVERS, plot_drivers), (SHADOW, plot_shadow),
                    ("Impact maps", plot_impacts), ("Release times", plot_release_times),
                    ("Energies", plot_energies), ("Moving surfaces", plot_moving_impacts),
                    ("Cross-range envelopes", plot_envelopes),
                    ("Sample trajectories", plot_trajectories)):
        try:
            fn(run, rep)
        except Exception as e:  # one plot's trouble leaves the others and the page
            plt.close("all")
            msg = "%s: %s" % (type(e).__name__, e)
            rep.note(sec, "This plot failed (%s)." % msg)
            print("dtraj: warning: report: %s: %s" % (sec.lower(), shown(msg, 400)), file=sys.stderr)
    try:
        write_html(run, rep)
    except OSError as e:
        return error(rep.dir, e)
    print("dtraj report: %s (%s)" % (os.path.join(rep.dir, "report.html"), plural(len(rep.plots), "plot")))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
