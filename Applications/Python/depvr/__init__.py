"""depvr: dependent rendering of a reference volume (MRI) and a dependent volume (PET).

The Python face of the depvr library (docs/python.md). Volumes are given as nibabel images,
paths, or ``(array, affine)`` pairs with nibabel's voxel-to-world affine (RAS+ mm); they are
converted exactly to ITK's LPS geometry (the first two rows of the affine negated; spacing the
column norms; oblique affines included). Every option of ``depvr render`` is a keyword argument
(dashes as underscores) with the command line's default, parsing and messages; a scene (a dict or
a ``--scene`` JSON file) is accepted too. The rendering is the library's own: the same filters,
the same bytes as the command line.

Conventions: world points returned in Python (``Result.termination``, ``pick``'s
``termination_point_ras_mm``, ``register``'s matrix) are RAS+ mm, as nibabel's; the sidecar
(``Result.sidecar``, ``Result.camera``) is the command line's JSON, in LPS mm, with ``*_ras``
entries added to ``camera``.
"""

import inspect
import json
import math
import numbers
import os
import struct
import tempfile
import zlib

import numpy as np

from . import _depvr

__version__ = _depvr.version
__all__ = ["render", "pick", "register", "slices", "read", "Result", "render_options"]

# nibabel's RAS+ world and ITK's LPS world differ by the sign of their first two axes.
_FLIP = np.diag([-1.0, -1.0, 1.0, 1.0])
# Axes of a rotation matrix are orthonormal to rounding; beyond this an affine has shear, which
# ITK's origin/spacing/direction geometry cannot hold.
_SHEAR_TOLERANCE = 1e-4

_TABLE = _depvr.render_options()
# Options with their own parameters (volumes, transform, scene) rather than keyword options.
_OWN_PARAMETERS = {"reference", "dependent", "transform", "scene", "progress"}


def render_options(command="render"):
    """The option table of ``depvr <command>``: one dict per option (name, kind, default, unit,
    help, commands), in the order of ``--help``."""
    return [dict(o) for o in _TABLE if command in o["commands"]]


def _keyword(name):
    return name.replace("-", "_")


# ----------------------------------------------------------------------------------------------
# Volumes


def _array_and_affine(volume, role):
    """(array, affine, name) of a nibabel image or an (array, affine) pair; None for a path."""
    if hasattr(volume, "affine") and hasattr(volume, "dataobj"):
        name = volume.get_filename() if hasattr(volume, "get_filename") else None
        return volume.dataobj, volume.affine, name or "(nibabel image)"
    if isinstance(volume, (tuple, list)) and len(volume) == 2:
        return volume[0], volume[1], "(array)"
    raise TypeError(
        "%s: expected a nibabel image, a path, or an (array, affine) pair, not %s" % (role, type(volume).__name__)
    )


def _itk_geometry(affine, role):
    """ITK's LPS origin, spacing and direction (row-major) of nibabel's RAS voxel-to-world affine."""
    affine = np.asarray(affine, dtype=np.float64)
    if affine.shape != (4, 4):
        raise ValueError("%s: the affine must be 4x4 (got shape %s)" % (role, affine.shape))
    if not np.all(np.isfinite(affine)):
        raise ValueError("%s: the affine has non-finite entries" % role)
    if not np.array_equal(affine[3], [0.0, 0.0, 0.0, 1.0]):
        raise ValueError("%s: the affine's last row must be 0 0 0 1 (got %s)" % (role, affine[3]))
    lps = _FLIP @ affine
    linear = lps[:3, :3]
    spacing = np.sqrt((linear * linear).sum(axis=0))
    if not np.all(spacing > 0.0) or not np.all(np.isfinite(spacing)):
        raise ValueError("%s: the affine is singular (a voxel axis of length %s mm)" % (role, spacing.min()))
    direction = linear / spacing
    gram = direction.T @ direction
    if not np.allclose(gram, np.eye(3), rtol=0.0, atol=_SHEAR_TOLERANCE):
        if abs(np.linalg.det(direction)) < 1e-6:
            raise ValueError("%s: the affine is singular (its voxel axes are not independent)" % role)
        raise ValueError(
            "%s: the affine has shear (voxel axes not orthogonal to within %g); depvr's geometry is "
            "origin, spacing and direction" % (role, _SHEAR_TOLERANCE)
        )
    return lps[:3, 3], spacing, direction


