"""The Python client against a real master and worker on 127.0.0.1 (conftest.py): a scene with
an OBJ, its MTL, a texture and an environment map is submitted from a directory the master knows
nothing of, renders to DONE, and its frames come back byte-identical to what `tessera fetch`
fetches and to what `tessera submit` of the same scene renders; jobs, workers, job control,
a wrong token and bad input behave as the C++ client does."""

import hashlib
import os
import re
import shutil
import subprocess
import sys
import time
from concurrent import futures

import grpc
import pytest
from google.protobuf import text_format

import tessera
from tessera import errors
from tessera.v1 import farm_pb2, farm_pb2_grpc
from conftest import CLIENT_TOKEN

OBJ = """mtllib missing.mtl block.mtl
v -0.5 0 0
v 0.5 0 0
v 0.5 1 0
v -0.5 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
usemtl painted
f 1/1 2/2 3/3
f 1/1 3/3 4/4
"""
MTL = """# the texture's path is relative to the OBJ
newmtl painted
Kd 0.6 0.6 0.6
map_Kd -clamp on maps/sky.hdr
"""


def write_scene(directory, source_dir):
    """scenes/motion-blur.txtpb made tiny (48x32) plus a textured OBJ block and an environment
    map; the texture and the map are the same bytes under two paths."""
    scene = tessera.load_scene(os.path.join(source_dir, "scenes", "motion-blur.txtpb"))
    scene.camera.width, scene.camera.height = 48, 32
    scene.render.samples_per_pixel = 4
    block = scene.objects.add(name="block", material="post")
    block.mesh.path = "mesh/block.obj"
    scene.environment.map = "env/sky.hdr"
    scene.environment.intensity_scale = 0.3
    os.makedirs(os.path.join(directory, "mesh", "maps"))
    os.makedirs(os.path.join(directory, "env"))
    with open(os.path.join(directory, "mesh", "block.obj"), "w") as stream:
        stream.write(OBJ)
    with open(os.path.join(directory, "mesh", "block.mtl"), "w") as stream:
        stream.write(MTL)
    sky = os.path.join(source_dir, "scenes", "env_sky.hdr")
    shutil.copy(sky, os.path.join(directory, "mesh", "maps", "sky.hdr"))
    shutil.copy(sky, os.path.join(directory, "env", "sky.hdr"))
    path = os.path.join(directory, "scene.txtpb")
    with open(path, "w") as stream:
        stream.write(text_format.MessageToString(scene))
    return path


def sha256(path):
    with open(path, "rb") as stream:
        return hashlib.sha256(stream.read()).hexdigest()


def tree(directory):
    """{relative path: bytes} of every file beneath `directory`."""
    files = {}
    for parent, _, names in os.walk(directory):
        for name in names:
            with open(os.path.join(parent, name), "rb") as stream:
                files[os.path.relpath(os.path.join(parent, name), directory)] = stream.read()
    return files


@pytest.fixture
def farm(farm_processes):
    with tessera.Farm(farm_processes.address, CLIENT_TOKEN) as client:
        yield client


def test_scene_files_are_the_renderers_list(tmp_path, source_dir):
    scene_path = write_scene(str(tmp_path), source_dir)
    checked = tessera.check_scene(scene_path)
    assert {(f.role, f.path) for f in checked.files} == {
        ("scene", scene_path), ("obj", "mesh/block.obj"), ("mtl", "mesh/block.mtl"),
        ("texture", "mesh/maps/sky.hdr"), ("environment", "env/sky.hdr")}
    assert [f.path for f in tessera.scene_files(tessera.load_scene(scene_path), tmp_path)] == [
        "mesh/block.obj", "mesh/block.mtl", "mesh/maps/sky.hdr", "env/sky.hdr"]
    by_path = {f.path: f for f in checked.files}
    assert by_path["mesh/maps/sky.hdr"].field == \
        "objects[3] ('block').mesh 'mesh/block.obj' material 'painted'.map_kd"
    for f in checked.files:
        assert (f.size, f.content_hash) == (os.path.getsize(f.file), sha256(f.file))


def test_the_client_keeps_no_list_of_its_own(source_dir):
    """The scene files, MTL parsing and scene loading are the binary's: no Python port."""
    package = os.path.dirname(tessera.__file__)
    sources = "".join(open(os.path.join(package, name)).read()
                      for name in os.listdir(package) if name.endswith(".py"))
    assert not os.path.exists(os.path.join(source_dir, "python", "tessera", "scene_files.py"))
    for port in ("mtllib", "newmtl", "map_Kd", "text_format.Parse("):
        assert port not in sources, port


