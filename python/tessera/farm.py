"""Farm: the job API of a Tessera master (proto/tessera/v1/farm.proto, JobService) as the
`tessera` command line uses it (node/cli/farm_client.cpp): submit a scene with its files uploaded
by content hash, follow it, fetch its frames verified by hash, list jobs and workers, pause,
resume, cancel and retry. Every failed call raises a FarmError (tessera.errors) carrying the gRPC
status and the master's message. The token is sent as call metadata and never printed."""

import dataclasses
import hashlib
import os
import threading
import time

import grpc

from tessera.errors import DeadlineExceededError, FetchError, from_rpc_error
from tessera.scene_check import RENDER_FLAG_KEYWORDS, check_scene
from tessera.v1 import farm_pb2, farm_pb2_grpc, scene_pb2

# As the C++ client: a scene up to the master's 64 MiB scene limit fits one SubmitJob, and
# files travel in 1 MiB chunks.
_MAX_MESSAGE_BYTES = (64 << 20) + (1 << 20)
_CHUNK_BYTES = 1 << 20
# Streams of files and the hashing of a submitted job's assets take longer than a status call.
_SUBMIT_SECONDS = 60
_STREAM_SECONDS = 600
_COMPRESSIONS = {
    "zip": farm_pb2.TILE_COMPRESSION_ZIP,
    "piz": farm_pb2.TILE_COMPRESSION_PIZ,
    "none": farm_pb2.TILE_COMPRESSION_NONE,
}
_FINAL_STATES = (farm_pb2.JOB_DONE, farm_pb2.JOB_FAILED, farm_pb2.JOB_CANCELLED)


@dataclasses.dataclass
class UploadReport:
    files: int = 0  # the scene needs
    uploaded: int = 0  # the master lacked
    bytes_uploaded: int = 0
    assets: list = dataclasses.field(default_factory=list)  # farm_pb2.AssetRef for the job


@dataclasses.dataclass
class FetchReport:
    fetched: list = dataclasses.field(default_factory=list)  # paths written
    skipped: list = dataclasses.field(default_factory=list)  # already present with the hash
    bytes_received: int = 0


def file_hash(path):
    """Lower-case hex SHA-256 of a file, and its size."""
    digest, size = hashlib.sha256(), 0
    with open(path, "rb") as stream:
        while chunk := stream.read(_CHUNK_BYTES):
            digest.update(chunk)
            size += len(chunk)
    return digest.hexdigest(), size


def describe(status):
    """One line for a JobStatus, as `tessera status` and `watch` print it (describeStatus in
    node/cli/farm_client.cpp): "j-3 'shot' RUNNING 120/480 tiles, 2/12 frames, ETA 31 s", with
    the adaptive sample passes, each radiosity solve still running, and the job's error."""
    line = (f"{status.job_id} '{status.name}' {farm_pb2.JobState.Name(status.state)[4:]} "
            f"{status.tiles_done}/{status.tiles_total} tiles, "
            f"{status.frames_done}/{status.frame_count} frames")
    if status.sample_passes > 0:
        line += f", {status.sample_passes_done}/{status.sample_passes} adaptive sample passes"
    # The ETA is the tile rate since the first lease, so a paused job's only grows.
    if status.eta_seconds > 0 and status.state != farm_pb2.JOB_PAUSED:
        line += f", ETA {status.eta_seconds:.0f} s"
    for solve in status.radiosity:
        if solve.done:
            continue
        line += (f"; radiosity (frames {solve.first_frame}-{solve.last_frame}): round "
                 f"{solve.rounds}, unshot {100.0 * solve.unshot_fraction:.3g}% (stops at "
                 f"{100.0 * solve.threshold:.3g}%)")
        if solve.rounds_left_estimate >= 0:
            line += f", ~{solve.rounds_left_estimate:.0f} rounds left"
    if status.error:
        line += ": " + status.error
    return line


def _local_path(directory, path):
    """Where an output the master names (relative to its output root) goes beneath `directory`."""
    parts = path.split("/")
    if not path or path.startswith("/") or ".." in parts:
        raise FetchError(f"path: the master named '{path}', which would leave {directory}")
    return os.path.join(directory, *parts)


