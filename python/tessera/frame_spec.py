"""Frame specs ("1-100", "1-100x5", "1,5,9", "1-10,20-30x2") read by the `tessera` binary with
the parser `tessera submit --frames` uses (node/cli/frame_spec.cpp), so that a script and the
command line never disagree about which frames a spec names or why one is refused."""

from tessera.errors import TesseraBinaryError
from tessera.scene_check import frames_flag, run_scene_files


def parse_frame_spec(spec, *, tessera_binary=None):
    """The frames of `spec` in the order written, as `tessera submit --frames SPEC` reads them.
    Raises SceneError (a ValueError) with the binary's message, which names the part that cannot
    be read and what was expected; TesseraBinaryError without a binary."""
    listing = run_scene_files([*frames_flag(spec), "--json"], tessera_binary=tessera_binary)
    frames = listing.get("frames") if isinstance(listing, dict) else None
    if not isinstance(frames, list) or not all(type(frame) is int for frame in frames):
        raise TesseraBinaryError(f"tessera scene-files --frames printed {listing!r}, not a list "
                                 "of frames; is it the binary this package was built with?")
    return frames
