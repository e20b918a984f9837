"""Scenes as the renderer reads them, through the `tessera` binary's `scene-files` verb
(node/cli/scene_files_command.cpp): the scene with the render flags applied as `tessera submit`
applies them, and the files it needs (OBJ meshes, their MTL libraries, image maps, the
environment map) with role, size and SHA-256, listed by the renderer's own code
(renderer/scene_files.cpp). There is no second list here: what the binary says is what the
master and the workers will read. A scene the renderer refuses raises SceneError with its
message (the file and line, or the scene field), before anything is sent to a master."""

import dataclasses
import json
import os
import re
import shutil
import subprocess

from google.protobuf import json_format, text_format

from tessera.errors import SceneError, TesseraBinaryError
from tessera.v1 import farm_pb2, scene_pb2

# The render flags of `tessera render` and `submit` (node/cli/render_options.cpp), by keyword.
_RENDER_FLAGS = {
    "quality": "--quality",
    "spp": "--spp",
    "integrator": "--integrator",
    "max_depth": "--max-depth",
    "resolution": "--res",
    "seed": "--seed",
    "tile_size": "--tile-size",
    "look_from": "--look-from",
    "look_at": "--look-at",
    "up": "--up",
    "fov": "--fov",
    # Farm-level adaptive sampling (JobSpec.adaptive), as `submit` takes it.
    "target_error": "--target-error",
    "adaptive_max_spp": "--adaptive-max-spp",
}
RENDER_FLAG_KEYWORDS = tuple(_RENDER_FLAGS)
_CHECK_SECONDS = 300  # hashing a scene's files reads them all once
_LOG_PREFIX = re.compile(r"^\[[^\]]*\] \[[a-z]+\] ")


@dataclasses.dataclass(frozen=True)
class SceneFile:
    path: str  # as the scene names it, relative to the root ('/' separated); role "scene": as given
    role: str  # "scene" (the scene file itself), "obj", "mtl", "texture" or "environment"
    file: str  # the absolute file it resolves to
    field: str  # what names it, e.g. "objects[0] ('box').mesh.path"; "" for the scene file
    size: int
    content_hash: str  # lower-case hex SHA-256, as the master's asset store keys it


@dataclasses.dataclass(frozen=True)
class CheckedScene:
    scene: scene_pb2.Scene  # with the render flags applied
    root: str  # the directory the scene's paths are relative to
    files: list  # SceneFile, the scene file first (when there is one), each file once
    frames: list  # the frame spec given, read as `--frames` reads it; [] without one
    adaptive: object = None  # farm_pb2.AdaptiveSampling with target_error, else None

    @property
    def assets(self):
        """The files a job takes as uploaded assets: all but the scene file itself."""
        return [f for f in self.files if f.role != "scene"]


def find_tessera_binary(explicit=None):
    """The `tessera` binary: `explicit`, else $TESSERA_BINARY, else `tessera` on PATH."""
    if explicit:
        candidate, source = os.fspath(explicit), "tessera_binary"
    elif os.environ.get("TESSERA_BINARY"):
        candidate, source = os.environ["TESSERA_BINARY"], "$TESSERA_BINARY"
    else:
        found = shutil.which("tessera")
        if not found:
            raise TesseraBinaryError(
                "no tessera binary: give tessera_binary=, set $TESSERA_BINARY or put `tessera` "
                "on PATH (the client reads scenes with it)")
        return found
    if not (os.path.isfile(candidate) and os.access(candidate, os.X_OK)):
        raise TesseraBinaryError(f"{source}: '{candidate}' is not an executable file")
    return candidate


def _flag_value(keyword, value):
    if keyword == "resolution":
        if isinstance(value, str):
            return value
        width, height = value
        return f"{width}x{height}"
    if keyword in ("look_from", "look_at", "up") and not isinstance(value, str):
        return ",".join(repr(float(v)) for v in value)
    if isinstance(value, float):
        return repr(value)  # the shortest text that reads back as the same double
    return str(value)


def _refusal(output):
    """The binary's message without its log prefix or CLI11's --help hint."""
    lines = [_LOG_PREFIX.sub("", line) for line in output.splitlines()]
    return "\n".join(line for line in lines
                     if line.strip() and line != "Run with --help for more information.")


def frames_flag(frames):
    if not isinstance(frames, str):
        raise TypeError(f"frames: expected a frame spec such as \"1-10x2\" (got {frames!r})")
    # One word, so that a spec starting with '-' is not taken for a flag; CLI11 would read "" in
    # "--frames=" as a missing value and take the next argument, so "" goes as a word of its own.
    return ["--frames=" + frames] if frames else ["--frames", ""]


