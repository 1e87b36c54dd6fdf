"""cagebench from Python: every command of the ``cagebench`` program as a function.

Each function runs the program's own command (the same option checks, the same work, the same
JSON writer) and returns a typed result whose ``to_dict()`` equals the command's ``--json``
output. Objects are mesh files, scene files (``*.json``) or NumPy arrays ``(V, F)`` (``V``
float64 n x 3, ``F`` integers m x 3; anything with ``.vertices`` and ``.faces``, such as a
trimesh mesh, too). Options are keyword arguments named as the command-line options
(``--cell-size`` is ``cell_size``; a flag is ``True``); each function's help lists them.

Bad input raises :class:`InputError` (a ``ValueError``) with the program's one-line message; a
wrong array shape or dtype raises ``ValueError``. Every call runs in a child process with the GIL
released and stops at once on Ctrl-C (``KeyboardInterrupt``). See docs/python.md.
"""

import copy as _copy
import json as _json
import os as _os
import sys as _sys
import tempfile as _tempfile
from dataclasses import dataclass as _dataclass

import numpy as _np

from ._cagebench import InputError
from ._cagebench import command_help as _command_help
from ._cagebench import commands as _commands
from ._cagebench import read_arrays as _read_arrays
from ._cagebench import run as _run
from ._cagebench import write_arrays as _write_arrays

__all__ = [
    "InputError", "InternalError", "NoResultError", "Mesh", "Result", "commands",
    "info", "object", "necks", "forks", "loops", "verify", "render", "gripper", "synth",
    "escape", "plan", "suite", "table", "view", "read_mesh", "write_mesh",
]

# Exit codes of the program (docs/cli.md).
_EXIT_BAD_INPUT = 2
_EXIT_NO_RESULT = 3


class InternalError(RuntimeError):
    """The program failed on input it accepted (its exit code 1); carries its message."""


class NoResultError(RuntimeError):
    """The command found no result of the kind it promises (exit code 3) and printed nothing."""


@_dataclass
class Mesh:
    """A triangle mesh: V float64 (n, 3), F int64 (m, 3), and a name (the file stem the
    commands report as the object's name)."""

    V: _np.ndarray
    F: _np.ndarray
    name: str = "object"

    @property
    def vertices(self):
        return self.V

    @property
    def faces(self):
        return self.F


def read_mesh(path):
    """Reads a mesh file (OFF, OBJ, STL, PLY, glTF, COLLADA) as a Mesh named by its stem."""
    V, F = _read_arrays(_os.fspath(path))
    return Mesh(V, F, _os.path.splitext(_os.path.basename(_os.fspath(path)))[0])


def write_mesh(V, F, path):
    """Writes (V, F) as a mesh file (.off keeps every bit, .obj, .stl); ValueError for a wrong
    shape or dtype, InputError for a coordinate that is not finite."""
    _write_arrays(V, F, _os.fspath(path))


def commands():
    """The program's commands: a list of (name, description), in its --help order."""
    return list(_commands())


# ---------------------------------------------------------------------------------------------
# Results


class Result:
    """What a command gave: ``to_dict()`` is its JSON (the CLI's ``--json`` output); keys of
    that JSON read as attributes too (``result.necks``, ...). ``exit_code`` is the program's
    (3: no result of the kind promised, e.g. no certified cage)."""

    command = ""

    def __init__(self, data, exit_code=0, text=""):
        self._data = data
        self.exit_code = exit_code
        self.text = text

    def to_dict(self):
        """The command's JSON, as the command line prints it (a deep copy)."""
        return _copy.deepcopy(self._data)

    def __getitem__(self, key):
        return self._data[key]

    def __contains__(self, key):
        return key in self._data

    def __getattr__(self, key):
        data = self.__dict__.get("_data")
        if isinstance(data, dict) and key in data:
            return data[key]
        raise AttributeError(f"{type(self).__name__} has no attribute '{key}'")

    def __repr__(self):
        keys = ", ".join(list(self._data)[:8]) if isinstance(self._data, dict) else ""
        return f"<{type(self).__name__} exit_code={self.exit_code} keys: {keys}>"


def _points(value):
    return _np.asarray(value, dtype=float).reshape(-1, 3)


@_dataclass
class Neck:
    """A neck (Definition 14): its path through the narrow part, d, epsilon, persistence."""

    path: _np.ndarray
    d: float
    epsilon: float
    persistence: float
    data: dict

    @classmethod
    def from_dict(cls, j):
        return cls(_points(j["path"]), j["d"], j["epsilon"], j.get("persistence", 0.0), j)