def write_tricky_mesh(directory):
    """An OBJ whose MTL libraries and maps use what tinyobjloader reads: several names on one
    `mtllib` line (the first that exists counts), an escaped space, texture options before a
    file name with a space, every map statement, a map before the first `newmtl` (dropped).
    Every file has its own bytes, so a file one list lacks cannot hide behind another's hash."""
    files = {
        "models/a.obj": "mtllib nothere.mtl lib\\ one.mtl\nmtllib second.mtl\n"
                        "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m1\nf 1 2 3\n",
        "models/lib one.mtl": "map_Kd ignored.png\nnewmtl m1\n"
                              "map_Kd -o 0 0 0 -bm 0.5 maps/kd file.png\n"
                              "map_bump -bm 2 maps/bump.png\n",
        "models/second.mtl": "newmtl m2\n  norm maps/n.png  \r\nbump maps/b2.png\n"
                             "map_Ns maps/ns.png\nmap_Ks ../models/maps/ks.png\n",
        "tex/spec.png": "",
    }
    for name in ("kd file", "bump", "n", "b2", "ns", "ks"):
        files[f"models/maps/{name}.png"] = ""
    for path, text in files.items():
        os.makedirs(os.path.dirname(os.path.join(directory, path)), exist_ok=True)
        with open(os.path.join(directory, path), "w", newline="") as stream:
            stream.write(text or f"bytes of {path}")
    scene = tessera.scene_pb2.Scene()
    scene.camera.width, scene.camera.height, scene.camera.fov_degrees = 8, 8, 40
    scene.camera.position.z = 3
    scene.materials.add(name="shiny", map_ks="tex/spec.png")
    scene.objects.add(name="a", material="shiny").mesh.path = "models/a.obj"
    path = os.path.join(directory, "tricky.txtpb")
    with open(path, "w") as stream:
        stream.write(text_format.MessageToString(scene))
    return path


def test_the_file_list_agrees_with_the_cli(farm, farm_processes, tmp_path):
    scene_path = write_tricky_mesh(str(tmp_path))
    scene = tessera.load_scene(scene_path)
    assert [f.path for f in tessera.scene_files(scene, str(tmp_path))] == [
        "models/a.obj", "models/lib one.mtl", "models/second.mtl", "models/maps/kd file.png",
        "models/maps/bump.png", "models/maps/ks.png", "models/maps/ns.png", "models/maps/b2.png",
        "models/maps/n.png", "tex/spec.png"]
    report = farm.upload_assets(scene, str(tmp_path))
    assert (report.files, report.uploaded) == (10, 10)
    # `tessera submit` lists the same files with the renderer's code and finds all on the master.
    submitted = farm_processes.tessera("submit", scene_path, "-o", "tricky/t.exr")
    assert submitted.returncode == 0, submitted.stderr
    assert "10 scene file(s): 0 uploaded" in submitted.stderr
    farm.cancel(submitted.stdout.strip())


def test_submit_renders_done_and_fetch_matches_the_cli(farm, farm_processes, tmp_path,
                                                       source_dir):
    scene = write_scene(str(tmp_path / "artist"), source_dir)
    uploaded = tessera.UploadReport()
    job = farm.submit(scene, output="py/blur.####.exr", frames="0-1", upload_report=uploaded)
    # Four files; the texture and the environment map are the same bytes, uploaded once.
    assert (uploaded.files, uploaded.uploaded) == (4, 3)
    assert uploaded.bytes_uploaded == sum(
        os.path.getsize(os.path.join(tmp_path, "artist", p))
        for p in ("mesh/block.obj", "mesh/block.mtl", "env/sky.hdr"))

    events = list(farm.watch(job, interval=0.2))
    final = events[-1]
    assert final.state == tessera.JobState.Value("JOB_DONE"), tessera.describe(final)
    assert (final.frames_done, final.frame_count) == (2, 2)
    assert final.tiles_done == final.tiles_total > 0
    assert all(e.state != tessera.JobState.Value("JOB_DONE") for e in events[:-1])
    assert [e.tiles_done for e in events] == sorted(e.tiles_done for e in events)

    report = farm.fetch(job, tmp_path / "python")
    outputs = farm.outputs(job)
    assert sorted(o.kind for o in outputs) == ["frame", "frame", "preview", "preview"]
    assert len(report.fetched) == 4 and not report.skipped
    for output in outputs:
        assert sha256(tmp_path / "python" / output.path) == output.content_hash
    cli = farm_processes.tessera("fetch", job, "-o", str(tmp_path / "cli"))
    assert cli.returncode == 0, cli.stderr
    fetched = tree(tmp_path / "python")
    assert set(fetched) == {"py/blur.0000.exr", "py/blur.0001.exr", "py/blur.0000.png",
                            "py/blur.0001.png"}
    assert fetched == tree(tmp_path / "cli")
    again = farm.fetch(job, tmp_path / "python")
    assert (len(again.fetched), len(again.skipped), again.bytes_received) == (0, 4, 0)

    # `tessera submit` of the same scene finds every file it needs already uploaded (the two
    # lists agree) and renders the same frames, bit for bit.
    submitted = farm_processes.tessera("submit", scene, "-o", "cli/blur.####.exr", "--frames",
                                       "0-1", "--watch", "--fetch", str(tmp_path / "cli-job"))
    assert submitted.returncode == 0, submitted.stdout + submitted.stderr
    assert "4 scene file(s): 0 uploaded" in submitted.stderr
    rendered_by_cli = tree(tmp_path / "cli-job")
    for frame in ("0000", "0001"):
        assert fetched[f"py/blur.{frame}.exr"] == rendered_by_cli[f"cli/blur.{frame}.exr"]

    listed = {status.job_id: status for status in farm.jobs()}
    assert listed[job].state == tessera.JobState.Value("JOB_DONE")
    assert listed[job].name == "scene.txtpb"
    assert job not in {status.job_id for status in farm.jobs(include_finished=False)}
    workers = farm.workers()
    assert len(workers) == 1
    assert workers[0].tiles_done >= final.tiles_total
    assert workers[0].hostname == os.uname().nodename
    assert workers[0].threads == 1


