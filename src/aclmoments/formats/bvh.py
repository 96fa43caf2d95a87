"""Reader for Biovision Hierarchy (BVH) motion files and their forward kinematics.

Conventions of the format, as read here:

- ``CHANNELS`` lists a joint's channels in the order their values appear in each motion line.
  The rotation channels compose in the listed order as intrinsic rotations:
  ``Zrotation Yrotation Xrotation`` means ``R_local = Rz(z) @ Ry(y) @ Rx(x)``. Angles are degrees.
- A joint's local translation is its ``OFFSET`` plus its position channels, if it has any (the
  root's position channels give its position in the file's world frame; most exporters write a
  zero root offset).
- World pose: ``R_j = R_parent @ R_local``, ``p_j = p_parent + R_parent @ t_local``.
- End sites are kept as joints without channels, named ``<parent>/end``.

The reader tolerates CRLF line endings, tabs and runs of white space, and is strict about
structure: a motion line with the wrong number of values, a wrong frame count, or a malformed
hierarchy raises :class:`BvhFormatError` with the file and the line number.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..conventions import elementary_rotation
from ..errors import InputError

ROTATION_CHANNELS = {"Xrotation": "x", "Yrotation": "y", "Zrotation": "z"}
POSITION_CHANNELS = {"Xposition": 0, "Yposition": 1, "Zposition": 2}


class BvhFormatError(InputError):
    """A BVH file that cannot be read; the message names the file and the line."""


@dataclass(frozen=True)
class BvhJoint:
    """One joint (or end site) of the hierarchy, in file units and axes."""

    name: str
    parent: int  # index into BvhMotion.joints, -1 for the root
    offset: np.ndarray  # (3,)
    channels: tuple[str, ...]
    channel_start: int  # column of the first channel in BvhMotion.frames

    @property
    def is_end_site(self) -> bool:
        return self.name.endswith("/end")


@dataclass(frozen=True)
class BvhMotion:
    """A parsed BVH file: hierarchy, frame time and the raw channel values (F, C)."""

    joints: tuple[BvhJoint, ...]
    frame_time_s: float
    frames: np.ndarray
    source: str
    #: File line (1-based) of motion frame 0; frame k is on line ``first_frame_line + k`` when
    #: the motion section has no blank lines (0: not known).
    first_frame_line: int = 0

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)

    def index(self, name: str) -> int:
        try:
            return self.joint_names.index(name)
        except ValueError:
            raise KeyError(f"{self.source}: no joint named {name!r} in the hierarchy") from None


def read_bvh(path: str | Path) -> BvhMotion:
    """Read a BVH file. Raises BvhFormatError (a ValueError) naming the file and line."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise BvhFormatError(f"{path}: cannot read the file ({exc.strerror})") from None
    if not raw.strip():
        raise BvhFormatError(f"{path}: the file is empty (0 bytes or only white space)")
    if _looks_binary(raw):
        raise BvhFormatError(
            f"{path}: the file is binary, not a BVH text file (it holds NUL or control bytes "
            "within its first 8 kB)"
        )
    try:
        text = raw.decode("utf-8", errors="strict")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    return parse_bvh(text, source=str(path))


def bvh_header_timing(path: str | Path) -> tuple[int, float] | None:
    """``(Frames, Frame Time)`` from a BVH file's MOTION header, reading no motion lines;
    None when the file has no readable header (the import reports why)."""
    frames = frame_time = None
    try:
        with open(path, encoding="latin-1") as fh:
            in_motion = False
            for line in fh:
                word = line.strip().lower()
                if word == "motion":
                    in_motion = True
                elif in_motion and word.startswith("frames:"):
                    frames = int(float(word.split(":", 1)[1]))
                elif in_motion and word.startswith("frame time:"):
                    frame_time = float(word.split(":", 1)[1])
                    break
    except (OSError, ValueError):
        return None
    if frames is None or frame_time is None or frames < 1 or not frame_time > 0:
        return None
    return frames, frame_time


def _looks_binary(raw: bytes) -> bool:
    """NUL bytes, or more than 5 % control bytes other than white space, in the first 8 kB."""
    head = raw[:8192]
    if b"\x00" in head:
        return True
    control = sum(1 for b in head if b < 32 and b not in (9, 10, 12, 13))
    return control > 0.05 * len(head)


