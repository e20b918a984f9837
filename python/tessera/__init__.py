"""Python client of the Tessera render farm: submit scenes (uploading their files), follow jobs,
fetch their frames, list jobs and workers, pause, resume and cancel.

    import tessera
    farm = tessera.Farm("127.0.0.1:7070", token=open("client.token").read().strip())
    job = farm.submit("scenes/motion-blur.txtpb", output="blur.exr", frames="1-2")
    for status in farm.watch(job):
        print(tessera.describe(status))
    farm.fetch(job, "frames/")

The messages returned (JobStatus, WorkerStatus, ...) are those of proto/tessera/v1/farm.proto,
generated into tessera.v1 at build time.
"""

from tessera.errors import FarmError, FetchError, SceneError
from tessera.farm import Farm, FetchReport, UploadReport, describe
from tessera.frame_spec import parse_frame_spec
from tessera.scene_files import SceneFile, load_scene, scene_files
from tessera.v1 import farm_pb2, scene_pb2

JobState = farm_pb2.JobState
WorkerState = farm_pb2.WorkerState

__all__ = [
    "Farm",
    "FarmError",
    "FetchError",
    "FetchReport",
    "JobState",
    "SceneError",
    "SceneFile",
    "UploadReport",
    "WorkerState",
    "describe",
    "farm_pb2",
    "load_scene",
    "parse_frame_spec",
    "scene_files",
    "scene_pb2",
]