LAMP_OBJ = """mtllib lamp.mtl
v -1 0 0
v 1 0 0
v 1 1 0
v -1 1 0
v -1 2 -1
v 1 2 -1
v 1 2 1
v -1 2 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
usemtl painted
f 1/1 2/2 3/3
f 1/1 3/3 4/4
usemtl lamp
f 5 6 7
f 5 7 8
"""
LAMP_MTL = """newmtl painted
Kd 0.7 0.7 0.7
map_Kd maps/paint.hdr
newmtl lamp
Kd 0 0 0
Ke 4 4 4
"""
# Every render flag of `tessera submit`, as Farm.submit keywords and as the command line's flags.
LAMP_FLAGS = dict(quality="draft", spp=2, integrator="path", max_depth=3, resolution=(24, 16),
                  seed=7, tile_size=8, look_from=(0.25, 0.5, -3.5), look_at=(0, 0.75, 0),
                  up=(0, 1, 0.125), fov=35.5)
LAMP_ARGS = ["--quality", "draft", "--spp", "2", "--integrator", "path", "--max-depth", "3",
             "--res", "24x16", "--seed", "7", "--tile-size", "8", "--look-from", "0.25,0.5,-3.5",
             "--look-at", "0,0.75,0", "--up", "0,1,0.125", "--fov", "35.5"]


def write_lamp(directory, source_dir):
    """A bare OBJ scene: a textured quad under an emissive one; returns the OBJ's path."""
    os.makedirs(directory / "maps")
    (directory / "lamp.obj").write_text(LAMP_OBJ)
    (directory / "lamp.mtl").write_text(LAMP_MTL)
    shutil.copy(os.path.join(source_dir, "scenes", "env_sky.hdr"),
                directory / "maps" / "paint.hdr")
    return str(directory / "lamp.obj")


def test_a_bare_obj_with_render_flags_renders_as_tessera_submit_renders_it(
        farm, farm_processes, tmp_path, source_dir):
    obj = write_lamp(tmp_path / "lamp", source_dir)
    uploaded = tessera.UploadReport()
    job = farm.submit(obj, output="objpy/lamp.####.exr", frames="0-1x1", upload_report=uploaded,
                      **LAMP_FLAGS)
    assert uploaded.files == 3  # the OBJ, its MTL and its texture
    final = farm.wait(job, interval=0.2)
    assert final.state == tessera.JobState.Value("JOB_DONE"), tessera.describe(final)
    assert (final.frame_count, final.tiles_total) == (2, 2 * 3 * 2)  # 24x16 in 8-pixel tiles
    farm.fetch(job, tmp_path / "python")

    submitted = farm_processes.tessera("submit", obj, "-o", "objcli/lamp.####.exr", "--frames",
                                       "0-1x1", *LAMP_ARGS, "--watch", "--fetch",
                                       str(tmp_path / "cli"))
    assert submitted.returncode == 0, submitted.stdout + submitted.stderr
    assert "3 scene file(s): 0 uploaded" in submitted.stderr
    python_frames, cli_frames = tree(tmp_path / "python"), tree(tmp_path / "cli")
    assert sorted(python_frames) == ["objpy/lamp.0000.exr", "objpy/lamp.0000.png",
                                     "objpy/lamp.0001.exr", "objpy/lamp.0001.png"]
    for name, data in python_frames.items():
        assert data == cli_frames[name.replace("objpy/", "objcli/")], name

    # The flags matter: another camera position renders other bytes.
    moved = farm.submit(obj, output="objpy/moved.exr", frames="0", preview=False,
                        **dict(LAMP_FLAGS, look_from=(-0.5, 1.5, -3)))
    assert farm.wait(moved, interval=0.2).state == tessera.JobState.Value("JOB_DONE")
    farm.fetch(moved, tmp_path / "moved")
    assert (tmp_path / "moved" / "objpy" / "moved.exr").read_bytes() != \
        python_frames["objpy/lamp.0000.exr"]