class Farm:
    """A connection to one master.

    address: HOST:PORT of the master's job API.
    token: the client token (default: $TESSERA_CLIENT_TOKEN, as `tessera --token` reads it).
    tls_ca: a PEM root certificate file: connect with TLS, as `tessera --tls-ca`.
    timeout: seconds a call may take (a watch: may stay silent) before it fails, as `--timeout`.
    tessera_binary: the `tessera` binary that reads scenes for submit (tessera.scene_check;
      default: $TESSERA_BINARY, else `tessera` on PATH).
    """

    def __init__(self, address, token=None, *, tls_ca=None, timeout=30.0, tessera_binary=None):
        token = token if token is not None else os.environ.get("TESSERA_CLIENT_TOKEN", "")
        if not token:
            raise ValueError("token: empty (give the master's client token, or set "
                             "TESSERA_CLIENT_TOKEN)")
        if not timeout > 0:
            raise ValueError(f"timeout: must be > 0 seconds (got {timeout})")
        self.address = address
        self._tessera_binary = tessera_binary
        self._timeout = float(timeout)
        self._metadata = (("authorization", "Bearer " + token),)
        options = [("grpc.max_send_message_length", _MAX_MESSAGE_BYTES),
                   ("grpc.max_receive_message_length", _MAX_MESSAGE_BYTES)]
        if tls_ca:
            try:
                with open(tls_ca, "rb") as stream:
                    pem = stream.read()
            except OSError as error:
                raise ValueError(f"tls_ca: cannot read {tls_ca}: {error.strerror}") from None
            if b"-----BEGIN" not in pem:
                raise ValueError(f"tls_ca: {tls_ca} is not a PEM file")
            credentials = grpc.ssl_channel_credentials(root_certificates=pem)
            self._channel = grpc.secure_channel(address, credentials, options)
        else:
            self._channel = grpc.insecure_channel(address, options)
        self._stub = farm_pb2_grpc.JobServiceStub(self._channel)

    def __repr__(self):
        return f"Farm({self.address!r})"

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _call(self, name, request, timeout=None):
        try:
            return getattr(self._stub, name)(request, metadata=self._metadata,
                                             timeout=timeout or self._timeout)
        except grpc.RpcError as error:
            raise from_rpc_error(name, error) from None

    # Submitting.

    def upload_assets(self, scene, directory):
        """Uploads the files `scene` (a file or a scene_pb2.Scene) needs from `directory` that
        the master lacks (by content hash, in chunks); returns an UploadReport whose `assets`
        name them for the job."""
        checked = check_scene(scene, root=directory, tessera_binary=self._tessera_binary)
        return self._upload(checked.assets)

    def _upload(self, files):
        """Uploads the tessera.scene_check.SceneFile `files` the master lacks."""
        report = UploadReport(files=len(files))
        report.assets = [farm_pb2.AssetRef(path=f.path, content_hash=f.content_hash, size=f.size)
                         for f in files]
        if not files:
            return report
        missing = set(self._call("FindMissingAssets", farm_pb2.FindMissingAssetsRequest(
            content_hashes=[f.content_hash for f in files])).missing)
        for needed in files:
            if needed.content_hash not in missing:
                continue
            missing.discard(needed.content_hash)  # a file named twice goes up once
            self._call("UploadAsset", self._upload_messages(needed), _STREAM_SECONDS)
            report.uploaded += 1
            report.bytes_uploaded += needed.size
        return report

    @staticmethod
    def _upload_messages(needed):
        # Bytes changed since the listing hashed them do not match the hash: the master refuses.
        with open(needed.file, "rb") as stream:
            chunk = stream.read(_CHUNK_BYTES)
            yield farm_pb2.UploadAssetRequest(content_hash=needed.content_hash,
                                              total_bytes=needed.size, chunk=chunk)
            while chunk := stream.read(_CHUNK_BYTES):
                yield farm_pb2.UploadAssetRequest(chunk=chunk)

    def submit(self, scene, *, output=None, name=None, frames=None, fps=None, shutter_open=None,
               shutter_close=None, priority=1, max_attempts=0, compression="zip", preview=True,
               asset_root=None, scene_dir=None, upload_report=None, **render_flags):
        """Submits a job; returns its id.

        scene: a scene file (.txtpb, .json, or a bare .obj framed by a default camera), or a
          scene_pb2.Scene whose files lie beneath `scene_dir` (default: the current directory).
        output: output pattern relative to the master's output root ("shot.####.exr"; default:
          the scene file's name with ".exr").
        frames: a frame spec ("1-10x2,20") or an iterable of frame numbers; default: the
          scene's timeline.
        render_flags: the render flags of `tessera submit` as keywords, applied to the scene
          as the command line applies them: quality, spp, integrator, max_depth, resolution
          ((width, height)), seed, tile_size, look_from, look_at, up ((x, y, z)), fov; and
          target_error, adaptive_max_spp (farm-level adaptive sampling, JobSpec.adaptive).
        asset_root: take the scene's files from this directory on the master (relative to its
          asset root) instead of uploading them from the scene's directory.
        upload_report: an UploadReport to fill with what was uploaded.
        The other options are JobSpec's fields (farm.proto); None keeps the scene's value.

        The scene is read and its files listed and hashed by the `tessera` binary
        (tessera.scene_check) before the master is called: a scene the renderer refuses raises
        SceneError and nothing is uploaded.
        """
        unknown = sorted(set(render_flags) - set(RENDER_FLAG_KEYWORDS))
        if unknown:
            raise TypeError(f"submit: unknown keyword(s) {', '.join(unknown)}")
        if compression not in _COMPRESSIONS:
            raise ValueError(f"compression: expected zip, piz or none (got {compression!r})")
        if isinstance(scene, scene_pb2.Scene):
            root = os.fspath(scene_dir) if scene_dir is not None else os.getcwd()
            scene_name = name or "scene"
        else:
            scene = os.fspath(scene)
            root = os.fspath(scene_dir) if scene_dir is not None else None
            scene_name = os.path.basename(scene)
        checked = check_scene(scene, root=root, frames=frames if isinstance(frames, str) else None,
                              files=asset_root is None, tessera_binary=self._tessera_binary,
                              **render_flags)
        spec = farm_pb2.JobSpec(name=name or scene_name, priority=priority,
                                max_attempts=max_attempts, write_preview=preview)
        spec.scene.CopyFrom(checked.scene)
        spec.output_pattern = output or os.path.splitext(scene_name)[0] + ".exr"
        if frames is not None:
            spec.frames.extend(checked.frames if isinstance(frames, str) else frames)
        if checked.adaptive is not None:
            spec.adaptive.CopyFrom(checked.adaptive)
        for field, value in (("fps", fps), ("shutter_open", shutter_open),
                             ("shutter_close", shutter_close)):
            if value is not None:
                setattr(spec, field, value)
        spec.compression = _COMPRESSIONS[compression]
        if asset_root is not None:
            spec.asset_root = asset_root
        else:
            report = self._upload(checked.assets)
            spec.uploaded_assets.extend(report.assets)
            if upload_report is not None:
                for field in dataclasses.fields(report):
                    setattr(upload_report, field.name, getattr(report, field.name))
        response = self._call("SubmitJob", farm_pb2.SubmitJobRequest(spec=spec),
                              max(self._timeout, _SUBMIT_SECONDS))
        return response.job_id

    # Following and listing.

    def status(self, job):
        """The JobStatus of a job."""
        return self._call("GetJob", farm_pb2.GetJobRequest(job_id=job)).status

    def watch(self, job, interval=1.0):
        """Yields a JobStatus at every progress event (at most one per `interval` seconds, and
        whenever a frame finishes or the state changes); ends after the one with a final state
        (DONE, FAILED or CANCELLED). Raises DeadlineExceededError when the master falls silent for
        the timeout plus the interval."""
        request = farm_pb2.WatchJobRequest(job_id=job, min_interval_ms=int(interval * 1000))
        call = self._stub.WatchJob(request, metadata=self._metadata)
        silence = self._timeout + interval
        last_word = [time.monotonic()]
        finished, silent = threading.Event(), threading.Event()

        # The stream may last for hours, so it has no deadline; the watchdog ends a silent one.
        def watchdog():
            while not finished.wait(max(0.0, last_word[0] + silence - time.monotonic())):
                if time.monotonic() - last_word[0] >= silence:
                    silent.set()
                    call.cancel()
                    return

        thread = threading.Thread(target=watchdog, name="tessera-watchdog", daemon=True)
        thread.start()
        try:
            for event in call:
                last_word[0] = time.monotonic()
                yield event.status
                last_word[0] = time.monotonic()  # the caller's time is not the master's silence
        except grpc.RpcError as error:
            if silent.is_set():
                raise DeadlineExceededError("WatchJob", grpc.StatusCode.DEADLINE_EXCEEDED,
                                            f"no word from the master in {silence:.1f} s") from None
            raise from_rpc_error("WatchJob", error) from None
        finally:
            finished.set()
            call.cancel()
            thread.join()

    def wait(self, job, interval=1.0):
        """The job's final JobStatus, once it has one."""
        last = None
        for last in self.watch(job, interval):
            pass
        return last

    def jobs(self, include_finished=True):
        """Every job (with include_finished=False only the queued, running and paused ones), in
        submission order, fetched page by page."""
        request = farm_pb2.ListJobsRequest(include_finished=include_finished)
        jobs = []
        while True:
            response = self._call("ListJobs", request)
            jobs.extend(response.jobs)
            if not response.next_page_token:
                return jobs
            request.page_token = response.next_page_token

    def workers(self):
        """The WorkerStatus of every worker the master has heard from since it started."""
        return list(self._call("ListWorkers", farm_pb2.ListWorkersRequest()).workers)

    def tasks(self, job, frame=None, only_troubled=False):
        """The ListTasksResponse of a job: its tasks with attempts and stored errors."""
        request = farm_pb2.ListTasksRequest(job_id=job, only_troubled=only_troubled)
        if frame is not None:
            request.frame = frame
        return self._call("ListTasks", request)

    # Job control; every action is idempotent and returns the JobStatus after it.

    def pause(self, job):
        return self._call("PauseJob", farm_pb2.PauseJobRequest(job_id=job)).status

    def resume(self, job):
        return self._call("ResumeJob", farm_pb2.ResumeJobRequest(job_id=job)).status

    def cancel(self, job):
        return self._call("CancelJob", farm_pb2.CancelJobRequest(job_id=job)).status

    def retry(self, job):
        return self._call("RetryJob", farm_pb2.RetryJobRequest(job_id=job)).status

    def requeue(self, job, frame=None, tile=None, task_id=None):
        """Renders a frame (or with `tile` one tile of it, or one task by id) again, then
        assembles the frame again. Returns the RequeueResponse (status, tasks_requeued)."""
        request = farm_pb2.RequeueRequest(job_id=job)
        for field, value in (("frame", frame), ("tile", tile), ("task_id", task_id)):
            if value is not None:
                setattr(request, field, value)
        return self._call("Requeue", request)

    def set_priority(self, job, priority):
        request = farm_pb2.SetPriorityRequest(job_id=job, priority=priority)
        return self._call("SetPriority", request).status

    # Frames out.

    def outputs(self, job):
        """The OutputFile (path, size, content hash, kind, frame) of every finished frame and
        preview of a job."""
        return list(self._call("ListOutputs", farm_pb2.ListOutputsRequest(job_id=job)).files)

    def fetch(self, job, directory):
        """Copies the job's finished frames and previews into `directory` under their output
        paths, verified by SHA-256, as `tessera fetch` does. Resumable: a file already present
        with the right hash is skipped, and a partial download (NAME.part) continues where it
        stopped. Returns a FetchReport."""
        directory = os.fspath(directory)
        report = FetchReport()
        for output in self.outputs(job):
            target = _local_path(directory, output.path)
            if os.path.isfile(target) and os.path.getsize(target) == output.size and \
                    file_hash(target)[0] == output.content_hash:
                report.skipped.append(target)
                continue
            os.makedirs(os.path.dirname(target) or ".", exist_ok=True)
            part = target + ".part"
            # A partial download continues; one that does not hash right is fetched again
            # whole, once.
            for attempt in range(2):
                offset = os.path.getsize(part) if attempt == 0 and os.path.isfile(part) else 0
                if offset > output.size:
                    offset = 0
                report.bytes_received += self._fetch_file(job, output.path, offset, part)
                received = file_hash(part)[0]
                if received == output.content_hash:
                    break
                if attempt == 1:
                    raise FetchError(
                        f"{output.path}: content_hash: received {received} twice, the master "
                        f"listed {output.content_hash} (did the frame change meanwhile? fetch "
                        "again)")
            os.replace(part, target)
            report.fetched.append(target)
        return report

    def _fetch_file(self, job, path, offset, part):
        request = farm_pb2.FetchOutputRequest(job_id=job, path=path, offset=offset)
        received = 0
        with open(part, "ab" if offset > 0 else "wb") as stream:
            try:
                for message in self._stub.FetchOutput(
                        request, metadata=self._metadata,
                        timeout=max(self._timeout, _STREAM_SECONDS)):
                    stream.write(message.chunk)
                    received += len(message.chunk)
            except grpc.RpcError as error:
                raise from_rpc_error("FetchOutput", error) from None
        return received
