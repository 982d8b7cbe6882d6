"""Reading profile files safely and checking the points read from them (docs/files.md, "Wheel
and rail profile files"; docs/contact-geometry.md, "Profiles and their files"): the error every
refusal raises (``ProfileFileError``, naming the file, the line and the fault), the limits on
what is read, the file read only when it is a regular file (refused by kind before it is opened,
``regular_file``) of at most MAX_FILE_BYTES and MAX_LINES (``read_bytes``, ``read_lines``), a
field read as a finite number (``number``), and the points as read: every one finite and within
MAX_COORDINATE_MM of the origin, in order along the profile -- not running back along itself for
more than MAX_RETRACE_MM nor crossing itself in a loop larger than NOISE_MM (``check_points``).
The lowest of the profile modules: ``profiles.definition``, ``profiles.files``, ``profiles.shape``
and ``profiles.contact_geometry`` build on it.
"""

from __future__ import annotations

import math
import os
import stat
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ..arrays import BoolArray, FloatArray, IntArray

# Limits on what is read (docs/files.md, "Input limits"): a measured profile has some hundreds
# to a few thousand points; these leave room for some hundred thousand and keep a wrong or
# hostile file from taking the memory or the time of the machine.
MAX_FILE_BYTES = 20_000_000     # 20 MB: about 500 000 lines of a MiniProf file
MAX_POINTS = 200_000
MAX_LINES = MAX_POINTS + 50_000  # points, header and comment lines
#: every point of a wheel or rail profile lies within this of its file's origin [mm] (a rail
#: head is 72 mm wide and its file's origin near it; a wheel profile from its flange back is
#: 140 mm wide)
MAX_COORDINATE_MM = 200.0
#: the order of the points along the profile: a profile may run back along itself -- within
#: NOISE_MM of where it came from -- for at most MAX_RETRACE_MM (the measured Car7216_0001r.whl
#: folds back by 0.6 mm at its flange tip, 18 deg apart: 0.15 mm of it within 0.05 mm), and may
#: cross itself only in loops no larger than NOISE_MM
NOISE_MM = 0.05
MAX_RETRACE_MM = 0.2
#: the self-crossing check examines at most this many pairs of nearby runs of points on a level
#: of its tree (a profile in order has two or three per run)
MAX_SEGMENT_PAIRS = 2_000_000


class ProfileFileError(ValueError):
    """A profile file that cannot be read: ``str(err)`` names the file, the line and the fault."""

    def __init__(self, path: str | os.PathLike[str], message: str, line: int | None = None) -> None:
        self.path = str(path)
        self.line = line
        where = f"{self.path}: line {line}: " if line is not None else f"{self.path}: "
        super().__init__(where + message)


#: file types that are not read, by what os.stat says of them
_NOT_REGULAR = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                (stat.S_ISSOCK, "a socket"))


def _refuse_not_regular(p: Path, mode: int) -> None:
    for test, what in _NOT_REGULAR:
        if test(mode):
            raise ProfileFileError(p, f"is {what}, not a profile file")
    if not stat.S_ISREG(mode):
        raise ProfileFileError(p, "is not a regular file, not a profile file")


def regular_file(p: Path, missing_ok: bool = False) -> os.stat_result | None:
    """os.stat of a profile file (following links): a regular file of at most MAX_FILE_BYTES;
    anything else is refused by name before it is opened (a FIFO would block, a device never
    end; their st_size means nothing). ``missing_ok``: None for a file that does not exist."""
    try:
        st = os.stat(p)
    except (FileNotFoundError, NotADirectoryError):
        if missing_ok:
            return None
        raise ProfileFileError(p, "no such file") from None
    except OSError as exc:
        raise ProfileFileError(p, f"cannot read the file ({exc.strerror or type(exc).__name__})") from None
    _refuse_not_regular(p, st.st_mode)
    if st.st_size > MAX_FILE_BYTES:
        raise ProfileFileError(p, f"is {st.st_size / 1e6:.1f} MB; a profile file may be at most "
                               f"{MAX_FILE_BYTES / 1e6:g} MB")
    return st


