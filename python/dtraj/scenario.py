"""Scenarios built in Python: the case file's tables as Python dicts.

A scenario is written exactly as a case file is (docs/case_format.md, the
same sections and keys), as nested dicts and lists, so that the reader's
checks, defaults and messages are the case file's: a section is a dict, an
array of tables ([[surfaces]], several [[debris]] classes) a list of dicts.
Values may be numbers, strings, bools, paths, lists and NumPy arrays, and
two in-memory objects where a file name goes:

- `aero`: an AeroTable (`sphere_aero`, `parse_aero`, `read_aero`) instead of
  an .aero file;
- a surface's `mesh`: a Mesh (`mesh(name, vertices, triangles)`) instead of
  an STL/OBJ file (scale, rotate_deg and translate apply as to a file's).

`scenario(tables)` validates it and returns a Case, as `load_case` does for a
file; `scenario_text(tables)` is the equivalent case file's text (with the
in-memory objects named "<aero #1>", "<mesh deck #2>", ...), and
`write_scenario(tables, folder)` writes it as a case file with those objects
as files beside it, for the CLI.
"""

import json
import math
import os

import numpy as np

from . import _dtraj

AeroTable = _dtraj.AeroTable
Mesh = _dtraj.Mesh


def sphere_aero(cd, diameter=None, ref_area_m2=None, ref_length_m=None, mach=None, alpha_step_deg=30.0,
                beta_step_deg=30.0, provenance="built in Python"):
    """The aero table of a sphere (as `dtraj aero sphere`): drag only, `cd` a
    number (every Mach number) or one value per entry of `mach`. The reference
    area and length default to those of `diameter`: pi d^2 / 4 and d."""
    if diameter is not None:
        ref_area_m2 = math.pi * diameter * diameter / 4 if ref_area_m2 is None else ref_area_m2
        ref_length_m = diameter if ref_length_m is None else ref_length_m
    if ref_area_m2 is None or ref_length_m is None:
        raise ValueError("sphere_aero: give diameter, or ref_area_m2 and ref_length_m")
    cds = np.atleast_1d(np.asarray(cd, dtype=float)).tolist()
    machs = [0.0] if mach is None else np.atleast_1d(np.asarray(mach, dtype=float)).tolist()
    return _dtraj.sphere_aero(machs, cds, float(ref_area_m2), float(ref_length_m), float(alpha_step_deg),
                              float(beta_step_deg), str(provenance))


def parse_aero(text, name="aero"):
    """An aero table from the text of a dtraj-aero file (`name` in messages)."""
    return _dtraj.parse_aero(text, str(name))


def read_aero(path):
    return _dtraj.read_aero(str(path))


def mesh(name, vertices, triangles):
    """A surface mesh: vertices (n, 3) in the mesh's units, triangles (m, 3)
    of 0-based vertex ids, counter-clockwise seen from the front."""
    v = np.asarray(vertices, dtype=float)
    t = np.asarray(triangles)
    if v.ndim != 2 or v.shape[1] != 3:
        raise ValueError(f"mesh {name!r}: vertices: expected an (n, 3) array, got shape {v.shape}")
    if t.ndim != 2 or t.shape[1] != 3 or (t.size and not np.issubdtype(t.dtype, np.integer)):
        raise ValueError(f"mesh {name!r}: triangles: expected an (m, 3) array of vertex ids, got {t.dtype} {t.shape}")
    return _dtraj.Mesh(str(name), v.tolist(), t.astype(np.int64).tolist())


def _scalar(value, where):
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)  # the shortest text that reads back to the same double
    if isinstance(value, (str, os.PathLike)):
        return json.dumps(os.fspath(value))  # JSON's escapes are TOML's basic string escapes
    raise TypeError(f"{where}: cannot write a {type(value).__name__} into a scenario")


def _write_obj(m, path):
    with open(path, "w") as f:
        f.write(f"# {m.name}: written by dtraj.write_scenario\n")
        f.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in m.vertices)
        f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in m.triangles)


