"""Frame specs as `tessera submit --frames` reads them (node/cli/frame_spec.cpp): "1-100",
"1-100x5", "1,5,9", "1-10,20-30x2"; numbers may be negative ("-3--1"). Frames come out in the
order written; a frame named twice is refused, since two tasks would write the same file."""

import re

_PART = re.compile(r"(-?\d+)(?:-(-?\d+)(?:[xX](-?\d+))?)?")
_INT_MIN, _INT_MAX = -(2**31), 2**31 - 1


def parse_frame_spec(spec, max_frames=100000):
    """The frames of `spec`; ValueError naming the part that cannot be read and what was
    expected."""
    if not spec.strip(" \t"):
        raise ValueError("frame spec is empty (expected e.g. 1-100, 1-100x5 or 1,5,9)")
    frames, part_of, start = [], {}, 0
    for raw in spec.split(","):
        part = raw.strip(" \t")
        if not part:
            raise ValueError(f"frame spec '{spec}' has an empty part at character {start + 1}")
        start += len(raw) + 1
        match = _PART.fullmatch(part)
        if not match:
            raise ValueError(f"frame spec part '{part}': expected N, A-B or A-BxS")
        first = int(match[1])
        last = int(match[2]) if match[2] is not None else first
        step = int(match[3]) if match[3] is not None else 1
        if not all(_INT_MIN <= value <= _INT_MAX for value in (first, last, step)):
            raise ValueError(f"frame spec part '{part}': a number is out of range")
        if step < 1:
            raise ValueError(f"frame spec part '{part}': the step must be at least 1")
        if last < first:
            raise ValueError(
                f"frame spec part '{part}': the last frame {last} is before the first {first}")
        if len(frames) + (last - first) // step + 1 > max_frames:
            raise ValueError(f"frame spec part '{part}': the spec names more than {max_frames} "
                             "frames")
        for frame in range(first, last + 1, step):
            if frame in part_of:
                raise ValueError(f"frame spec part '{part}': frame {frame} is already named by "
                                 f"'{part_of[frame]}'")
            part_of[frame] = part
            frames.append(frame)
    return frames