def test_pause_resume_and_cancel(farm, tmp_path, source_dir):
    scene = tessera.load_scene(os.path.join(source_dir, "scenes", "motion-blur.txtpb"))
    job = farm.submit(scene, name="control", output="control/blur.exr", resolution=(96, 64),
                      tile_size=16, scene_dir=tmp_path)
    paused = farm.pause(job)
    assert paused.state == tessera.JobState.Value("JOB_PAUSED")
    assert farm.pause(job).state == tessera.JobState.Value("JOB_PAUSED")  # idempotent
    assert farm.status(job).state == tessera.JobState.Value("JOB_PAUSED")
    resumed = farm.resume(job)
    assert resumed.state in (tessera.JobState.Value("JOB_QUEUED"),
                             tessera.JobState.Value("JOB_RUNNING"))
    cancelled = farm.cancel(job)
    assert cancelled.state == tessera.JobState.Value("JOB_CANCELLED")
    assert farm.wait(job).state == tessera.JobState.Value("JOB_CANCELLED")
    assert farm.retry(job).state in (tessera.JobState.Value("JOB_QUEUED"),
                                     tessera.JobState.Value("JOB_RUNNING"))
    farm.cancel(job)


def test_a_wrong_token_is_refused_and_never_shown(farm_processes):
    wrong = "not-the-client-token-1234"
    with tessera.Farm(farm_processes.address, wrong) as client:
        assert wrong not in repr(client)
        with pytest.raises(errors.AuthenticationError) as refused:
            client.jobs()
    assert refused.value.call == "ListJobs"
    assert "wrong client token" in str(refused.value)
    assert wrong not in str(refused.value) and CLIENT_TOKEN not in str(refused.value)


def test_bad_input_names_the_file_or_field(farm, tmp_path, source_dir):
    missing = tmp_path / "nowhere" / "shot.txtpb"
    with pytest.raises(tessera.SceneError, match=f"{missing}: no such file"):
        farm.submit(missing)
    broken = tmp_path / "broken.txtpb"
    broken.write_text("camera {\n  width: wide\n}\n")
    with pytest.raises(tessera.SceneError, match=r"broken.txtpb: line 2, column 10"):
        farm.submit(broken)
    # A texture the scene names but the directory lacks: named by its scene field, nothing sent.
    scene = tessera.load_scene(os.path.join(source_dir, "scenes", "motion-blur.txtpb"))
    scene.materials[0].map_kd = "maps/floor.png"
    with pytest.raises(tessera.SceneError, match=r"materials\[0\] \('floor'\)\.map_kd: "
                                                 r"'maps/floor.png' not found"):
        farm.submit(scene, scene_dir=tmp_path)
    scene = tessera.load_scene(os.path.join(source_dir, "scenes", "motion-blur.txtpb"))
    scene.environment.map = "../outside.hdr"
    (tmp_path / "outside.hdr").write_bytes(b"x")
    os.makedirs(tmp_path / "inside")
    with pytest.raises(tessera.SceneError, match=r"environment.map: '../outside.hdr' is outside the root "):
        farm.submit(scene, scene_dir=tmp_path / "inside")
    # With asset_root the files are the master's: not looked for here, and the master, lacking
    # the texture too, refuses the job naming its field.
    scene = tessera.load_scene(os.path.join(source_dir, "scenes", "motion-blur.txtpb"))
    scene.materials[0].map_kd = "maps/floor.png"
    with pytest.raises(errors.InvalidArgumentError,
                       match=r"spec.scene.materials\[0\] \('floor'\)\.map_kd: "):
        farm.submit(scene, asset_root=".", scene_dir=tmp_path / "nowhere")
    # The master's refusal keeps its message, which names the field.
    with pytest.raises(errors.InvalidArgumentError, match="spec.output_pattern"):
        farm.submit(os.path.join(source_dir, "scenes", "motion-blur.txtpb"), output="shot.png")
    with pytest.raises(errors.NotFoundError):
        farm.status("j-999999")
    with pytest.raises(ValueError, match="--frames: frame spec part '3-1'"):
        farm.submit(os.path.join(source_dir, "scenes", "motion-blur.txtpb"), frames="1,3-1")
    with pytest.raises(ValueError, match=r"--res: expected WxH with sides in \[1, 65536\]"):
        farm.submit(os.path.join(source_dir, "scenes", "motion-blur.txtpb"), resolution=(0, 4))
    with pytest.raises(ValueError, match="--integrator: bogus not in"):
        farm.submit(os.path.join(source_dir, "scenes", "motion-blur.txtpb"), integrator="bogus")
    with pytest.raises(TypeError, match="unknown keyword.*samples"):
        farm.submit(os.path.join(source_dir, "scenes", "motion-blur.txtpb"), samples=4)