class _Writer:
    """Writes tables as TOML. In-memory objects are named in `inputs`, or
    with `folder` written there as files (aero text, OBJ) named by path."""

    def __init__(self, folder=None):
        self.inputs = _dtraj.ScenarioInputs()
        self.folder = folder
        self.names = {}  # id(object) -> its name
        self.lines = []

    def _object_name(self, obj, kind):
        if id(obj) not in self.names:
            n = len(self.names) + 1
            if self.folder is not None:  # a file beside the case file
                name = f"aero_{n}.aero" if kind == "aero" else f"mesh_{n}_{_file_safe(obj.name)}.obj"
                path = os.path.join(self.folder, name)
                if kind == "aero":
                    with open(path, "w") as f:
                        f.write(obj.text())
                else:
                    _write_obj(obj, path)
            else:
                shown = f" {obj.name}" if kind == "mesh" else ""
                name = f"<{kind}{shown} #{n}>"
                (self.inputs.add_mesh if kind == "mesh" else self.inputs.add_aero)(name, obj)
            self.names[id(obj)] = (name, obj)  # keeps obj alive while the ids are used
        return self.names[id(obj)][0]

    def value(self, v, where):
        if isinstance(v, AeroTable):
            return json.dumps(self._object_name(v, "aero"))
        if isinstance(v, Mesh):
            return json.dumps(self._object_name(v, "mesh"))
        if isinstance(v, np.ndarray):
            v = v.tolist()
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(self.value(x, f"{where}[{i + 1}]") for i, x in enumerate(v)) + "]"
        if isinstance(v, dict):
            items = (f"{_key(k)} = {self.value(x, f'{where}.{k}')}" for k, x in v.items() if x is not None)
            return "{ " + ", ".join(items) + " }"
        return _scalar(v, where)

    def table(self, prefix, tables, array=False):
        """Writes `tables` as the table `prefix` ("" the document), its
        values first, then its sub-tables and arrays of tables."""
        if not isinstance(tables, dict):
            raise TypeError(f"{prefix or 'scenario'}: expected a dict of keys, got {type(tables).__name__}")
        header = (f"[[{prefix}]]" if array else f"[{prefix}]") if prefix else None
        subs = []
        for k, v in tables.items():
            if v is None:
                continue
            where = f"{prefix}.{k}" if prefix else str(k)
            if isinstance(v, dict):
                subs.append((where, v, False))
            elif isinstance(v, (list, tuple)) and v and all(isinstance(x, dict) for x in v):
                subs.extend((where, x, True) for x in v)
            else:
                if header:  # a table of sub-tables only needs none (TOML makes it)
                    self.lines.extend(["", header] if self.lines else [header])
                    header = None
                self.lines.append(f"{_key(k)} = {self.value(v, where)}")
        if prefix and header and (array or not subs):
            self.lines.extend(["", header] if self.lines else [header])
        for where, v, is_array in subs:
            self.table(".".join(_key(p) for p in where.split(".")), v, is_array)


def _file_safe(name):
    return "".join(c if c.isalnum() or c in "_-." else "_" for c in name) or "mesh"


def _key(k):
    k = str(k)
    return k if k and all(c.isalnum() or c in "_-" for c in k) else json.dumps(k)


def _write(tables, folder=None):
    w = _Writer(folder)
    w.table("", tables)
    return "\n".join(w.lines) + "\n", w


def scenario_text(tables):
    """The case file of `tables` (in-memory aero tables and meshes named
    "<aero ...>", "<mesh ...>"; write them to files and put their paths there
    to run it with the CLI)."""
    return _write(tables)[0]


def write_scenario(tables, folder, name="case.toml"):
    """Writes `tables` as a case file FOLDER/NAME that the CLI runs alike
    (`dtraj run FOLDER/NAME`), the in-memory aero tables and meshes beside it
    (aero_K.aero, mesh_K_NAME.obj); relative paths in `tables` must then hold
    from FOLDER. Returns the case file's path."""
    os.makedirs(folder, exist_ok=True)
    text = _write(tables, os.fspath(folder))[0]
    path = os.path.join(os.fspath(folder), name)
    with open(path, "w") as f:
        f.write(text)
    return path


def scenario_native(tables, path):
    text, w = _write(tables)
    return _dtraj.parse_case(text, str(path), w.inputs)
