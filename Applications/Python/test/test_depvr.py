"""The Python package depvr against the depvr executable (issue 23).

Expectations come from the command line (the same file through `depvr render`, `pick`, `register`),
from nibabel (the geometry of the files) and from geometry (a flipped or transposed array with the
matching affine is the same volume in the world); a small PNG decoder written here reads the
command line's pictures. Inputs: the pots phantom at 32^3 (`depvr phantom pots --size 32`).
"""

import gc
import json
import os
import re
import signal
import struct
import subprocess
import sys
import tracemalloc
import zlib

import nibabel as nib
import numpy as np
import pytest

import depvr

EXE = os.environ.get("DEPVR_EXECUTABLE", "depvr")
# A small picture that still has many pieces per pass (32 per thread, at most one per row).
VIEW = dict(size=(72, 64), azimuth=30.0, elevation=20.0, threads=2)
VIEW_ARGS = ["--size", "72x64", "--azimuth", "30", "--elevation", "20", "--threads", "2"]


def run_cli(*args, check=True):
    p = subprocess.run([EXE, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError("depvr %s failed: %s" % (" ".join(args), p.stderr))
    return p


def decode_png(data):
    """8-bit RGB/RGBA/grey PNG -> H x W x C uint8 (independent of depvr: zlib and the five filters)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    w, h, depth, color, _, _, interlace = header
    assert depth == 8 and interlace == 0
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[color]
    raw = zlib.decompress(idat)
    stride = w * channels
    out = np.zeros((h, stride), np.int32)
    prev = np.zeros(stride, np.int32)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1).astype(np.int32)
        cur = np.zeros(stride, np.int32)
        for x in range(stride):
            a = cur[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if f == 0:
                p = 0
            elif f == 1:
                p = a
            elif f == 2:
                p = b
            elif f == 3:
                p = (a + b) // 2
            else:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            cur[x] = (line[x] + p) & 0xFF
        out[y] = cur
        prev = cur
    return out.reshape(h, w, channels).astype(np.uint8)


@pytest.fixture(scope="session")
def pots(tmp_path_factory):
    d = tmp_path_factory.mktemp("pots")
    run_cli("phantom", "pots", "-o", str(d), "--size", "32", "--threads", "2")
    return str(d / "reference.nii.gz"), str(d / "dependent.nii.gz")


@pytest.fixture(scope="session")
def cli_render(pots, tmp_path_factory):
    d = tmp_path_factory.mktemp("cli")
    out = str(d / "cli.png")
    run_cli("render", "-r", pots[0], "-d", pots[1], "-o", out, *VIEW_ARGS, "--output-termination", str(d / "t.nrrd"))
    with open(out, "rb") as f:
        png = f.read()
    with open(str(d / "cli.json")) as f:
        sidecar = json.load(f)
    return png, sidecar


def test_nibabel_images_render_to_the_command_lines_bytes(pots, cli_render, tmp_path):
    result = depvr.render(nib.load(pots[0]), nib.load(pots[1]), **VIEW)
    out = str(tmp_path / "py.png")
    result.save(out)
    with open(out, "rb") as f:
        assert f.read() == cli_render[0]
    assert result.picture.shape == (64, 72, 3) and result.picture.dtype == np.uint8
    assert np.array_equal(result.fused, decode_png(cli_render[0]))
    assert result.picture.max() > 0  # the pots are in the picture
    with open(str(tmp_path / "py.json")) as f:
        written = json.load(f)
    assert written.keys() == cli_render[1].keys()


def test_sidecar_and_camera_are_the_command_lines(pots, cli_render):
    result = depvr.render(pots[0], pots[1], **VIEW)
    cli = cli_render[1]
    assert result.sidecar["parameters"] == cli["parameters"]
    assert result.sidecar["camera"] == cli["camera"]
    assert result.sidecar["inputs"]["reference"] == cli["inputs"]["reference"]
    camera = result.camera
    assert camera["center_ras_mm"] == [-cli["camera"]["center_lps_mm"][0], -cli["camera"]["center_lps_mm"][1],
                                       cli["camera"]["center_lps_mm"][2]]


def test_paths_arrays_and_images_give_one_picture(pots):
    images = [nib.load(p) for p in pots]
    by_path = depvr.render(pots[0], pots[1], **VIEW).picture
    arrays = [(np.asanyarray(i.dataobj), i.affine) for i in images]
    assert np.array_equal(depvr.render(arrays[0], arrays[1], **VIEW).picture, by_path)
    # Another dtype is converted once, to the same float32 values.
    as_double = [(a.astype(np.float64), f) for a, f in arrays]
    assert np.array_equal(depvr.render(as_double[0], as_double[1], **VIEW).picture, by_path)


def world_equivalent(array, affine, permutation, flips):
    """The same volume stored with its axes permuted and some reversed, and the affine that keeps
    every voxel at its world point."""
    a, m = array, affine.copy()
    for axis in flips:
        a = np.flip(a, axis)
        step = np.eye(4)
        step[axis, axis] = -1.0
        step[axis, 3] = array.shape[axis] - 1
        m = m @ step
    a = np.transpose(a, permutation)
    perm = np.eye(4)[:, list(permutation) + [3]]
    return np.ascontiguousarray(a), m @ perm


@pytest.mark.parametrize("permutation,flips", [((2, 1, 0), ()), ((1, 0, 2), (0,)), ((0, 1, 2), (0, 1, 2))])
def test_reordered_array_with_matching_affine_gives_the_same_picture(pots, permutation, flips):
    images = [nib.load(p) for p in pots]
    original = depvr.render(images[0], images[1], **VIEW).picture.astype(int)
    pairs = [world_equivalent(np.asanyarray(i.dataobj), i.affine, permutation, flips) for i in images]
    moved = depvr.render(pairs[0], pairs[1], **VIEW).picture.astype(int)
    # The same voxels at the same world points: the same picture (measured: to the bit).
    assert np.array_equal(moved, original), np.abs(moved - original).max()


def test_c_ordered_float32_arrays_are_not_copied():
    a = np.zeros((5, 6, 7), np.float32)
    affine = np.diag([2.0, 3.0, 4.0, 1.0])
    native, _ = depvr._native_volume((a, affine), "reference")
    assert np.shares_memory(native[0], a) and native[0].shape == (7, 6, 5)
    assert native[2] == [4.0, 3.0, 2.0]  # spacing follows the reversed axes
    f = np.asfortranarray(a)
    native, _ = depvr._native_volume((f, affine), "reference")
    assert np.shares_memory(native[0], f) and native[0].shape == (5, 6, 7)
    native, _ = depvr._native_volume((a.astype(np.int16), affine), "reference")
    assert native[0].dtype == np.float32 and native[0].flags.f_contiguous


def test_ras_affine_becomes_lps_geometry_exactly():
    rotation = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    affine = np.eye(4)
    affine[:3, :3] = rotation * [1.5, 2.0, 3.0]
    affine[:3, 3] = [10.0, -20.0, 30.0]
    native, _ = depvr._native_volume((np.zeros((4, 4, 4), np.float32, order="F"), affine), "reference")
    _, origin, spacing, direction = native
    assert origin == [-10.0, 20.0, 30.0]
    assert spacing == [1.5, 2.0, 3.0]
    assert direction == [0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0]


def oblique_copy(path, out):
    img = nib.load(path)
    ax, az = np.radians(10.0), np.radians(25.0)
    rx = np.array([[1, 0, 0], [0, np.cos(ax), -np.sin(ax)], [0, np.sin(ax), np.cos(ax)]])
    rz = np.array([[np.cos(az), -np.sin(az), 0], [np.sin(az), np.cos(az), 0], [0, 0, 1]])
    affine = img.affine.copy()
    affine[:3, :3] = rz @ rx @ affine[:3, :3]
    oblique = nib.Nifti1Image(np.asanyarray(img.dataobj), affine)
    oblique.set_sform(affine, code=1)
    oblique.set_qform(affine, code=1)
    nib.save(oblique, out)
    return out


def test_oblique_nibabel_image_agrees_with_the_command_line(pots, tmp_path):
    ref = oblique_copy(pots[0], str(tmp_path / "ref.nii.gz"))
    dep = oblique_copy(pots[1], str(tmp_path / "dep.nii.gz"))
    run_cli("render", "-r", ref, "-d", dep, "-o", str(tmp_path / "cli.png"), *VIEW_ARGS)
    with open(str(tmp_path / "cli.json")) as f:
        cli = json.load(f)
    result = depvr.render(nib.load(ref), nib.load(dep), **VIEW)
    # depvr's reader takes the sform as nibabel does: the same geometry to the bit, the same bytes.
    geometry = result.sidecar["inputs"]["reference"]
    for key in ("origin", "spacing", "direction"):
        assert geometry[key] == cli["inputs"]["reference"][key], key
    assert abs(geometry["direction"][0][1]) > 0.1  # oblique indeed
    result.save(str(tmp_path / "py.png"))
    with open(str(tmp_path / "cli.png"), "rb") as f, open(str(tmp_path / "py.png"), "rb") as g:
        assert f.read() == g.read()


def test_scene_dict_is_read_as_scene_file_and_keywords_override_it(pots, tmp_path):
    scene = {"azimuth": 30, "elevation": 20, "size": "72x64", "threads": 2, "mode": "reference"}
    by_scene = depvr.render(pots[0], pots[1], scene=scene, mode="fused")
    assert np.array_equal(by_scene.picture, depvr.render(pots[0], pots[1], **VIEW).picture)
    path = str(tmp_path / "scene.json")
    with open(path, "w") as f:
        json.dump(scene, f)
    from_file = depvr.render(pots[0], scene=path)
    assert from_file.sidecar["parameters"]["mode"] == "reference"
    assert from_file.sidecar["inputs"]["scene"] == path


def cli_help_options(command):
    """(name, default text or None) of every option of `depvr <command> --help`."""
    text = run_cli(command, "--help").stdout
    found = {}
    for m in re.finditer(r"^\s+(?:-\w,)?--([a-z][a-z0-9-]*)(?: (?:TEXT|FLOAT|UINT|INT|FRAME)(?:=(\S+))?)?", text, re.M):
        found[m.group(1)] = m.group(2)
    found.pop("help", None)
    return found


def test_every_render_option_is_a_keyword_with_the_command_lines_default():
    import inspect

    signature = inspect.signature(depvr.render).parameters
    for name, default in cli_help_options("render").items():
        keyword = name.replace("-", "_")
        assert keyword in signature, name
        if default is not None:
            value = signature[keyword].default
            if isinstance(value, str):
                assert value == default, name
            else:
                assert float(value) == float(default), name


@pytest.mark.parametrize(
    "keyword,value,flag",
    [
        ("step", 0, "--step"),
        ("step", float("nan"), "--step"),
        ("threshold", 2, "--threshold"),
        ("mode", "nope", "--mode"),
        ("view", "up", "--view"),
        ("size", "0x5", "--size"),
        ("background", "1,2", "--background"),
        ("ref_opacity", "a:b", "--ref-opacity"),
        ("zoom", "x", "--zoom"),
    ],
)
def test_bad_options_raise_value_error_with_the_command_lines_message(pots, keyword, value, flag):
    text = "nan" if isinstance(value, float) else str(value)
    cli = run_cli("render", "-r", pots[0], "-d", pots[1], "-o", "never-written.png", flag, text, check=False)
    assert cli.returncode == 2
    with pytest.raises(ValueError) as e:
        depvr.render(pots[0], pots[1], **{keyword: value})
    assert cli.stderr.strip() == "depvr: error: " + str(e.value)


def test_unknown_keyword_is_a_type_error_and_unknown_scene_key_a_value_error(pots):
    with pytest.raises(TypeError, match="stepp"):
        depvr.render(pots[0], pots[1], stepp=1.0)
    with pytest.raises(ValueError, match="unknown option 'stepp'"):
        depvr.render(pots[0], pots[1], scene={"stepp": 1.0})


def test_unreadable_files_raise_os_error_with_the_command_lines_message(pots, tmp_path):
    missing = str(tmp_path / "missing.nii.gz")
    cli = run_cli("render", "-r", missing, "-d", pots[1], "-o", str(tmp_path / "x.png"), check=False)
    with pytest.raises(OSError) as e:
        depvr.render(missing, pots[1])
    assert cli.stderr.strip() == "depvr: error: " + str(e.value)
    garbage = tmp_path / "garbage.nii"
    garbage.write_bytes(b"not a nifti file at all" * 20)
    with pytest.raises(OSError):
        depvr.render(str(garbage), pots[1])
    with pytest.raises(OSError):
        depvr.read(missing)


@pytest.mark.parametrize(
    "array,affine,match",
    [
        (np.ones((4, 4, 4)), np.full((4, 4), np.nan), "non-finite"),
        (np.ones((4, 4, 4)), np.diag([1.0, 0.0, 1.0, 1.0]), "singular"),
        (np.ones((4, 4, 4)), np.array([[1, 1, 0, 0], [1, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]), "singular"),
        (np.ones((4, 4, 4)), np.array([[1, 0.5, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]), "shear"),
        (np.ones((4, 4)), np.eye(4), "2D"),
        (np.ones((2, 2, 2, 2, 2)), np.eye(4), "5D"),
        (np.ones((0, 4, 4)), np.eye(4), "empty"),
        (np.ones((4, 4, 4), np.complex64), np.eye(4), "complex"),
        (np.ones((4, 4, 4)), np.eye(3), "4x4"),
        (np.ones((4, 4, 4)), np.array([[1, 0, 0, np.inf], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]), "non-finite"),
    ],
)
def test_bad_arrays_raise_value_error(array, affine, match):
    with pytest.raises(ValueError, match=match):
        depvr.render((array, affine), mode="reference")


def test_outputs_are_premultiplied_images_and_ras_points(pots):
    result = depvr.render(pots[0], pots[1], **VIEW)
    for image in (result.reference, result.dependent):
        assert image.shape == (64, 72, 4) and image.dtype == np.float32
        assert np.all(image[..., 3] >= 0) and np.all(image[..., 3] <= 1)
        assert np.all(image[..., :3] <= image[..., 3:] + 1e-6)  # premultiplied: colour <= alpha
    assert result.depth.shape == (64, 72)
    lps, ras = result.termination_lps, result.termination
    assert ras.shape == (64, 72, 3)
    hit = np.isfinite(ras[..., 0])
    assert hit.any() and (~hit).any()
    assert np.array_equal(ras[hit][:, :2], -lps[hit][:, :2]) and np.array_equal(ras[hit][:, 2], lps[hit][:, 2])
    assert np.array_equal(np.isfinite(result.depth), hit)
    # Every termination point lies in the reference's domain (nibabel's RAS box of voxel centres).
    img = nib.load(pots[0])
    ijk = (np.linalg.inv(img.affine) @ np.c_[ras[hit], np.ones(hit.sum())].T)[:3]
    assert ijk.min() > -1e-3 and ijk.max() < 31 + 1e-3
    # The ray of one pixel as `depvr pick` traces it ends at the same point.
    v, u = map(int, np.argwhere(hit)[len(np.argwhere(hit)) // 2])
    picked = depvr.pick(pots[0], pots[1], pixel=(u, v), **VIEW)
    assert np.allclose(picked["termination_point_ras_mm"], ras[v, u], atol=1e-3)
    cli = json.loads(run_cli("pick", "-r", pots[0], "-d", pots[1], "--pixel", "%d,%d" % (u, v), *VIEW_ARGS).stdout)
    del picked["termination_point_ras_mm"]
    assert picked == cli


def test_repr_png_shows_the_picture(pots):
    result = depvr.render(pots[0], pots[1], **VIEW)
    assert np.array_equal(decode_png(result._repr_png_()), result.picture)


def test_save_checks_paths_as_the_command_line(pots, tmp_path):
    result = depvr.render(pots[0], pots[1], **VIEW)
    with pytest.raises(ValueError, match="--output"):
        result.save(str(tmp_path / "picture.txt"))
    with pytest.raises(ValueError, match="--output: directory .* does not exist"):
        result.save(str(tmp_path / "no" / "such" / "dir.png"))
    result.save(str(tmp_path / "p.png"), output_reference=str(tmp_path / "r.png"), output_depth=str(tmp_path / "d.nrrd"))
    assert sorted(os.listdir(str(tmp_path))) == ["d.nrrd", "p.json", "p.png", "r.json", "r.png"]


def test_ctrl_c_between_pieces_raises_keyboard_interrupt_and_the_next_render_runs(pots):
    calls = []

    def interrupt(fraction):
        calls.append(fraction)
        if len(calls) == 1:
            os.kill(os.getpid(), signal.SIGINT)

    options = dict(VIEW, size=(96, 96), step=0.25)
    with pytest.raises(KeyboardInterrupt):
        depvr.render(pots[0], pots[1], progress=interrupt, **options)
    assert len(calls) == 1  # stopped at the first piece's report
    fractions = []
    picture = depvr.render(pots[0], pots[1], progress=fractions.append, **options).picture
    assert len(fractions) > 10 and max(fractions) == pytest.approx(1.0)
    assert np.array_equal(picture, depvr.render(pots[0], pots[1], **options).picture)


def test_progress_callback_errors_propagate(pots):
    def fail(fraction):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        depvr.render(pots[0], pots[1], progress=fail, **VIEW)


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_two_hundred_calls_leak_nothing(pots):
    images = [nib.load(p) for p in pots]
    arrays = [(np.asanyarray(i.dataobj), i.affine) for i in images]
    small = dict(size=(32, 32), threads=2)

    def interrupt(fraction):
        raise KeyboardInterrupt

    def calls(n):
        for k in range(n):
            r = depvr.render(arrays[0], arrays[1], azimuth=float(k), **small)
            r.picture, r.reference, r.termination, r.sidecar  # noqa: B018 (make every array)
            with pytest.raises(ValueError):
                depvr.render(arrays[0], arrays[1], step=-1.0)
            with pytest.raises(KeyboardInterrupt):
                depvr.render(arrays[0], arrays[1], progress=interrupt, **small)

    calls(20)  # warm up ITK's factories and caches
    gc.collect()
    references = [sys.getrefcount(arrays[0][0]), sys.getrefcount(arrays[1][0])]
    tracemalloc.start()
    before_py = tracemalloc.take_snapshot()
    before_rss = rss_bytes()
    calls(200)
    gc.collect()
    after_py = tracemalloc.take_snapshot()
    after_rss = rss_bytes()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in after_py.compare_to(before_py, "filename"))
    assert grown < 256 * 1024, grown
    # One leaked picture set per render would be 400 x (32*32*(3+16+16+4+12)) bytes = 20 MB.
    assert after_rss - before_rss < 8 * 1024 * 1024, after_rss - before_rss
    assert [sys.getrefcount(arrays[0][0]), sys.getrefcount(arrays[1][0])] == references  # no array kept


def test_read_gives_nibabels_array_and_affine(pots):
    array, affine, header = depvr.read(pots[1])
    img = nib.load(pots[1])
    assert np.array_equal(array, img.get_fdata(dtype=np.float32))
    assert np.array_equal(affine, img.affine)
    assert header["format"] == "NIfTI-1" and header["size"] == [32, 32, 32]
    assert np.array_equal(depvr.render((array, affine), mode="reference", **VIEW).picture,
                          depvr.render(pots[1], mode="reference", **VIEW).picture)


def test_register_gives_the_command_lines_transform_in_ras(pots, tmp_path):
    options = dict(shrink="2,1", sigmas="1,0", iterations=30, threads=2)
    out = str(tmp_path / "py.tfm")
    matrix = depvr.register(pots[0], pots[1], output=out, **options)
    cli_out = str(tmp_path / "cli.tfm")
    run_cli("register", "-f", pots[0], "-m", pots[1], "-o", cli_out, "--shrink", "2,1", "--sigmas", "1,0",
            "--iterations", "30", "--threads", "2")
    flip = np.diag([-1.0, -1.0, 1.0, 1.0])
    cli_lps = flip @ depvr._depvr.read_transform(cli_out) @ flip
    # ITK's multi-threaded metric changes the last bits from run to run (docs/architecture.md).
    assert np.allclose(matrix, cli_lps, rtol=0, atol=1e-4)
    assert os.path.exists(str(tmp_path / "py.json"))
    with pytest.raises(ValueError, match="--bins"):
        depvr.register(pots[0], pots[1], bins=2)


def test_register_recovers_a_known_shift_of_an_array(pots):
    img = nib.load(pots[0])
    data = np.asanyarray(img.dataobj)
    shifted = img.affine.copy()
    shifted[:3, 3] += [4.0, -3.0, 2.0]  # the same voxels 4 mm right, 3 mm posterior, 2 mm superior
    matrix = depvr.register((data, img.affine), (data, shifted), shrink="2,1", sigmas="1,0", threads=2)
    # A fixed point x is the moving point x + shift.
    assert np.allclose(matrix[:3, :3], np.eye(3), atol=0.02)
    assert np.allclose(matrix[:3, 3], [4.0, -3.0, 2.0], atol=0.5), matrix[:3, 3]


def test_ras_transform_matrix_is_the_command_lines_lps_transform_file(pots, tmp_path):
    # The RAS shift (3, 2, 1) mm is (-3, -2, 1) in LPS: the transform file, written here by hand in
    # ITK's text format (not by depvr).
    tfm = tmp_path / "shift.tfm"
    tfm.write_text("#Insight Transform File V1.0\n#Transform 0\nTransform: AffineTransform_double_3_3\n"
                   "Parameters: 1 0 0 0 1 0 0 0 1 -3 -2 1\nFixedParameters: 0 0 0\n")
    run_cli("render", "-r", pots[0], "-d", pots[1], "-o", str(tmp_path / "cli.png"), "--transform", str(tfm),
            *VIEW_ARGS)
    shift = np.eye(4)
    shift[:3, 3] = [3.0, 2.0, 1.0]
    result = depvr.render(pots[0], pots[1], transform=shift, **VIEW)
    with open(str(tmp_path / "cli.png"), "rb") as f:
        assert np.array_equal(result.picture, decode_png(f.read()))
    assert not np.array_equal(result.picture, depvr.render(pots[0], pots[1], **VIEW).picture)
    by_file = depvr.render(pots[0], pots[1], transform=str(tfm), **VIEW)
    assert np.array_equal(by_file.picture, result.picture)


def test_slices_panel_is_the_command_lines(pots, tmp_path):
    run_cli("slices", "-r", pots[0], "-d", pots[1], "-o", str(tmp_path / "cli.png"), "--cursor", "4,-8,2")
    with open(str(tmp_path / "cli.png"), "rb") as f:
        expected = decode_png(f.read())
    images = [nib.load(p) for p in pots]
    panel = depvr.slices(images[0], images[1], cursor="4,-8,2")
    assert panel.shape == expected.shape and np.array_equal(panel, expected)
    with pytest.raises(ValueError, match="--display"):
        depvr.slices(pots[0], pots[1], display="sideways")


def test_four_d_arrays_give_the_frame_asked_for(pots):
    img = nib.load(pots[1])
    data = np.asanyarray(img.dataobj)
    frames = np.stack([np.zeros_like(data), data], axis=3)
    picture = depvr.render((frames, img.affine), mode="reference", reference_frame=1, **VIEW).picture
    assert np.array_equal(picture, depvr.render(pots[1], mode="reference", **VIEW).picture)
    with pytest.raises(ValueError, match="--reference-frame"):
        depvr.render((frames, img.affine), mode="reference", reference_frame=2)
    with pytest.raises(ValueError, match="--reference-frame"):
        depvr.render((frames, img.affine), mode="reference", reference_frame=-1)


def test_scaled_int16_nifti_gives_the_command_lines_bytes(pots, tmp_path):
    # As many scanners write MRI: int16 with scl_slope and scl_inter (nibabel scales to float64).
    paths = []
    for p in pots:
        img = nib.load(p)
        data = np.asanyarray(img.dataobj)
        scaled = nib.Nifti1Image(np.round(data / data.max() * 30000).astype(np.int16), img.affine)
        scaled.header.set_slope_inter(float(data.max()) / 30000, 0.25)
        paths.append(str(tmp_path / os.path.basename(p)))
        nib.save(scaled, paths[-1])
    run_cli("render", "-r", paths[0], "-d", paths[1], "-o", str(tmp_path / "cli.png"), *VIEW_ARGS)
    result = depvr.render(nib.load(paths[0]), nib.load(paths[1]), **VIEW)
    result.save(str(tmp_path / "py.png"))
    with open(str(tmp_path / "cli.png"), "rb") as f, open(str(tmp_path / "py.png"), "rb") as g:
        assert f.read() == g.read()


def test_repeatable_and_flag_options_are_the_command_lines(pots, tmp_path):
    run_cli("render", "-r", pots[0], "-d", pots[1], "-o", str(tmp_path / "cli.png"), "--clip-plane", "x<10",
            "--clip-plane", "z>-20", "--cursor", "0,0,0", "--with-slices", *VIEW_ARGS)
    result = depvr.render(pots[0], pots[1], clip_plane=["x<10", "z>-20"], cursor=(0, 0, 0), with_slices=True, **VIEW)
    with open(str(tmp_path / "cli.png"), "rb") as f:
        assert np.array_equal(result.picture, decode_png(f.read()))
    assert result.picture.shape[1] > 72  # the slices beside the picture