def _unreadable(error):
    return TesseraBinaryError(f"tessera scene-files printed what this client cannot read "
                              f"({error}); is it the binary this package was built with?")


def run_scene_files(arguments, *, tessera_binary=None, stdin=None):
    """The JSON that `tessera scene-files ARGUMENTS` prints (ARGUMENTS ending in --json), `stdin`
    fed to it (else /dev/null). Raises SceneError with the binary's refusal, TesseraBinaryError
    without a binary or for output that is not JSON."""
    command = [find_tessera_binary(tessera_binary), "scene-files", *arguments]
    try:
        feed = {"input": stdin} if stdin is not None else {"stdin": subprocess.DEVNULL}
        run = subprocess.run(command, capture_output=True, text=True, timeout=_CHECK_SECONDS,
                             **feed)
    except (OSError, subprocess.TimeoutExpired) as error:
        raise TesseraBinaryError(f"{command[0]} scene-files: {error}") from None
    if run.returncode != 0:
        # The binary logs its refusal (spdlog) on stdout; CLI11 prints a bad flag on stderr.
        message = _refusal(run.stderr + "\n" + run.stdout) or f"exit status {run.returncode}"
        raise SceneError(message)
    try:
        return json.loads(run.stdout)
    except ValueError as error:
        raise _unreadable(error) from None


def check_scene(scene, *, root=None, frames=None, files=True, tessera_binary=None, **flags):
    """Reads `scene` with the renderer's code and lists the files it needs.

    scene: a scene file (.txtpb, .json or a bare .obj, which gets a camera framing it), or a
      scene_pb2.Scene whose files lie beneath `root` (default: the current directory).
    root: the directory the scene's paths are relative to (default: the scene file's).
    frames: a frame spec ("1-10x2,20") to read as `--frames` does.
    files: False reads the scene only (its files are elsewhere, e.g. on the master).
    flags: the render flags as keywords (RENDER_FLAG_KEYWORDS): quality, spp, integrator,
      max_depth, resolution ((w, h) or "WxH"), seed, tile_size, look_from, look_at, up
      ((x, y, z) or "X,Y,Z") and fov, applied as `tessera render`/`submit` apply them; and
      target_error and adaptive_max_spp, read as `submit` reads them into CheckedScene.adaptive.
    Raises SceneError with the renderer's message, TesseraBinaryError without a binary.
    """
    unknown = sorted(set(flags) - set(_RENDER_FLAGS))
    if unknown:
        raise TypeError(f"check_scene: unknown render flag(s) {', '.join(unknown)} (expected "
                        f"{', '.join(RENDER_FLAG_KEYWORDS)})")
    command = []
    stdin = None
    if isinstance(scene, scene_pb2.Scene):
        command.append("-")
        stdin = text_format.MessageToString(scene)
        root = os.getcwd() if root is None else root
    else:
        command.append(os.fspath(scene))
    if root is not None:
        command += ["--root", os.fspath(root)]
    if frames is not None:
        command += frames_flag(frames)
    for keyword, value in flags.items():
        if value is not None:
            command += [_RENDER_FLAGS[keyword], _flag_value(keyword, value)]
    command += ["--json"] + ([] if files else ["--no-files"])
    listing = run_scene_files(command, tessera_binary=tessera_binary, stdin=stdin)
    try:
        checked = scene_pb2.Scene()
        json_format.ParseDict(listing["scene"], checked)
        adaptive = None
        if listing["adaptive"] is not None:
            adaptive = json_format.ParseDict(listing["adaptive"], farm_pb2.AdaptiveSampling())
        return CheckedScene(checked, listing["root"],
                            [SceneFile(**entry) for entry in listing["files"]],
                            listing["frames"], adaptive)
    except (ValueError, KeyError, TypeError, json_format.ParseError) as error:
        raise _unreadable(error) from None


def load_scene(path, *, tessera_binary=None, **flags):
    """The scene in a file (.txtpb, .json or .obj) as `tessera submit` reads it, without checking
    the files it names."""
    return check_scene(path, files=False, tessera_binary=tessera_binary, **flags).scene


def scene_files(scene, root=None, *, tessera_binary=None):
    """The files `scene` needs besides itself (CheckedScene.assets)."""
    return check_scene(scene, root=root, tessera_binary=tessera_binary).assets
