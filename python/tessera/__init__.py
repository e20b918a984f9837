"""Python client of the Tessera render farm: submit scenes (uploading their files), follow jobs,
fetch their frames, list jobs and workers, pause, resume and cancel.

    import tessera
    farm = tessera.Farm("127.0.0.1:7070", token=open("client.token").read().strip())
    job = farm.submit("scenes/motion-blur.txtpb", output="blur.exr", frames="1-2")
    for status in farm.watch(job):
        print(tessera.describe(status))
    farm.fetch(job, "frames/")

Scenes are read, and the files they need listed and hashed, by the `tessera` binary
(`tessera scene-files`; tessera.check_scene), found as tessera_binary=, $TESSERA_BINARY or on PATH.
The messages returned (JobStatus, WorkerStatus, ...) are those of proto/tessera/v1/farm.proto,
generated into tessera.v1 at build time.
"""

from tessera.errors import FarmError, FetchError, SceneError, TesseraBinaryError
from tessera.farm import Farm, FetchReport, UploadReport, describe
from tessera.frame_spec import parse_frame_spec
from tessera.scene_check import (CheckedScene, SceneFile, check_scene, find_tessera_binary,
                                 load_scene, scene_files)
from tessera.v1 import farm_pb2, scene_pb2

JobState = farm_pb2.JobState
WorkerState = farm_pb2.WorkerState

__all__ = [
    "CheckedScene",
    "Farm",
    "FarmError",
    "FetchError",
    "FetchReport",
    "JobState",
    "SceneError",
    "SceneFile",
    "TesseraBinaryError",
    "UploadReport",
    "WorkerState",
    "check_scene",
    "describe",
    "farm_pb2",
    "find_tessera_binary",
    "load_scene",
    "parse_frame_spec",
    "scene_files",
    "scene_pb2",
]
