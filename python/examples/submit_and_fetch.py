#!/usr/bin/python3
"""Submits a scene to a Tessera master, prints its progress and fetches its frames: the round
trip of `tessera submit SCENE --watch --fetch DIR` through the Python client.

    export TESSERA_CLIENT_TOKEN=...   # the master's client token
    PYTHONPATH=build/python python3 python/examples/submit_and_fetch.py \\
        --master 127.0.0.1:7070 scenes/motion-blur.txtpb --frames 0-3 --res 96x64 -o frames/
"""

import argparse
import sys

import tessera


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", help="scene file (.txtpb, .json or .obj)")
    parser.add_argument("--master", default="127.0.0.1:7070", help="master HOST:PORT")
    parser.add_argument("--tls-ca", help="PEM root certificate: connect with TLS")
    parser.add_argument("--frames", help="frame spec, e.g. 1-100x5 (default: the scene's)")
    parser.add_argument("--res", help="image size WxH (default: the scene's)")
    parser.add_argument("--spp", type=int, help="samples per pixel (default: the scene's)")
    parser.add_argument("--pattern", help="output pattern on the master (default: SCENE.exr)")
    parser.add_argument("-o", "--output", required=True, help="directory to fetch frames into")
    args = parser.parse_args()
    resolution = args.res  # "WxH", as --res reads it

    # The token comes from $TESSERA_CLIENT_TOKEN, as for the `tessera` command line.
    with tessera.Farm(args.master, tls_ca=args.tls_ca) as farm:
        uploaded = tessera.UploadReport()
        try:
            # The render flags are those of `tessera submit`, applied by the tessera binary.
            job = farm.submit(args.scene, frames=args.frames, resolution=resolution,
                              spp=args.spp, output=args.pattern, upload_report=uploaded)
        except (tessera.SceneError, tessera.FarmError, ValueError) as error:
            print(f"error: {error}", file=sys.stderr)
            return 2
        print(f"{job}: {uploaded.files} scene file(s), {uploaded.uploaded} uploaded")
        for status in farm.watch(job):
            print(tessera.describe(status), flush=True)
        if status.state != tessera.JobState.Value("JOB_DONE"):
            return 1
        report = farm.fetch(job, args.output)
        print(f"{len(report.fetched)} fetched, {len(report.skipped)} already present")
        for worker in farm.workers():
            print(f"worker {worker.hostname or worker.worker_id}: {worker.tiles_done} tiles")
    return 0


if __name__ == "__main__":
    sys.exit(main())