@_dataclass
class DoubleFork:
    """A double fork (Definition 16): its paths p and p', d, epsilon."""

    p: _np.ndarray
    p_prime: _np.ndarray
    d: float
    epsilon: float
    data: dict

    @classmethod
    def from_dict(cls, j):
        return cls(_points(j["p"]), _points(j["p_prime"]), j["d"], j["epsilon"], j)


@_dataclass
class Loop:
    """A loop: its tool curves (each an (n, 3) array); the gaps join one curve's end to the
    next one's start."""

    tools: list
    gap: float
    data: dict

    @classmethod
    def from_dict(cls, j):
        if "tools" in j:
            tools = [_points(t) for t in j["tools"]]
        else:
            tools = [_points(j["points"])]
        return cls(tools, j.get("gap", 0.0), j)


class NecksResult(Result):
    command = "necks"

    @property
    def necks(self):
        """The necks found, widest first, as Neck objects."""
        return [Neck.from_dict(j) for j in self._data["necks"]]


class ForksResult(Result):
    command = "forks"

    @property
    def forks(self):
        """The double forks found, as DoubleFork objects."""
        return [DoubleFork.from_dict(j) for j in self._data["forks"]]


class LoopsResult(Result):
    command = "loops"

    @property
    def loops(self):
        """Per feature: its loop entry (a dict with 'found', 'certificate', 'loop', ...)."""
        return self._data["loops"]

    @property
    def caged(self):
        """Every feature's certificate verdict, in order ('caged', 'undecided', ...)."""
        return [e.get("certificate", {}).get("verdict") for e in self._data["loops"]]

    def loop(self, index=0):
        """The loop of feature `index` as a Loop."""
        return Loop.from_dict(self._data["loops"][index]["loop"])


class HandlesResult(Result):
    command = "handles"

    @property
    def genus(self):
        """The genus of the object's surface."""
        return self._data["genus"]


class VerifyResult(Result):
    command = "verify"

    @property
    def verdict(self):
        return self._data["verdict"]

    @property
    def caged(self):
        return self._data["verdict"] == "caged"


class SynthResult(Result):
    command = "synth"

    @property
    def caged(self):
        """True when a certified cage was found."""
        return bool(self._data.get("caged"))


class InfoResult(Result):
    command = "info"
    mesh = None  # with repair=True: the repaired Mesh


class ObjectResult(Result):
    command = "object"
    mesh = None  # the object built, as a Mesh


class GripperResult(Result):
    command = "gripper"


class EscapeResult(Result):
    command = "escape"


class PlanResult(Result):
    command = "plan"


class RenderResult(Result):
    command = "render"


class SuiteResult(Result):
    """A suite's results.json (every scene's numbers); ``out`` is the result folder."""

    command = "suite"


class TableResult(Result):
    """The merged results.json of the folders, or (compare=True, agreement=True) no JSON and
    the printed table as ``text``."""

    command = "table"


class ViewResult(Result):
    command = "view"


# ---------------------------------------------------------------------------------------------
# Running a command


def _message(err):
    lines = [line for line in err.splitlines() if line.strip()]
    for line in reversed(lines):
        if line.startswith("cagebench: "):
            return line[len("cagebench: "):]
    return lines[-1] if lines else "failed"