def read_bytes(p: Path) -> bytes:
    """The bytes of a regular profile file, at most MAX_FILE_BYTES (checked before reading, and
    while reading: a file may grow)."""
    regular_file(p)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(p, flags)  # non-blocking: a FIFO put in its place meanwhile cannot hang us
    except FileNotFoundError:
        raise ProfileFileError(p, "no such file") from None
    except OSError as exc:
        raise ProfileFileError(p, f"cannot read the file ({exc.strerror or type(exc).__name__})") from None
    try:
        _refuse_not_regular(p, os.fstat(fd).st_mode)  # what was opened, not what was stat'ed
        with os.fdopen(fd, "rb") as f:
            fd = -1
            raw = f.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise ProfileFileError(p, f"cannot read the file ({exc.strerror or type(exc).__name__})") from None
    finally:
        if fd >= 0:
            os.close(fd)
    if len(raw) > MAX_FILE_BYTES:
        raise ProfileFileError(p, f"is more than {MAX_FILE_BYTES / 1e6:g} MB; a profile file may be at most "
                               f"{MAX_FILE_BYTES / 1e6:g} MB")
    return raw


def _read_text(p: Path) -> str:
    raw = read_bytes(p)
    if raw[:2] in (b"\xff\xfe", b"\xfe\xff"):  # UTF-16 with its byte-order mark (Windows editors)
        try:
            return raw.decode("utf-16")
        except UnicodeDecodeError:
            raise ProfileFileError(p, "is not valid UTF-16 text (it starts with a UTF-16 byte-order mark)") from None
    if b"\x00" in raw:
        raise ProfileFileError(p, "contains NUL bytes: not a text file")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        return raw.decode("latin-1")  # MiniProf writes Windows code pages (Chars=Win)


def read_lines(p: Path) -> list[str]:
    """The lines of a profile file (ended by LF, CR LF or CR), at most MAX_LINES."""
    text = _read_text(p).replace("\r\n", "\n").replace("\r", "\n")
    n = text.count("\n") + 1
    if n > MAX_LINES:
        raise ProfileFileError(p, f"has {n} lines; a profile file may have at most {MAX_LINES} "
                               f"({MAX_POINTS} points)")
    lines = text.split("\n")
    return lines[:-1] if lines and lines[-1] == "" else lines


def quote(text: str, limit: int = 60) -> str:
    """``text`` in quotes for a message, cut to ``limit`` characters."""
    return f"'{text}'" if len(text) <= limit else f"'{text[:limit - 3]}...'"