class CountingMaster(farm_pb2_grpc.JobServiceServicer):
    """Records every call; a scene refused locally must reach none of them."""

    def __init__(self):
        self.calls = []
        self.specs = []  # of SubmitJob

    def FindMissingAssets(self, request, context):
        self.calls.append("FindMissingAssets")
        return farm_pb2.FindMissingAssetsResponse(missing=request.content_hashes)

    def UploadAsset(self, request_iterator, context):
        self.calls.append("UploadAsset")
        for _ in request_iterator:
            pass
        return farm_pb2.UploadAssetResponse()

    def SubmitJob(self, request, context):
        self.calls.append("SubmitJob")
        self.specs.append(request.spec)
        return farm_pb2.SubmitJobResponse(job_id="j-1")


@pytest.fixture
def counting_master():
    server = grpc.server(futures.ThreadPoolExecutor(max_workers=2))
    master = CountingMaster()
    farm_pb2_grpc.add_JobServiceServicer_to_server(master, server)
    port = server.add_insecure_port("127.0.0.1:0")
    server.start()
    try:
        with tessera.Farm(f"127.0.0.1:{port}", "token") as farm:
            yield farm, master
    finally:
        server.stop(0)


def test_a_bad_scene_is_refused_before_a_byte_is_uploaded(counting_master, tmp_path, source_dir):
    farm, master = counting_master
    scene = write_scene(str(tmp_path), source_dir)

    def refused_by_both(message):
        with pytest.raises(tessera.SceneError, match=message):
            farm.submit(scene)
        cli = subprocess.run([os.environ["TESSERA_BINARY"], "submit", scene, "-o", "bad.exr",
                              "--master", farm.address], capture_output=True, text=True,
                             env=dict(os.environ, TESSERA_CLIENT_TOKEN="token"), timeout=60)
        assert cli.returncode != 0
        assert re.search(message, cli.stdout + cli.stderr), cli.stdout + cli.stderr
        assert master.calls == []

    # The MTL's texture missing: the renderer's message names the OBJ, the material and the file.
    os.remove(tmp_path / "mesh" / "maps" / "sky.hdr")
    refused_by_both(re.escape("objects[3] ('block').mesh 'mesh/block.obj' material "
                              "'painted'.map_kd: 'mesh/maps/sky.hdr' not found"))
    # A bad OBJ line: the file and the line.
    shutil.copy(tmp_path / "env" / "sky.hdr", tmp_path / "mesh" / "maps" / "sky.hdr")
    with open(tmp_path / "mesh" / "block.obj", "a") as stream:
        stream.write("f 1 2 x\n")
    refused_by_both(r"mesh/block.obj: cannot read OBJ: .* line 13\.")
    # Whole again, it goes up: the three distinct files, then the job.
    with open(tmp_path / "mesh" / "block.obj", "w") as stream:
        stream.write(OBJ)
    assert farm.submit(scene) == "j-1"
    assert master.calls == ["FindMissingAssets"] + ["UploadAsset"] * 3 + ["SubmitJob"]


def test_submit_sends_the_job_tessera_submit_sends(counting_master, tmp_path, source_dir):
    """Every flag the two share gives the same JobSpec, compared whole as the master gets it."""
    farm, master = counting_master
    obj = write_lamp(tmp_path / "lamp", source_dir)
    txtpb = write_scene(str(tmp_path / "shot"), source_dir)
    adaptive = dict(target_error=0.05, adaptive_max_spp=16)
    adaptive_args = ["--target-error", "0.05", "--adaptive-max-spp", "16"]
    cases = ((obj, dict(LAMP_FLAGS, **adaptive), LAMP_ARGS + adaptive_args),
             (txtpb, dict(resolution=(40, 20), quality="preview", fov=50.0),
              ["--res", "40x20", "--quality", "preview", "--fov", "50"]))
    for scene, keywords, flags in cases:
        master.specs.clear()
        farm.submit(scene, output="same/shot.####.exr", frames="0-4x2,7", priority=3,
                    **keywords)
        cli = subprocess.run([os.environ["TESSERA_BINARY"], "submit", scene, "-o",
                              "same/shot.####.exr", "--frames", "0-4x2,7", "--priority", "3",
                              *flags, "--master", farm.address], capture_output=True, text=True,
                             env=dict(os.environ, TESSERA_CLIENT_TOKEN="token"), timeout=60)
        assert cli.returncode == 0, cli.stdout + cli.stderr
        python_spec, cli_spec = master.specs
        assert python_spec == cli_spec, f"{python_spec}\n---\n{cli_spec}"
        assert list(python_spec.frames) == [0, 2, 4, 7]
        assert len(python_spec.uploaded_assets) == (3 if scene == obj else 4)
    assert (python_spec.scene.camera.width, python_spec.scene.camera.fov_degrees) == (40, 50)
    master.specs.clear()
    farm.submit(obj, output="a.exr", **adaptive)
    assert (master.specs[0].adaptive.target_error,
            master.specs[0].adaptive.max_samples_per_pixel) == (0.05, 16)