class _Call:
    """One command line being put together: temporary files for arrays and dicts given as
    arguments, removed when the call is done."""

    def __init__(self, command):
        self.args = [command]
        self._tmp = None

    def tmpdir(self):
        if self._tmp is None:
            self._tmp = _tempfile.TemporaryDirectory(prefix="cagebench-")
        return self._tmp.name

    def close(self):
        if self._tmp is not None:
            self._tmp.cleanup()

    def object_path(self, obj, name=None):
        """A mesh, scene or point-cloud file for `obj`: a path as given, or (V, F) arrays (a
        tuple, a Mesh, anything with .vertices and .faces) written to NAME.off."""
        if isinstance(obj, (str, _os.PathLike)):
            return _os.fspath(obj)
        if isinstance(obj, Mesh):
            V, F, name = obj.V, obj.F, name or obj.name
        elif isinstance(obj, (tuple, list)) and len(obj) == 2:
            V, F = obj
        elif hasattr(obj, "vertices") and hasattr(obj, "faces"):
            V, F = obj.vertices, obj.faces
        else:
            raise ValueError(
                "object: expected a file name, (V, F) arrays or a mesh with .vertices and "
                f".faces, got {type(obj).__name__}")
        V = _np.asanyarray(V)
        F = _np.asanyarray(F)
        name = name or "object"
        if _os.sep in name or not name or name.startswith("."):
            raise ValueError(f"name: expected a plain file stem, got '{name}'")
        path = _os.path.join(self.tmpdir(), name + ".off")
        _write_arrays(V, F, path)
        return path

    def value(self, v):
        """The command-line text of an option's value: a dict or Result is written to a JSON
        file, numbers exactly (repr), paths as they are."""
        if isinstance(v, Result):
            v = v.to_dict()
        if isinstance(v, dict):
            fd, path = _tempfile.mkstemp(suffix=".json", dir=self.tmpdir())
            with _os.fdopen(fd, "w") as f:
                _json.dump(v, f)
            return path
        if isinstance(v, bool):
            raise ValueError("a flag takes True or False")
        if isinstance(v, float):
            return repr(v)
        if isinstance(v, _os.PathLike):
            return _os.fspath(v)
        return str(v)

    def options(self, options):
        for key, v in options.items():
            if v is None or v is False:
                continue
            flag = "--" + key.rstrip("_").replace("_", "-")
            if v is True:
                self.args.append(flag)
            elif isinstance(v, dict) and key == "param":
                for k, x in v.items():
                    self.args += [flag, f"{k}={self.value(x)}"]
            elif isinstance(v, (list, tuple)):
                for x in v:
                    self.args += [flag, self.value(x)]
            else:
                self.args += [flag, self.value(v)]

    def run(self, json_output=True):
        """Runs the command; returns (parsed JSON or None, exit code, stdout text). Raises
        InputError (exit code 2), NoResultError (3 without output), InternalError (1)."""
        if json_output:
            self.args.append("--json")
        outcome = _run(self.args)
        text = outcome.out.decode("utf-8", "replace")
        if outcome.exit_code == _EXIT_BAD_INPUT:
            raise InputError(_message(outcome.err))
        if outcome.exit_code not in (0, _EXIT_NO_RESULT):
            raise InternalError(_message(outcome.err))
        if outcome.err:
            _sys.stderr.write(outcome.err)
        data = None
        if json_output:
            if not text.strip():
                if outcome.exit_code == _EXIT_NO_RESULT:
                    raise NoResultError(_message(outcome.err))
                raise InternalError("the command printed no JSON")
            data = _json.loads(text)
        return data, outcome.exit_code, text


def _command(command, positionals, options, result_type, json_output=True):
    call = _Call(command)
    try:
        call.args += positionals(call)
        call.options(options)
        data, code, text = call.run(json_output)
        return result_type(data, code, text)
    finally:
        call.close()


# ---------------------------------------------------------------------------------------------
# The commands (each one's docstring ends with the command line's --help)


def info(mesh, *, name=None, **options):
    """What a mesh or point cloud holds (``cagebench info``); with ``repair=True`` the repaired
    mesh is also returned as ``result.mesh`` (and written to ``out`` when given)."""
    call = _Call("info")
    try:
        call.args.append(call.object_path(mesh, name))
        if options.get("repair") and not options.get("out"):
            options = dict(options, out=_os.path.join(call.tmpdir(), "repaired.off"))
            hidden_out = options["out"]
        else:
            hidden_out = None
        call.options(options)
        data, code, text = call.run()
        result = InfoResult(data, code, text)
        if options.get("repair"):
            written = options["out"]
            result.mesh = read_mesh(written)
            if hidden_out is not None:
                # The CLI's JSON for the same call without --out.
                result._data["repair"].pop("written", None)
        return result
    finally:
        call.close()


def object(recipe, *, param=None, **options):
    """Builds a procedural object or a scene's object (``cagebench object``); ``result.mesh``
    holds it as a Mesh (also written to ``out`` when given). ``param`` is a dict of recipe
    parameters."""
    call = _Call("object")
    try:
        call.args.append(_os.fspath(recipe))
        hidden = not options.get("out") and not options.get("list")
        if hidden:
            options = dict(options, out=_os.path.join(call.tmpdir(), "object.off"))
        call.options(dict(options, param=param))
        data, code, text = call.run(json_output=not options.get("list"))
        result = ObjectResult(data, code, text)
        if not options.get("list"):
            result.mesh = read_mesh(options["out"])
            if hidden:
                data.pop("written", None)
        return result
    finally:
        call.close()


def necks(obj, *, name=None, **options):
    """The necks of an object (``cagebench necks``)."""
    return _command("necks", lambda c: [c.object_path(obj, name)], options, NecksResult)