def number(p: str | os.PathLike[str], lineno: int, text: str, what: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise ProfileFileError(p, f"{quote(text)} is not a number ({what})", lineno) from None
    if not math.isfinite(v):
        raise ProfileFileError(p, f"{quote(text)} is not a finite number ({what})", lineno)
    return v


def check_points(p: str | os.PathLike[str], y: FloatArray, z: FloatArray, lines: npt.ArrayLike, conversion: str = "",
                  raw: tuple[FloatArray, FloatArray] | None = None) -> None:
    """The points of a profile as read (any axis directions), ``lines`` their line numbers and
    ``raw`` the file's two numbers of each (default y, z): every one finite and within
    MAX_COORDINATE_MM of the origin, and in order along the profile (``_check_order``).
    ``conversion`` says how the file's numbers became mm."""
    lines = np.asarray(lines)
    raw_y, raw_z = (y, z) if raw is None else raw
    how = f" after the conversion ({conversion})" if conversion else ""
    for axis, v in (("y", y), ("z", z)):
        bad = np.nonzero(~np.isfinite(v))[0]
        if bad.size:
            k = int(bad[0])
            raise ProfileFileError(p, f"the point ({raw_y[k]:.10g}, {raw_z[k]:.10g}) has no finite {axis} in mm{how}",
                                   int(lines[k]))
    far = np.nonzero(np.maximum(np.abs(y), np.abs(z)) > MAX_COORDINATE_MM)[0]
    if far.size:
        k = int(far[0])
        raise ProfileFileError(p, f"the point ({raw_y[k]:.10g}, {raw_z[k]:.10g}) lies at (y, z) = ({y[k]:.6g}, "
                               f"{z[k]:.6g}) mm{how}, outside +-{MAX_COORDINATE_MM:g} mm of the profile's origin: "
                               "not a point of a wheel or rail profile", int(lines[k]))
    _check_order(p, y, z, lines)


def _check_order(p: str | os.PathLike[str], y: FloatArray, z: FloatArray, lines: IntArray) -> None:
    """The points must run along the profile in order: it may not run back along itself (turn
    back at a point and run within NOISE_MM of the way it came) for more than MAX_RETRACE_MM,
    nor cross itself except in loops no larger than NOISE_MM (measurement noise). Two points
    swapped, or a point listed in the wrong place, do one or the other. Repeated points are
    skipped."""
    keep = np.ones(y.size, dtype=bool)
    keep[1:] = (np.diff(y) != 0.0) | (np.diff(z) != 0.0)
    y, z, lines = y[keep], z[keep], lines[keep]
    if y.size < 3:
        return
    dy, dz = np.diff(y), np.diff(z)
    length = np.hypot(dy, dz)
    # at each point: the turn between the segment in and the segment out; turning back by more
    # than 90 deg, the way out stays within NOISE_MM of the way in for NOISE_MM / sin(apex),
    # apex = 180 deg - turn, and runs back by that times -cos(turn) (at most the shorter segment)
    cos_turn = (dy[:-1] * dy[1:] + dz[:-1] * dz[1:]) / (length[:-1] * length[1:])
    sin_apex = np.abs(dy[:-1] * dz[1:] - dz[:-1] * dy[1:]) / (length[:-1] * length[1:])
    with np.errstate(divide="ignore"):
        close = np.where(sin_apex > 0.0, NOISE_MM / sin_apex, np.inf)
    back = np.minimum(np.minimum(length[:-1], length[1:]), close) * -cos_turn
    bad = np.nonzero((cos_turn < 0.0) & (back > MAX_RETRACE_MM))[0]
    if bad.size:
        k = int(bad[0]) + 1
        turn = math.degrees(math.acos(max(-1.0, float(cos_turn[k - 1]))))
        near = ", ".join(str(v) for v in sorted(int(v) for v in lines[k - 1:k + 2]))
        raise ProfileFileError(p, f"the profile turns back by {turn:.0f} deg here and runs {back[k - 1]:.2f} mm "
                               f"back along itself (lines {near}): its points are not in order along the profile",
                               int(lines[k]))
    crossing = _self_crossing(p, y, z)
    if crossing is not None:
        i, j = crossing
        a, b = sorted((int(lines[i]), int(lines[i + 1]))), sorted((int(lines[j]), int(lines[j + 1])))
        first, second = sorted((a, b))
        raise ProfileFileError(p, f"the profile crosses itself: its segment between lines {first[0]} and {first[1]} "
                               f"crosses the one between lines {second[0]} and {second[1]}; its points are not in "
                               "order along the profile", first[0])


_LEAF = 8            # segments per leaf of the self-crossing search's tree
_LEAF_BATCH = 20_000  # pairs of leaves whose segments are tested at once


def _self_crossing(p: str | os.PathLike[str], y: FloatArray, z: FloatArray) -> tuple[int, int] | None:
    """The first pair of segments (i, j), j > i + 1, that cross or touch and enclose a loop
    larger than NOISE_MM (the points i + 1 .. j spread more than that), None if there is none.

    A tree of bounding boxes over runs of consecutive segments (leaves of _LEAF segments, then
    pairs of runs): a profile in order is a curve, so a run's box overlaps few others. The tree
    is descended pairwise level by level, keeping the pairs of boxes that overlap; at the
    leaves every pair of their segments is tested (cross products for a proper crossing,
    point-to-segment distances for touching and overlapping). A profile needing more than
    MAX_SEGMENT_PAIRS pairs of boxes on a level is tangled beyond being in order."""
    ya, yb, za, zb = y[:-1], y[1:], z[:-1], z[1:]
    boxes = [(np.minimum(ya, yb), np.maximum(ya, yb), np.minimum(za, zb), np.maximum(za, zb))]
    while boxes[-1][0].size > 1:
        starts = np.arange(0, boxes[-1][0].size, _LEAF if len(boxes) == 1 else 2)
        lo_y, hi_y, lo_z, hi_z = boxes[-1]
        boxes.append((np.minimum.reduceat(lo_y, starts), np.maximum.reduceat(hi_y, starts),
                      np.minimum.reduceat(lo_z, starts), np.maximum.reduceat(hi_z, starts)))
    eps = 1e-9  # mm: segments this close touch

    def children(ca: IntArray, cb: IntArray, level: int) -> tuple[IntArray, IntArray]:
        """The pairs (first <= second) of the children of the box pairs (ca, cb) of ``level``
        whose boxes overlap."""
        fan = _LEAF if level == 1 else 2
        off = np.arange(fan)
        a = np.repeat(ca[:, None] * fan + off, fan, axis=1).ravel()
        b = np.tile(cb[:, None] * fan + off, (1, fan)).ravel()
        lo_y, hi_y, lo_z, hi_z = boxes[level - 1]
        n = lo_y.size
        keep = (a < n) & (b < n) & (a <= b)
        a, b = a[keep], b[keep]
        keep = ((lo_y[a] <= hi_y[b] + eps) & (lo_y[b] <= hi_y[a] + eps)
                & (lo_z[a] <= hi_z[b] + eps) & (lo_z[b] <= hi_z[a] + eps))
        return a[keep], b[keep]

    ca = cb = np.zeros(1, dtype=np.intp)
    for level in range(len(boxes) - 1, 1, -1):  # down to the pairs of leaves
        ca, cb = children(ca, cb, level)
        if ca.size > MAX_SEGMENT_PAIRS:
            raise ProfileFileError(p, "the profile's points are too tangled to be in order along the profile "
                                   f"({ca.size} pairs of nearby runs of points)")
    if len(boxes) == 1:
        return None
    for k in range(0, ca.size, _LEAF_BATCH):
        i, j = children(ca[k:k + _LEAF_BATCH], cb[k:k + _LEAF_BATCH], 1)
        far = j >= i + 2  # neighbours share a point
        i, j = i[far], j[far]
        hit = _segments_touch(ya[i], za[i], yb[i], zb[i], ya[j], za[j], yb[j], zb[j], eps)
        for i0, j0 in sorted(zip(i[hit].tolist(), j[hit].tolist(), strict=True)):
            if max(float(np.ptp(y[i0 + 1:j0 + 1])), float(np.ptp(z[i0 + 1:j0 + 1]))) > NOISE_MM:
                return i0, j0
    return None


def _segments_touch(ax: FloatArray, ay: FloatArray, bx: FloatArray, by: FloatArray, cx: FloatArray, cy: FloatArray,
                    dx: FloatArray, dy: FloatArray, eps: float) -> BoolArray:
    """Element-wise: do the segments AB and CD cross or come within eps of each other?"""
    def orient(px: FloatArray, py: FloatArray, qx: FloatArray, qy: FloatArray, rx: FloatArray, ry: FloatArray
               ) -> FloatArray:
        return (qx - px) * (ry - py) - (qy - py) * (rx - px)

    def dist(px: FloatArray, py: FloatArray, qx: FloatArray, qy: FloatArray, rx: FloatArray, ry: FloatArray
             ) -> FloatArray:  # from R to the segment PQ
        ux, uy = qx - px, qy - py
        t = np.clip(((rx - px) * ux + (ry - py) * uy) / (ux * ux + uy * uy), 0.0, 1.0)
        return np.hypot(px + t * ux - rx, py + t * uy - ry)

    o1, o2 = orient(ax, ay, bx, by, cx, cy), orient(ax, ay, bx, by, dx, dy)
    o3, o4 = orient(cx, cy, dx, dy, ax, ay), orient(cx, cy, dx, dy, bx, by)
    proper = (o1 * o2 < 0.0) & (o3 * o4 < 0.0)
    near = np.minimum(np.minimum(dist(ax, ay, bx, by, cx, cy), dist(ax, ay, bx, by, dx, dy)),
                      np.minimum(dist(cx, cy, dx, dy, ax, ay), dist(cx, cy, dx, dy, bx, by)))
    return proper | (near <= eps)


def is_number(text: str) -> bool:
    """The text of a cell or field is a finite number (a data line of a points file, not its header)."""
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False