def test_the_binary_is_found_or_named(tmp_path, monkeypatch, source_dir):
    scene = os.path.join(source_dir, "scenes", "motion-blur.txtpb")
    binary = os.environ["TESSERA_BINARY"]
    assert tessera.find_tessera_binary() == binary
    assert tessera.find_tessera_binary(binary) == binary
    not_executable = tmp_path / "tessera"
    not_executable.write_text("#!/bin/sh\n")
    with pytest.raises(tessera.TesseraBinaryError, match="tessera_binary: '.*' is not an "
                                                         "executable file"):
        tessera.load_scene(scene, tessera_binary=not_executable)
    monkeypatch.setenv("TESSERA_BINARY", str(not_executable))
    with pytest.raises(tessera.TesseraBinaryError, match=r"\$TESSERA_BINARY: "):
        tessera.load_scene(scene)
    monkeypatch.delenv("TESSERA_BINARY")
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    with pytest.raises(tessera.FarmError, match="no tessera binary: give tessera_binary="):
        with tessera.Farm("127.0.0.1:1", "token") as farm:
            farm.submit(scene)
    # On PATH it is found.
    os.makedirs(tmp_path / "bin")
    os.symlink(binary, tmp_path / "bin" / "tessera")
    monkeypatch.setenv("PATH", str(tmp_path / "bin"))
    assert tessera.load_scene(scene).camera.width > 0


GOOD_SPECS = {
    "1-100": list(range(1, 101)),
    "1-100x5": list(range(1, 101, 5)),
    "1,5,9": [1, 5, 9],
    "1-10,20-30x2": list(range(1, 11)) + list(range(20, 31, 2)),
    " 3, 1 ,9": [3, 1, 9],  # the order written is the render order
    "-3--1": [-3, -2, -1],
    "2147483647": [2147483647],  # an int; the master's frame-number limit refuses it (below)
}
BAD_SPECS = {  # the part the message names
    "1-x": "'1-x'",
    "5-1": "'5-1'",
    "1,,2": "'1,,2' has an empty part at character 3",
    "2147483648": "'2147483648'",
    "1-10x0": "'1-10x0'",
    "1-5,3": "frame 3 is already named by '1-5'",
    "-x": "'-x'",
}


def cli_submit(farm, scene, spec):
    return subprocess.run([os.environ["TESSERA_BINARY"], "submit", scene, "-o", "f.####.exr",
                           "--frames", spec, "--master", farm.address], capture_output=True,
                          text=True, env=dict(os.environ, TESSERA_CLIENT_TOKEN="token"),
                          timeout=60)


def test_frame_specs_are_read_by_the_binary_as_tessera_submit_reads_them(counting_master,
                                                                          source_dir):
    """parse_frame_spec and Farm.submit(frames=) give the frames that `tessera submit --frames`
    sends, and refuse a bad spec with the message `tessera submit` prints, naming the part."""
    farm, master = counting_master
    scene = os.path.join(source_dir, "scenes", "motion-blur.txtpb")
    for spec, frames in GOOD_SPECS.items():
        assert tessera.parse_frame_spec(spec) == frames, spec
        master.specs.clear()
        assert cli_submit(farm, scene, spec).returncode == 0, spec
        farm.submit(scene, output="f.####.exr", frames=spec)
        assert [list(job.frames) for job in master.specs] == [frames, frames], spec
    master.calls.clear()
    for spec, part in BAD_SPECS.items():
        with pytest.raises(ValueError) as refused:  # tessera.SceneError
            tessera.parse_frame_spec(spec)
        message = str(refused.value)
        assert message.startswith("--frames: frame spec ") and part in message, message
        cli = cli_submit(farm, scene, spec)
        assert cli.returncode != 0, spec
        assert cli.stderr.splitlines()[0] == message, cli.stderr
        with pytest.raises(tessera.SceneError) as submitted:
            farm.submit(scene, output="f.####.exr", frames=spec)
        assert str(submitted.value) == message
    assert master.calls == []


