#!/usr/bin/env python3
"""Just enough NIfTI-1 for the cohort workflow, standard library only: the grid of a header (for
memory estimates), and reading, block-averaging and writing a 3D volume (for the synthetic cohort
built from the mricron templates). Not a general reader: depvr reads the volumes; this reads
what depvr's own tests and Debian's templates hold (NIfTI-1, uint8/int16/float32, sform)."""
import array
import gzip
import struct
import sys

_TYPES = {2: ("B", 1), 4: ("h", 2), 16: ("f", 4), 512: ("H", 2), 8: ("i", 4), 64: ("d", 8)}


def _open(path):
    with open(path, "rb") as f:
        magic = f.read(2)
    return gzip.open(path, "rb") if magic == b"\x1f\x8b" else open(path, "rb")


def read_header(path):
    """{dim: (nx, ny, nz), datatype, spacing, vox_offset, srow (3x4), scl} of a NIfTI-1 file."""
    with _open(path) as f:
        h = f.read(348)
    if len(h) < 348:
        raise ValueError("%s: not a NIfTI-1 file (short header)" % path)
    endian = "<" if struct.unpack("<i", h[0:4])[0] == 348 else ">"
    if struct.unpack(endian + "i", h[0:4])[0] != 348:
        raise ValueError("%s: not a NIfTI-1 file" % path)
    dim = struct.unpack(endian + "8h", h[40:56])
    nd = max(1, min(dim[0], 7))
    shape = tuple(max(1, d) for d in dim[1:1 + nd]) + (1,) * (3 - min(nd, 3))
    return {
        "endian": endian,
        "dim": shape,
        "datatype": struct.unpack(endian + "h", h[70:72])[0],
        "spacing": struct.unpack(endian + "3f", h[80:92]),
        "vox_offset": int(struct.unpack(endian + "f", h[108:112])[0]),
        "scl": struct.unpack(endian + "2f", h[112:120]),
        "sform_code": struct.unpack(endian + "h", h[254:256])[0],
        "srow": [list(struct.unpack(endian + "4f", h[280 + 16 * r:296 + 16 * r])) for r in range(3)],
    }


def voxels(path):
    """Number of voxels (all frames) of a NIfTI file: what depvr holds as float is 4 bytes each."""
    n = 1
    for d in read_header(path)["dim"]:
        n *= d
    return n


def read_volume(path):
    """(header, array of the first 3D frame's values, x fastest), scaling applied."""
    h = read_header(path)
    code, size = _TYPES.get(h["datatype"], (None, 0))
    if code is None:
        raise ValueError("%s: NIfTI datatype %d not handled here" % (path, h["datatype"]))
    nx, ny, nz = h["dim"][:3]
    with _open(path) as f:
        raw = f.read(h["vox_offset"] + nx * ny * nz * size)[h["vox_offset"]:]
    values = array.array(code)
    values.frombytes(raw)
    if (h["endian"] == "<") != (sys.byteorder == "little"):
        values.byteswap()
    slope, inter = h["scl"]
    if slope not in (0.0, 1.0) or inter != 0.0:
        values = array.array("f", (v * slope + inter for v in values))
    return h, values


def block_mean(h, values, factor):
    """Mean over factor^3 blocks (the remainder of each axis dropped) and the new grid's srow."""
    nx, ny, nz = h["dim"][:3]
    mx, my, mz = nx // factor, ny // factor, nz // factor
    # Separable: sums along x, then y, then z (each pass a plain loop over rows).
    sx = array.array("d", bytes(8 * mx * ny * nz))
    for row in range(ny * nz):
        base = row * nx
        out = row * mx
        for i in range(mx):
            s = base + i * factor
            sx[out + i] = sum(values[s:s + factor])
    sy = array.array("d", bytes(8 * mx * my * nz))
    for z in range(nz):
        for j in range(my):
            o = (z * my + j) * mx
            for k in range(factor):
                r = (z * ny + j * factor + k) * mx
                for i in range(mx):
                    sy[o + i] += sx[r + i]
    out = array.array("f", bytes(4 * mx * my * mz))
    scale = 1.0 / factor ** 3
    plane = mx * my
    for z in range(mz):
        for k in range(factor):
            src = (z * factor + k) * plane
            dst = z * plane
            for i in range(plane):
                out[dst + i] += sy[src + i] * scale
    return (mx, my, mz), out, _scaled_srow(h, factor)


def block_centre(h, values, factor):
    """The value at each factor^3 block's centre voxel (labels: no averaging) and the new srow,
    the same grid as block_mean's (for an even factor the voxel read is the one before the
    block's centre, half an old voxel off)."""
    nx, ny, nz = h["dim"][:3]
    mx, my, mz = nx // factor, ny // factor, nz // factor
    c = (factor - 1) // 2
    out = array.array("f", bytes(4 * mx * my * mz))
    o = 0
    for z in range(mz):
        for y in range(my):
            base = ((z * factor + c) * ny + y * factor + c) * nx + c
            for x in range(mx):
                out[o] = values[base + x * factor]
                o += 1
    return (mx, my, mz), out, _scaled_srow(h, factor)


def _scaled_srow(h, factor):
    # The block's centre in voxel coordinates of the old grid.
    offset = (factor - 1) / 2.0
    srow = []
    for r in range(3):
        a = h["srow"][r]
        srow.append([a[0] * factor, a[1] * factor, a[2] * factor,
                     a[3] + offset * (a[0] + a[1] + a[2])])
    return srow


def write_float_volume(path, dim, values, srow):
    """A float32 NIfTI-1 (.nii or .nii.gz) with the sform (and qform code 0)."""
    h = bytearray(352)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, dim[0], dim[1], dim[2], 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, 16, 32)
    spacing = [sum(srow[r][a] ** 2 for r in range(3)) ** 0.5 for a in range(3)]
    struct.pack_into("<8f", h, 76, 1.0, spacing[0], spacing[1], spacing[2], 1, 1, 1, 1)
    struct.pack_into("<f", h, 108, 352.0)
    struct.pack_into("<2f", h, 112, 1.0, 0.0)
    h[123] = 2  # xyzt_units: mm
    struct.pack_into("<hh", h, 252, 0, 2)  # qform 0, sform 2 (aligned)
    for r in range(3):
        struct.pack_into("<4f", h, 280 + 16 * r, *srow[r])
    h[344:348] = b"n+1\x00"
    data = bytes(h) + values.tobytes() if sys.byteorder == "little" else None
    if data is None:
        swapped = array.array("f", values)
        swapped.byteswap()
        data = bytes(h) + swapped.tobytes()
    if path.endswith(".gz"):
        # mtime 0: the same bytes on every run.
        with open(path, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", mtime=0, filename="") as f:
            f.write(data)
    else:
        with open(path, "wb") as f:
            f.write(data)