def forks(obj, *, name=None, **options):
    """The double forks of an object (``cagebench forks``)."""
    return _command("forks", lambda c: [c.object_path(obj, name)], options, ForksResult)


def loops(obj, *, name=None, **options):
    """A certified caging loop around each neck and double fork (``cagebench loops``)."""
    return _command("loops", lambda c: [c.object_path(obj, name)], options, LoopsResult)


def handles(obj, *, name=None, **options):
    """The genus, handle and tunnel loops and the interior loops around the holes of an object
    (``cagebench handles``)."""
    return _command("handles", lambda c: [c.object_path(obj, name)], options, HandlesResult)


def verify(mesh, loop, *, name=None, **options):
    """Certifies a caging loop (``cagebench verify``): ``loop`` and ``neck``/``fork`` are files,
    dicts or results (a LoopsResult, a NecksResult, ...)."""
    call = _Call("verify")
    try:
        call.args += ["--mesh", call.object_path(mesh, name)]
        call.options(dict(options, loop=loop))
        data, code, text = call.run()
        return VerifyResult(data, code, text)
    finally:
        call.close()


def render(obj, out, *, name=None, **options):
    """An off-screen PNG of an object with features, loops or (grippers=True) a synthesised cage
    (``cagebench render``)."""
    return _command("render", lambda c: [c.object_path(obj, name)], dict(options, out=out),
                    RenderResult)


def gripper(description=None, **options):
    """Checks a gripper description (``cagebench gripper``): a file or a dict."""
    return _command("gripper", lambda c: [] if description is None else [c.value(description)],
                    options, GripperResult)


def synth(scene, **options):
    """A certified PR2 gripper cage of a scene (``cagebench synth``); ``result.caged`` says
    whether one was found (exit code 3 otherwise, with every attempt in the result)."""
    return _command("synth", lambda c: [_os.fspath(scene)], options, SynthResult)


def escape(obj, *, name=None, **options):
    """Escape trials in Bullet (``cagebench escape``): a scene, or an object with tools given
    as files or dicts (boxes=, loop=, grippers=, wire=)."""
    return _command("escape", lambda c: [c.object_path(obj, name)], options, EscapeResult)


def plan(obj, *, name=None, **options):
    """The escape planner (``cagebench plan``): a scene, or an object with tools given as files
    or dicts."""
    return _command("plan", lambda c: [c.object_path(obj, name)], options, PlanResult)


def suite(suite_file, out, **options):
    """Runs a suite (``cagebench suite``) into the folder `out`; returns its results.json."""
    call = _Call("suite")
    try:
        call.args.append(_os.fspath(suite_file))
        call.options(dict(options, out=out))
        _, code, text = call.run(json_output=False)
        with open(_os.path.join(_os.fspath(out), "results.json")) as f:
            result = SuiteResult(_json.load(f), code, text)
        result.out = _os.fspath(out)
        return result
    finally:
        call.close()


def table(*dirs, **options):
    """Regenerates a result folder's tables (``cagebench table``); returns the merged
    results.json (compare=True and agreement=True: the printed table as ``text``)."""
    call = _Call("table")
    try:
        call.args += [_os.fspath(d) for d in dirs]
        call.options(options)
        _, code, text = call.run(json_output=False)
        data = None
        if not options.get("compare") and not options.get("agreement"):
            out = options.get("out") or dirs[0]
            with open(_os.path.join(_os.fspath(out), "results.json")) as f:
                data = _json.load(f)
        return TableResult(data, code, text)
    finally:
        call.close()


def view(result, out, **options):
    """An interactive 3D page of a result (``cagebench view``): `result` is a result file, a
    dict or a Result; ``object`` names the mesh or scene when the result does not."""
    call = _Call("view")
    try:
        call.args.append(call.value(result))
        obj = options.pop("object", None)
        if obj is not None:
            options["object"] = call.object_path(obj, options.pop("name", None))
        call.options(dict(options, out=out))
        data, code, text = call.run()
        return ViewResult(data, code, text)
    finally:
        call.close()


def _add_help(function, command):
    text = _command_help(command)
    if text:
        function.__doc__ = (function.__doc__ or "") + (
            "\n\nThe command line's options (keyword arguments; --cell-size is cell_size, a "
            "flag is True):\n\n" + text)


for _name in ("info", "object", "necks", "forks", "loops", "handles", "verify", "render", "gripper",
              "synth", "escape", "plan", "suite", "table", "view"):
    _add_help(globals()[_name], _name)
del _name