def _tokens(lines: list[str], start: int, stop: int):
    for lineno in range(start, stop):
        for tok in lines[lineno].split():
            yield lineno + 1, tok


def parse_bvh(text: str, source: str = "<string>") -> BvhMotion:
    """Parse the text of a BVH file (see :func:`read_bvh`)."""
    lines = text.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    if not text.strip():
        raise BvhFormatError(f"{source}: the file is empty")
    first = next((i for i, line in enumerate(lines) if line.strip()), 0)
    if lines[first].strip().lstrip("\ufeff").upper() != "HIERARCHY":
        raise BvhFormatError(
            f"{source}: line {first + 1}: a BVH file starts with HIERARCHY, found "
            f"{lines[first].strip()[:40]!r}; is this a BVH file?"
        )
    motion_line = next(
        (i for i, line in enumerate(lines) if line.strip().upper() == "MOTION"), None
    )
    if motion_line is None:
        raise BvhFormatError(f"{source}: no MOTION section")
    joints, n_channels = _parse_hierarchy(lines, motion_line, source)
    frame_time, frames, first_line = _parse_motion(lines, motion_line, n_channels, source)
    return BvhMotion(tuple(joints), frame_time, frames, source, first_line)


def _parse_hierarchy(lines, motion_line, source):
    toks = list(_tokens(lines, 0, motion_line))
    pos = 0

    def fail(msg, lineno=None):
        where = f" line {lineno}" if lineno else ""
        raise BvhFormatError(f"{source}:{where}: {msg}")

    def take(expected=None):
        nonlocal pos
        if pos >= len(toks):
            fail(f"unexpected end of hierarchy (expected {expected or 'more'})", motion_line)
        lineno, tok = toks[pos]
        pos += 1
        if expected is not None and tok.upper() != expected.upper():
            fail(f"expected {expected!r}, found {tok!r}", lineno)
        return lineno, tok

    def take_float():
        lineno, tok = take()
        try:
            return float(tok)
        except ValueError:
            fail(f"expected a number, found {tok!r}", lineno)

    take("HIERARCHY")
    joints: list[BvhJoint] = []
    n_channels = 0

    def parse_joint(name, parent, lineno):
        nonlocal n_channels
        if name in (j.name for j in joints):
            fail(f"joint name {name!r} appears twice", lineno)
        take("{")
        take("OFFSET")
        offset = np.array([take_float() for _ in range(3)])
        lineno_ch, _ = take("CHANNELS")
        _, count_tok = take()
        try:
            count = int(count_tok)
        except ValueError:
            fail(f"channel count {count_tok!r} is not an integer", lineno_ch)
        channels = []
        for _ in range(count):
            lc, ch = take()
            if ch not in ROTATION_CHANNELS and ch not in POSITION_CHANNELS:
                fail(
                    f"joint {name!r} declares {count} channels but {ch!r} is not a channel "
                    "name (X/Y/Zrotation, X/Y/Zposition)",
                    lc,
                )
            channels.append(ch)
        if len(set(channels)) != len(channels):
            fail(f"joint {name!r} lists a channel twice: {channels}", lineno_ch)
        index = len(joints)
        joints.append(BvhJoint(name, parent, offset, tuple(channels), n_channels))
        n_channels += count
        while True:
            lineno, tok = take()
            key = tok.upper()
            if key == "}":
                return
            if key == "JOINT":
                lc, child = take()
                parse_joint(child, index, lc)
            elif key == "END":
                take("Site")
                take("{")
                take("OFFSET")
                end_offset = np.array([take_float() for _ in range(3)])
                take("}")
                joints.append(BvhJoint(f"{name}/end", index, end_offset, (), n_channels))
            else:
                fail(f"expected JOINT, End Site or '}}' in joint {name!r}, found {tok!r}", lineno)

    lineno, _ = take("ROOT")
    _, root = take()
    parse_joint(root, -1, lineno)
    if pos != len(toks):
        fail(f"unexpected {toks[pos][1]!r} after the root joint", toks[pos][0])
    return joints, n_channels


