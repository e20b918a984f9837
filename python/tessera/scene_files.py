"""Scenes read as `tessera submit` reads them, and the files they need besides themselves: OBJ
meshes, the MTL libraries the OBJs read, the image maps of the MTLs' and the scene's materials,
and the environment map, in the order first named, each once. This follows the renderer's list
(renderer/scene_files.cpp, with tinyobjloader's reading of `mtllib` and the MTL map statements).
Should the two ever differ, the master, which lists the uploaded files with the renderer's code,
refuses the job naming the scene field of the file it lacks."""

import dataclasses
import os
import posixpath
import stat

from google.protobuf import json_format, text_format

from tessera.errors import SceneError
from tessera.v1 import scene_pb2

_TEXT_EXTENSIONS = (".txtpb", ".pbtxt", ".textproto", ".txt")


def load_scene(path):
    """The scene in a text-format (.txtpb, .pbtxt, .textproto, .txt) or JSON (.json) file.
    A bare .obj needs the C++ client (`tessera submit`), which frames a camera on it."""
    path = os.fspath(path)
    extension = os.path.splitext(path)[1]
    if extension not in _TEXT_EXTENSIONS + (".json",):
        raise SceneError(
            f"{path}: unknown scene file type '{extension}' (expected .txtpb or .json; "
            "wrap a bare .obj in a .txtpb scene, or submit it with `tessera submit`)"
        )
    try:
        with open(path, encoding="utf-8") as stream:
            text = stream.read()
    except FileNotFoundError:
        raise SceneError(f"{path}: no such scene file") from None
    except (OSError, UnicodeDecodeError) as error:
        raise SceneError(f"{path}: cannot read the scene: {error}") from None
    scene = scene_pb2.Scene()
    try:
        if extension == ".json":
            json_format.Parse(text, scene)
        else:
            text_format.Parse(text, scene)
    except (text_format.ParseError, json_format.ParseError) as error:
        # Text-format errors start with "line:column".
        separator = ": " if extension == ".json" else ":"
        raise SceneError(f"{path}{separator}{error}") from None
    return scene


@dataclasses.dataclass(frozen=True)
class SceneFile:
    path: str  # as the scene names it, normalised, '/' separated
    file: str  # the file it resolves to, beneath the scene's directory
    field: str  # what names it, e.g. "objects[0] ('box').mesh.path"


def resolve_scene_file(root, relative, field):
    """`relative` resolved (links too) beneath `root`; SceneError naming `field` otherwise."""
    real_root = os.path.realpath(root)
    if "\0" in relative:
        raise SceneError(f"{field}: contains a NUL byte")
    if not relative:
        raise SceneError(f"{field}: is empty (expected a file beneath {real_root})")
    resolved = os.path.realpath(os.path.join(real_root, relative))
    if os.path.commonpath([real_root, resolved]) != real_root:
        raise SceneError(f"{field}: '{relative}' leaves the scene's directory {real_root}")
    try:
        info = os.stat(resolved)
    except FileNotFoundError:
        raise SceneError(f"{field}: '{relative}' does not exist (looked for {resolved})") from None
    except OSError as error:
        raise SceneError(f"{field}: '{relative}': {error.strerror}") from None
    if not stat.S_ISREG(info.st_mode):
        raise SceneError(f"{field}: '{relative}' is not a regular file")
    return resolved


def _mtl_libraries(obj_text):
    """The names on the OBJ's `mtllib` lines, each line's names split as tinyobjloader splits
    them (spaces, a backslash escaping the next character)."""
    for line in obj_text.splitlines():
        token = line.lstrip(" \t")
        if not token.startswith("mtllib") or len(token) < 7 or token[6] not in " \t":
            continue
        names, name, escaping = [], "", False
        for character in token[7:]:
            if escaping:
                escaping = False
            elif character == "\\":
                escaping = True
                continue
            elif character == " ":
                if name:
                    names.append(name)
                name = ""
                continue
            name += character
        names.append(name)
        yield names