def test_parse_frame_spec_asks_the_binary(monkeypatch, tmp_path):
    """No Python parser of its own: without the binary there is no answer."""
    binary = os.environ["TESSERA_BINARY"]
    monkeypatch.setenv("TESSERA_BINARY", str(tmp_path / "no-tessera"))
    with pytest.raises(tessera.TesseraBinaryError, match="no-tessera"):
        tessera.parse_frame_spec("1-10")
    assert tessera.parse_frame_spec("1-3", tessera_binary=binary) == [1, 2, 3]
    with pytest.raises(TypeError, match="frame spec"):
        tessera.parse_frame_spec([1, 2])
    # `submit --frames ""` renders the scene's timeline; as a spec to parse, "" is refused.
    with pytest.raises(tessera.SceneError, match=r"^--frames: frame spec is empty \(expected e"):
        tessera.parse_frame_spec("", tessera_binary=binary)


def test_a_frame_past_the_masters_limit_is_refused_by_the_master(farm, farm_processes, tmp_path,
                                                                 source_dir):
    """2147483647 reads as a frame; the master refuses it naming the field and its bound."""
    scene = os.path.join(source_dir, "scenes", "motion-blur.txtpb")
    with pytest.raises(errors.InvalidArgumentError, match=r"spec\.frames\[0\]: 2147483647 is "
                                                          r"outside \[-\d+, \d+\]"):
        farm.submit(scene, output="limit.####.exr", frames="2147483647")
    cli = farm_processes.tessera("submit", scene, "-o", "limit.####.exr", "--frames", "2147483647")
    assert cli.returncode != 0
    assert re.search(r"spec\.frames\[0\]: 2147483647 is outside", cli.stdout + cli.stderr)