def _parse_motion(lines, motion_line, n_channels, source):
    i = motion_line + 1
    header = {}
    for key in ("frames:", "frame time:"):
        while i < len(lines) and not lines[i].strip():
            i += 1
        line = lines[i].strip() if i < len(lines) else ""
        if not line.lower().startswith(key):
            raise BvhFormatError(f"{source}: line {i + 1}: expected '{key}' , found {line!r}")
        value = line[len(key) :].strip()
        try:
            header[key] = float(value)
        except ValueError:
            raise BvhFormatError(
                f"{source}: line {i + 1}: {key} {value!r} is not a number"
            ) from None
        i += 1
    n_frames = header["frames:"]
    frame_time = header["frame time:"]
    if n_frames != int(n_frames) or n_frames < 1:
        raise BvhFormatError(f"{source}: line {motion_line + 2}: Frames must be a positive integer")
    if not frame_time > 0:
        raise BvhFormatError(f"{source}: line {motion_line + 3}: Frame Time must be positive")
    rows = []
    row_lines = []
    for lineno in range(i, len(lines)):
        parts = lines[lineno].split()
        if not parts:
            continue
        row_lines.append(lineno + 1)
        if len(parts) != n_channels:
            raise BvhFormatError(
                f"{source}: line {lineno + 1}: motion frame {len(rows)} has {len(parts)} values, "
                f"the hierarchy declares {n_channels} channels"
            )
        try:
            rows.append([float(p) for p in parts])
        except ValueError:
            column = next(k for k, p in enumerate(parts) if not _is_float(p))
            raise BvhFormatError(
                f"{source}: line {lineno + 1}: motion frame {len(rows)}, value {column + 1}: "
                f"{parts[column][:20]!r} is not a number"
            ) from None
    if len(rows) != int(n_frames):
        raise BvhFormatError(
            f"{source}: header says Frames: {int(n_frames)} but {len(rows)} motion lines follow"
        )
    frames = np.asarray(rows, dtype=float).reshape(len(rows), n_channels)
    if not np.all(np.isfinite(frames)):
        bad, column = (int(k) for k in np.argwhere(~np.isfinite(frames))[0])
        raise BvhFormatError(
            f"{source}: line {row_lines[bad]}: motion frame {bad}, value {column + 1} is "
            f"{frames[bad, column]} (not a finite number)"
        )
    contiguous = row_lines == list(range(row_lines[0], row_lines[0] + len(rows)))
    first_line = row_lines[0] if contiguous else 0
    return frame_time, frames, first_line


def _is_float(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def local_transforms(motion: BvhMotion) -> tuple[np.ndarray, np.ndarray]:
    """Local rotations (F, J, 3, 3) and translations (F, J, 3) of every joint, file units."""
    n_frames = motion.frames.shape[0]
    n_joints = len(motion.joints)
    rot = np.broadcast_to(np.eye(3), (n_frames, n_joints, 3, 3)).copy()
    trans = np.empty((n_frames, n_joints, 3))
    for j, joint in enumerate(motion.joints):
        trans[:, j] = joint.offset
        r = None
        for k, ch in enumerate(joint.channels):
            values = motion.frames[:, joint.channel_start + k]
            if ch in ROTATION_CHANNELS:
                e = elementary_rotation(ROTATION_CHANNELS[ch], np.deg2rad(values))
                r = e if r is None else r @ e
            else:
                trans[:, j, POSITION_CHANNELS[ch]] += values
        if r is not None:
            rot[:, j] = r
    return rot, trans


def forward_kinematics(motion: BvhMotion, rest: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """World positions (F, J, 3) and rotations (F, J, 3, 3) of every joint and end site.

    File units and axes. With ``rest=True`` every channel is taken as zero (the skeleton's rest
    pose given by the offsets alone) and F = 1.
    """
    if rest:
        n_joints = len(motion.joints)
        rot = np.broadcast_to(np.eye(3), (1, n_joints, 3, 3)).copy()
        trans = np.stack([j.offset for j in motion.joints])[None]
    else:
        rot, trans = local_transforms(motion)
    world_rot = np.empty_like(rot)
    world_pos = np.empty_like(trans)
    for j, joint in enumerate(motion.joints):
        if joint.parent < 0:
            world_rot[:, j] = rot[:, j]
            world_pos[:, j] = trans[:, j]
        else:
            p = joint.parent
            world_rot[:, j] = world_rot[:, p] @ rot[:, j]
            world_pos[:, j] = world_pos[:, p] + np.einsum(
                "fij,fj->fi", world_rot[:, p], trans[:, j]
            )
    return world_pos, world_rot