def _native_volume(volume, role, frame=0):
    """What the native module takes: a path (str), or (array, origin, spacing, direction) in LPS
    with a 3D float32 array whose first index varies fastest in memory (ITK's order). A float32
    array in either Fortran order (nibabel's) or C order (its transpose, with the affine's columns
    reversed) is not copied; any other array is converted once. Returns (native, name)."""
    if volume is None:
        return None, ""
    if isinstance(volume, (str, os.PathLike)):
        return os.fspath(volume), os.fspath(volume)
    data, affine, name = _array_and_affine(volume, role)
    shape = tuple(getattr(data, "shape", np.shape(data)))
    if len(shape) == 4:
        if not 0 <= frame < shape[3]:
            raise ValueError(
                "--%s-frame: frame %d is outside the %d frames of the %s" % (role, frame, shape[3], role)
            )
        data = data[..., frame]  # a nibabel proxy reads that frame only
    elif len(shape) != 3:
        raise ValueError("%s: a %dD array; depvr renders 3D volumes (or one frame of a 4D one)" % (role, len(shape)))
    array = np.asanyarray(data)
    if isinstance(array, np.ma.MaskedArray) or not isinstance(array, np.ndarray):
        array = np.asarray(array)
    if array.size == 0:
        raise ValueError("%s: the array is empty (shape %s)" % (role, array.shape))
    if not (np.issubdtype(array.dtype, np.number) or array.dtype == np.bool_) or np.iscomplexobj(array):
        raise ValueError("%s: voxels of type %s; depvr reads real numbers" % (role, array.dtype))
    origin, spacing, direction = _itk_geometry(affine, role)
    if array.flags.c_contiguous and not array.flags.f_contiguous:
        # Last index fastest: the transpose is the same memory with the first index fastest, and
        # voxel (i, j, k) of the transpose is voxel (k, j, i) of the array.
        array = array.T
        spacing = spacing[::-1]
        direction = direction[:, ::-1]
    array = np.asfortranarray(array, dtype=np.float32)  # no copy for Fortran-ordered float32
    return (array, [float(x) for x in origin], [float(x) for x in spacing], [float(x) for x in direction.ravel()]), name


def _native_transform(transform):
    """None, a path, or the 16 numbers of the LPS matrix of a 4x4 RAS matrix (reference point ->
    dependent point, as ``--transform``)."""
    if transform is None:
        return None
    if isinstance(transform, (str, os.PathLike)):
        return os.fspath(transform)
    m = np.asarray(transform, dtype=np.float64)
    if m.shape != (4, 4) or not np.all(np.isfinite(m)) or not np.array_equal(m[3], [0.0, 0.0, 0.0, 1.0]):
        raise ValueError("--transform: a matrix must be a finite 4x4 array with last row 0 0 0 1")
    return [float(x) for x in (_FLIP @ m @ _FLIP).ravel()]


# ----------------------------------------------------------------------------------------------
# Options