# The MTL statements Tessera's materials take image maps from (renderer/obj_import.cpp), and the
# material field each fills.
_MTL_MAPS = (
    ("map_Kd", "map_kd"),
    ("map_Ks", "map_ks"),
    ("map_Ns", "map_ns"),
    ("map_bump", "bump"),
    ("map_Bump", "bump"),
    ("bump", "bump"),
    ("norm", "normal_map"),
)
# Texture options before the file name, with how many values each takes.
_MAP_OPTIONS = {"-blendu": 1, "-blendv": 1, "-clamp": 1, "-boost": 1, "-bm": 1, "-o": 3, "-s": 3,
                "-t": 3, "-type": 1, "-texres": 1, "-imfchan": 1, "-mm": 2, "-colorspace": 1}


def _map_file_name(rest):
    """The file name of a map statement: what follows its options, to the end of the line."""
    rest = rest.lstrip(" \t")
    while rest and rest.split()[0] in _MAP_OPTIONS:
        values = _MAP_OPTIONS[rest.split()[0]]
        parts = rest.split(None, 1 + values)
        rest = parts[-1] if len(parts) > 1 + values else ""
    return rest


def _mtl_materials(mtl_text):
    """(material name, {field: file name}) for each material of an MTL library, as tinyobjloader
    keeps them (maps before the first `newmtl` count only when no `newmtl` follows)."""
    materials, name, maps = [], "", {}
    for line in mtl_text.splitlines():
        token = line.rstrip(" \t").lstrip(" \t")
        if not token or token.startswith("#"):
            continue
        if token.startswith("newmtl") and len(token) > 6 and token[6] in " \t":
            if name:
                materials.append((name, maps))
            name, maps = (token[7:].split() or [""])[0], {}
            continue
        for statement, field in _MTL_MAPS:
            if token.startswith(statement) and len(token) > len(statement) and \
                    token[len(statement)] in " \t":
                maps[field] = _map_file_name(token[len(statement) + 1:])
                break
    materials.append((name, maps))
    return materials


_MATERIAL_FILES = ("map_kd", "map_ks", "map_ns", "bump", "normal_map")


def _read_text(file, field):
    try:
        with open(file, encoding="utf-8", errors="surrogateescape") as stream:
            return stream.read()
    except OSError as error:
        raise SceneError(f"{field}: cannot read {file}: {error.strerror}") from None


class _FileList:
    def __init__(self, root):
        self.root = root
        self.files = []
        self.seen = set()

    def add(self, relative, field):
        file = resolve_scene_file(self.root, relative, field)
        path = posixpath.normpath(relative.replace(os.sep, "/"))
        if path not in self.seen:
            self.seen.add(path)
            self.files.append(SceneFile(path, file, field))
        return file


def scene_files(scene, root):
    """The files `scene` needs, beneath the directory `root` (the scene file's directory)."""
    files = _FileList(root)
    for i, o in enumerate(scene.objects):
        if not o.HasField("mesh"):
            continue
        field = f"objects[{i}]" + (f" ('{o.name}')" if o.name else "")
        obj_file = files.add(o.mesh.path, field + ".mesh.path")
        obj_dir = posixpath.dirname(o.mesh.path)
        loaded = []
        for names in _mtl_libraries(_read_text(obj_file, field + ".mesh.path")):
            # The first of a line's names that exists is read, relative to the OBJ.
            for name in names:
                if name in loaded:
                    break
                if os.path.lexists(os.path.join(os.path.dirname(obj_file), name)):
                    loaded.append(name)
                    break
        materials = []
        for library in loaded:
            mtl = files.add(posixpath.normpath(posixpath.join(obj_dir, library)),
                            f"{field}.mesh '{o.mesh.path}' mtllib")
            materials += _mtl_materials(_read_text(mtl, f"{field}.mesh mtllib"))
        # Maps are relative to the OBJ, as the renderer rebases them.
        for material, maps in materials:
            for name in _MATERIAL_FILES:
                if maps.get(name):
                    files.add(posixpath.normpath(posixpath.join(obj_dir, maps[name])),
                              f"{field}.mesh '{o.mesh.path}' material '{material}'.{name}")
    for i, m in enumerate(scene.materials):
        for name in _MATERIAL_FILES:
            path = getattr(m, name)
            if path:
                files.add(path, f"materials[{i}] ('{m.name}').{name}")
    if scene.environment.map:
        files.add(scene.environment.map, "environment.map")
    return files.files