def test_the_documented_example_runs(farm_processes, tmp_path, source_dir):
    example = os.path.join(source_dir, "python", "examples", "submit_and_fetch.py")
    scene = os.path.join(source_dir, "scenes", "motion-blur.txtpb")
    run = subprocess.run(
        [sys.executable, example, "--master", farm_processes.address, scene, "--frames", "3",
         "--res", "32x24", "--spp", "2", "--pattern", "example/blur.####.exr", "-o",
         str(tmp_path)],
        env=farm_processes.environment, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "DONE 1/1 tiles, 1/1 frames" in run.stdout
    assert "2 fetched, 0 already present" in run.stdout
    assert os.path.getsize(tmp_path / "example" / "blur.0003.exr") > 0
    assert CLIENT_TOKEN not in run.stdout + run.stderr


def test_fetch_resumes_a_partial_download_and_replaces_a_corrupt_one(farm, tmp_path, source_dir):
    job = farm.submit(os.path.join(source_dir, "scenes", "motion-blur.txtpb"),
                      output="resume/blur.exr", frames=[5], resolution=(40, 30), preview=False)
    assert farm.wait(job, interval=0.2).state == tessera.JobState.Value("JOB_DONE")
    (output,) = farm.outputs(job)
    whole = farm.fetch(job, tmp_path / "whole")
    assert whole.bytes_received == output.size
    frame = (tmp_path / "whole" / output.path).read_bytes()

    target = tmp_path / "partial" / output.path
    os.makedirs(target.parent)
    (target.parent / (target.name + ".part")).write_bytes(frame[:100])
    resumed = farm.fetch(job, tmp_path / "partial")
    assert resumed.bytes_received == output.size - 100  # only the rest was sent
    assert target.read_bytes() == frame
    assert not (target.parent / (target.name + ".part")).exists()

    # A partial download whose bytes are wrong hashes wrong once, and is fetched again whole.
    target = tmp_path / "corrupt" / output.path
    os.makedirs(target.parent)
    (target.parent / (target.name + ".part")).write_bytes(b"\0" * 100)
    repaired = farm.fetch(job, tmp_path / "corrupt")
    assert repaired.bytes_received == output.size - 100 + output.size
    assert target.read_bytes() == frame

    # A frame rendered again is fetched again only if its bytes changed: requeued, it renders
    # the same pixels, so the copy already here is kept.
    requeued = farm.requeue(job, frame=5)
    assert requeued.tasks_requeued == 2  # 40x30 in 32-pixel tiles
    assert farm.wait(job, interval=0.2).state == tessera.JobState.Value("JOB_DONE")
    again = farm.fetch(job, tmp_path / "whole")
    assert (len(again.fetched), len(again.skipped)) == (0, 1)


def test_tls_with_the_masters_certificate(tls_farm, tmp_path):
    farm_process, certificate = tls_farm
    with tessera.Farm(farm_process.address, CLIENT_TOKEN, tls_ca=certificate) as farm:
        assert farm.jobs() == [] and farm.workers() == []
    with tessera.Farm(farm_process.address, CLIENT_TOKEN, timeout=5) as plaintext:
        with pytest.raises(errors.UnavailableError):
            plaintext.jobs()
    not_pem = tmp_path / "not.pem"
    not_pem.write_text("hello")
    with pytest.raises(ValueError, match="tls_ca: .*not.pem is not a PEM file"):
        tessera.Farm(farm_process.address, CLIENT_TOKEN, tls_ca=not_pem)


class SilentMaster(farm_pb2_grpc.JobServiceServicer):
    """Sends one progress event, then nothing, as a master whose network went away would."""

    def WatchJob(self, request, context):
        yield farm_pb2.WatchJobResponse(status=farm_pb2.JobStatus(
            job_id=request.job_id, state=farm_pb2.JOB_RUNNING))
        while context.is_active():
            time.sleep(0.02)


def test_watch_gives_up_on_a_silent_master():
    server = grpc.server(futures.ThreadPoolExecutor(max_workers=2))
    farm_pb2_grpc.add_JobServiceServicer_to_server(SilentMaster(), server)
    port = server.add_insecure_port("127.0.0.1:0")
    server.start()
    try:
        with tessera.Farm(f"127.0.0.1:{port}", "token", timeout=0.5) as farm:
            events = []
            with pytest.raises(errors.DeadlineExceededError, match="no word from the master"):
                for status in farm.watch("j-1", interval=0.1):
                    events.append(status)
            assert [e.state for e in events] == [farm_pb2.JOB_RUNNING]
    finally:
        server.stop(0)


class StatusMaster(farm_pb2_grpc.JobServiceServicer):
    """Answers GetJob with the status it is given."""

    status = None

    def GetJob(self, request, context):
        return farm_pb2.GetJobResponse(status=self.status)


def test_describe_prints_the_line_tessera_status_prints():
    """Every part of the line: adaptive passes, the ETA (none while paused: it only grows then),
    radiosity solves still running, the error."""
    base = dict(job_id="j-7", name="shot.txtpb", tiles_total=480, tiles_done=120, frame_count=12,
                frames_done=2, eta_seconds=31.4)
    solving = farm_pb2.RadiositySolveStatus(first_frame=0, last_frame=11, rounds=3,
                                            unshot_fraction=0.01234, threshold=0.001,
                                            rounds_left_estimate=5.6)
    statuses = {
        "running": farm_pb2.JobStatus(state=farm_pb2.JOB_RUNNING, **base),
        "paused": farm_pb2.JobStatus(state=farm_pb2.JOB_PAUSED, **base),
        "adaptive": farm_pb2.JobStatus(state=farm_pb2.JOB_RUNNING, sample_passes=4,
                                       sample_passes_done=1, **base),
        "radiosity": farm_pb2.JobStatus(
            state=farm_pb2.JOB_RUNNING,
            radiosity=[solving, farm_pb2.RadiositySolveStatus(done=True, first_frame=12)],
            **base),
        "unknown rounds": farm_pb2.JobStatus(
            state=farm_pb2.JOB_QUEUED, radiosity=[farm_pb2.RadiositySolveStatus(
                rounds_left_estimate=-1, threshold=0.002)], **dict(base, eta_seconds=-1)),
        "failed": farm_pb2.JobStatus(state=farm_pb2.JOB_FAILED, error="task 4 failed 4 times",
                                     **base),
    }
    server = grpc.server(futures.ThreadPoolExecutor(max_workers=2))
    master = StatusMaster()
    farm_pb2_grpc.add_JobServiceServicer_to_server(master, server)
    port = server.add_insecure_port("127.0.0.1:0")
    server.start()
    lines = {}
    try:
        for case, status in statuses.items():
            master.status = status
            cli = subprocess.run([os.environ["TESSERA_BINARY"], "status", "j-7", "--master",
                                  f"127.0.0.1:{port}"], capture_output=True, text=True,
                                 env=dict(os.environ, TESSERA_CLIENT_TOKEN="token"), timeout=60)
            assert cli.returncode == 0, cli.stdout + cli.stderr
            lines[case] = tessera.describe(status)
            assert cli.stdout == lines[case] + "\n", case
    finally:
        server.stop(0)
    assert lines["running"] == "j-7 'shot.txtpb' RUNNING 120/480 tiles, 2/12 frames, ETA 31 s"
    assert lines["paused"] == "j-7 'shot.txtpb' PAUSED 120/480 tiles, 2/12 frames"
    assert "1/4 adaptive sample passes, ETA 31 s" in lines["adaptive"]
    assert lines["radiosity"].endswith(
        "; radiosity (frames 0-11): round 3, unshot 1.23% (stops at 0.1%), ~6 rounds left")
    assert lines["unknown rounds"].endswith("round 0, unshot 0% (stops at 0.2%)")
    assert lines["failed"].endswith(": task 4 failed 4 times")