def _scene_value(name, value):
    """A keyword value as a scene's JSON value (the scene parser then reads it as --scene does)."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    if name == "size" and isinstance(value, (tuple, list)) and len(value) == 2:
        return "%dx%d" % (int(value[0]), int(value[1]))
    if isinstance(value, (tuple, list)):
        return [_scene_value(name + "[]", v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)  # "nan", "inf": the command line's parser reads them, its checks refuse them
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if value is None or isinstance(value, (str, bool, numbers.Integral, float)):
        return value
    raise TypeError("%s: a value of type %s" % (_keyword(name), type(value).__name__))


def _load_scene(scene):
    if scene is None:
        return {}, ""
    if isinstance(scene, dict):
        return dict(scene), ""
    path = os.fspath(scene)
    with open(path) as f:  # OSError when unreadable
        try:
            loaded = json.load(f)
        except ValueError as e:
            raise ValueError("%s: malformed JSON (%s)" % (path, e)) from None
    if not isinstance(loaded, dict):
        raise ValueError("%s: a scene must be a JSON object of option names" % path)
    return loaded, path


def _options_json(command, function, scene, options):
    names = {_keyword(o["name"]): o["name"] for o in _TABLE if command in o["commands"]}
    merged, scene_path = _load_scene(scene)
    for key, value in options.items():
        if key not in names or names[key] in _OWN_PARAMETERS:
            raise TypeError("%s() got an unexpected keyword argument '%s'" % (function, key))
        if value is not None:
            merged[names[key]] = value
    return json.dumps({k: _scene_value(k, v) for k, v in merged.items()}), scene_path


def _signature_and_doc(function, command, leading):
    parameters = list(leading)
    lines = []
    for o in _TABLE:
        if command not in o["commands"] or o["name"] in _OWN_PARAMETERS or o["name"] == "pixel":
            continue
        default = o["default"] if not o["required"] else None
        if o["kind"] == "text" and default == "":
            default = None
        if o["kind"] == "list":
            default = None
        parameters.append(inspect.Parameter(_keyword(o["name"]), inspect.Parameter.KEYWORD_ONLY, default=default))
        unit = " [%s]" % o["unit"] if o["unit"] else ""
        lines.append("    %s%s: %s (default %r)" % (_keyword(o["name"]), unit, o["help"], default))
    function.__signature__ = inspect.Signature(parameters)
    function.__doc__ = (function.__doc__ or "") + "\n    Options (as ``depvr %s --help``):\n\n" % command + "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------------------------
# Rendering


def _png(rgb):
    """PNG bytes of an H x W x 3 uint8 array (8-bit RGB, filter 0 on every row)."""
    rgb = np.ascontiguousarray(rgb, dtype=np.uint8)
    h, w, _ = rgb.shape
    raw = np.concatenate([np.zeros((h, 1), np.uint8), rgb.reshape(h, w * 3)], axis=1).tobytes()

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
        + chunk(b"IDAT", zlib.compress(raw, 6))
        + chunk(b"IEND", b"")
    )


class Result:
    """A render: the picture and the intermediate images as numpy arrays, the sidecar as a dict.

    ``picture`` (alias ``fused``): H x W x 3 uint8, the picture of the mode as ``depvr render``
    writes it (with the slices beside it under ``with_slices``). ``reference``, ``dependent``:
    H x W x 4 float32, premultiplied linear RGBA. ``depth``: H x W float32, mm along the ray to the
    reference's termination, NaN where none. ``termination``: H x W x 3 float32 world points in RAS+
    mm (``termination_lps`` as the command line writes them), NaN where none. Row 0 is the top of
    the picture. ``sidecar``: the JSON written beside the picture; ``camera``: its camera, with
    ``*_ras`` entries. ``save(path)`` writes what ``depvr render -o path`` writes.
    """

    def __init__(self, handle):
        self._handle = handle
        self._cache = {}

    def _get(self, key, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    @property
    def picture(self):
        return self._get("picture", self._handle.picture)

    fused = picture

    @property
    def reference(self):
        return self._get("reference", self._handle.reference)

    @property
    def dependent(self):
        return self._get("dependent", self._handle.dependent)

    @property
    def depth(self):
        return self._get("depth", self._handle.depth)

    @property
    def termination_lps(self):
        return self._get("termination_lps", self._handle.termination)

    @property
    def termination(self):
        def ras():
            points = self.termination_lps.copy()
            points[..., :2] *= -1.0
            return points

        return self._get("termination", ras)

    @property
    def sidecar(self):
        return json.loads(self._handle.sidecar())

    @property
    def camera(self):
        camera = self.sidecar["camera"]
        for key in ("direction", "up", "right", "center_lps_mm"):
            v = camera[key]
            camera[key.replace("_lps_mm", "") + ("_ras_mm" if key.endswith("mm") else "_ras")] = [-v[0], -v[1], v[2]]
        return camera

    def save(self, path, *, output_reference=None, output_dependent=None, output_depth=None, output_termination=None):
        """Writes the picture (and the intermediate images asked for) with their sidecars, as
        ``depvr render`` does; the paths are checked as the command line checks them."""
        self._handle.save(
            os.fspath(path),
            os.fspath(output_reference or ""),
            os.fspath(output_dependent or ""),
            os.fspath(output_depth or ""),
            os.fspath(output_termination or ""),
        )

    def _repr_png_(self):
        return _png(self.picture)

    def __repr__(self):
        h, w, _ = self.picture.shape
        return "<depvr.Result %dx%d mode=%s>" % (w, h, self.sidecar["parameters"]["mode"])


def _frame(options_json, key):
    try:
        return max(0, int(json.loads(options_json).get(key, 0)))
    except (TypeError, ValueError):
        return 0  # negative or not a whole number: the option parser says so in the command line's words


def _native_pair(reference, dependent, options_json):
    """The two volumes for the native module, 4D ones at the frame of the options (or scene)."""
    ref, ref_name = _native_volume(reference, "reference", _frame(options_json, "reference-frame"))
    dep, dep_name = _native_volume(dependent, "dependent", _frame(options_json, "dependent-frame"))
    return ref, ref_name, dep, dep_name


def render(reference, dependent=None, *, transform=None, scene=None, progress=None, **options):
    """Renders a reference volume (and a dependent one) as ``depvr render`` does; returns a Result.

    reference, dependent: nibabel images, paths, or (array, affine) pairs (affine: nibabel's RAS+
    voxel-to-world matrix). transform: a path to an ITK transform file, or a 4x4 RAS+ matrix
    mapping reference points to dependent points. scene: a dict or a JSON file of options, as
    ``--scene`` (keyword arguments override it). progress: a callable receiving the fraction done
    of the current pass (between pieces of the picture; Ctrl-C is checked there too), or True for
    the command line's ``--progress``. ``output=...`` (and ``output_reference=``, ...) also write
    the files, as the command line does. Bad options raise ValueError with the command line's
    message; unreadable files OSError.
    """
    callback = None
    if callable(progress):
        callback = progress
    elif progress is not None and not isinstance(progress, bool):
        raise TypeError("progress: a callable or a bool")
    text, scene_path = _options_json("render", "render", scene, options)
    if progress is True:  # the command line's --progress flag
        text = json.dumps(dict(json.loads(text), progress=True))
    ref, ref_name, dep, dep_name = _native_pair(reference, dependent, text)
    handle = _depvr.render(
        text, ref, ref_name, dep, dep_name, _native_transform(transform), scene_path, callback
    )
    return Result(handle)


def pick(reference, dependent=None, *, pixel, transform=None, scene=None, **options):
    """What the ray of one pixel meets, as ``depvr pick`` prints it (a dict): pixel=(u, v), 0,0 at
    the top left. Points of the command line's JSON are LPS mm; ``termination_point_ras_mm`` is
    added in RAS+."""
    options = dict(options)
    options["pixel"] = list(pixel) if not isinstance(pixel, str) else pixel
    text, scene_path = _options_json("pick", "pick", scene, options)
    ref, ref_name, dep, dep_name = _native_pair(reference, dependent, text)
    result = json.loads(_depvr.pick(text, ref, ref_name, dep, dep_name, _native_transform(transform), scene_path))
    p = result.get("termination_point_lps_mm")
    result["termination_point_ras_mm"] = None if p is None else [-p[0], -p[1], p[2]]
    return result


_signature_and_doc(
    render,
    "render",
    [
        inspect.Parameter("reference", inspect.Parameter.POSITIONAL_OR_KEYWORD),
        inspect.Parameter("dependent", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None),
        inspect.Parameter("transform", inspect.Parameter.KEYWORD_ONLY, default=None),
        inspect.Parameter("scene", inspect.Parameter.KEYWORD_ONLY, default=None),
        inspect.Parameter("progress", inspect.Parameter.KEYWORD_ONLY, default=None),
    ],
)
_signature_and_doc(
    pick,
    "pick",
    [
        inspect.Parameter("reference", inspect.Parameter.POSITIONAL_OR_KEYWORD),
        inspect.Parameter("dependent", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None),
        inspect.Parameter("pixel", inspect.Parameter.KEYWORD_ONLY),
        inspect.Parameter("transform", inspect.Parameter.KEYWORD_ONLY, default=None),
        inspect.Parameter("scene", inspect.Parameter.KEYWORD_ONLY, default=None),
    ],
)


# ----------------------------------------------------------------------------------------------
# Reading and registration


def read(path, *, frame=0, series=None, memory_limit="8G"):
    """Reads a volume with depvr's reader (NIfTI, Analyze, NRRD, MetaImage, DICOM directories):
    returns (array, affine, header) with the voxels as float32 (i, j, k) in Fortran order, the
    RAS+ voxel-to-world affine (nibabel's convention) and the header's facts as a dict."""
    if int(frame) < 0:
        raise ValueError("frame: must be a frame index, 0 or more (got %d)" % frame)
    array, origin, spacing, direction, header = _depvr.read(os.fspath(path), int(frame), series or "", str(memory_limit))
    lps = np.eye(4)
    lps[:3, :3] = np.asarray(direction).reshape(3, 3) * np.asarray(spacing)
    lps[:3, 3] = origin
    return array, _FLIP @ lps, header


def _ras_from_lps_matrix(m):
    return _FLIP @ np.asarray(m) @ _FLIP


def _command_arguments(tmp, volumes, transform, options):
    """A command's arguments: each volume as its path (in-memory ones written to temporary NRRD
    files, their frame taken here), the transform as its path (a matrix written to a temporary
    .tfm), then the options (``a_b=v`` as ``--a-b v``; lists joined by commas)."""
    args = []
    for option, role, volume in volumes:
        frame = int(options.get(role + "_frame") or 0)
        native, _ = _native_volume(volume, role, frame)
        if not isinstance(native, str):
            path = os.path.join(tmp, role + ".nrrd")
            _depvr.write_volume(native, path)
            options.pop(role + "_frame", None)
            native = path
        args += [option, native]
    native = _native_transform(transform)
    if native is not None:
        if not isinstance(native, str):
            path = os.path.join(tmp, "transform.tfm")
            _depvr.write_transform(native, path)
            native = path
        args += ["--transform", native]
    for key, value in options.items():
        if value is None or value is False:
            continue
        if value is True:
            args.append("--" + key.replace("_", "-"))
            continue
        if isinstance(value, (tuple, list, np.ndarray)):
            value = ",".join(repr(float(v)) if isinstance(v, float) else str(v) for v in value)
        args += ["--" + key.replace("_", "-"), os.fspath(value) if isinstance(value, os.PathLike) else str(value)]
    return args


def register(fixed, moving, *, output=None, **options):
    """Rigid Mattes-MI registration of ``moving`` (PET) to ``fixed`` (MRI), as ``depvr register``:
    returns the 4x4 RAS+ matrix mapping fixed points to moving points (what ``render(fixed, moving,
    transform=...)`` takes). output: also write the ITK transform file there (and its .json report
    beside it). Other keyword arguments are the command's options (``bins``, ``samples``, ``seed``,
    ``iterations``, ``shrink``, ``sigmas``, ``learning_rate``, ``threads``, ``resampled``, ...).
    In-memory volumes are passed to the command as temporary NRRD files. Its levels are reported
    on stderr; Ctrl-C is seen when it returns."""
    with tempfile.TemporaryDirectory(prefix="depvr-register-") as tmp:
        args = _command_arguments(tmp, [("--fixed", "fixed", fixed), ("--moving", "moving", moving)], None, options)
        out = os.fspath(output) if output is not None else os.path.join(tmp, "transform.tfm")
        _depvr.register(args + ["--output", out])
        return _ras_from_lps_matrix(_depvr.read_transform(out))


def slices(reference, dependent, *, transform=None, output=None, **options):
    """The 2D fused viewer, as ``depvr slices``: the axial, coronal and sagittal slices through a
    cursor, returned as an H x W x 3 uint8 panel. output: also write it (and its sidecar) there.
    Other keyword arguments are the command's options (``cursor`` in LPS mm as on the command
    line, ``display``, ``ref_window``, ``dep_window``, ``fusion``, ``spacing``, ...)."""
    with tempfile.TemporaryDirectory(prefix="depvr-slices-") as tmp:
        args = _command_arguments(
            tmp, [("--reference", "reference", reference), ("--dependent", "dependent", dependent)], transform, options
        )
        out = os.fspath(output) if output is not None else os.path.join(tmp, "slices.png")
        _depvr.slices(args + ["--output", out])
        return _depvr.read_picture(out)
