#!/usr/bin/python3
"""Registration benchmark: depvr register against elastix 5.0 on seeded random simulated PETs.

Each case simulates a scanner-like PET (depvr simulate-pet --noise-model scanner: noise over the whole
field of view, negative values allowed) from ch2bet.nii.gz and aal.nii.gz (Debian mricron-data),
misaligned by a random rigid transform: Euler angles each up to 15 degrees, a translation up to 20 mm
per axis, about a rotation centre 30 to 60 mm away from the brain's centre; PET voxels of 2 to 4 mm,
a random orientation code and gantry tilt. Both tools register the PET (moving) to ch2bet (fixed)
with 2 threads, one after the other in the same run (the order alternates from case to case), and
the target registration error (TRE) of each result is computed here, independently of both tools,
from the known true transform over ch2bet's brain voxels (every second voxel along each axis).

elastix runs with scripts/elastix-rigid.txt: EulerTransform, AdvancedMattesMutualInformation with
50 bins, 4 resolutions, AdaptiveStochasticGradientDescent, 2048 RandomCoordinate samples per
iteration. Its TransformParameters.0.txt (Euler angles rx, ry, rz, translation, CenterOfRotationPoint;
a fixed point -> moving point map, like depvr's) is turned into a point mapping with ITK's
Euler3DTransform convention: M = Rz Rx Ry (ComputeZYX false), T(x) = M (x - c) + c + t.

Case 0 has no misalignment: both tools should find about the identity (TRE near 0), which checks
the conversions of this script. Uses Debian's python3 with numpy and nibabel only.

  /usr/bin/python3 scripts/benchmark-registration.py --depvr build/bin/depvr [--cases 20] [--work DIR]

With --skip-elastix --max-tre MM it is the test of make test (a few cases, depvr only).
"""
import argparse
import json
import math
import os
import random
import re
import subprocess
import sys
import time

import nibabel
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def euler_zxy(rx, ry, rz):
    """ITK Euler3DTransform's matrix (ComputeZYX false): Rz * Rx * Ry, angles in radians."""
    cx, sx, cy, sy, cz, sz = math.cos(rx), math.sin(rx), math.cos(ry), math.sin(ry), math.cos(rz), math.sin(rz)
    mx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    my = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    mz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return mz @ mx @ my


def read_itk_affine(path):
    """(M, c, t) of an ITK AffineTransform_double_3_3 text file: T(x) = M (x - c) + c + t."""
    text = open(path).read()
    p = [float(v) for v in re.search(r"^Parameters:(.*)$", text, re.M).group(1).split()]
    c = [float(v) for v in re.search(r"^FixedParameters:(.*)$", text, re.M).group(1).split()]
    return np.array(p[:9]).reshape(3, 3), np.array(c), np.array(p[9:12])


def read_elastix_euler(path):
    """(M, c, t) of elastix's TransformParameters.0.txt of an EulerTransform."""
    text = open(path).read()

    def numbers(key):
        return [float(v) for v in re.search(r"\(" + key + r" ([^)]*)\)", text).group(1).split()]

    assert re.search(r'\(Transform "EulerTransform"\)', text), "not an EulerTransform"
    assert re.search(r'\(InitialTransformParametersFileName "NoInitialTransform"\)', text)
    zyx = re.search(r'\(ComputeZYX "(\w+)"\)', text)
    assert zyx is None or zyx.group(1) == "false", "ComputeZYX true is not handled"
    p = numbers("TransformParameters")
    return euler_zxy(p[0], p[1], p[2]), np.array(numbers("CenterOfRotationPoint")), np.array(p[3:6])


def apply(transform, points):
    m, c, t = transform
    return (points - c) @ m.T + c + t


def brain_points(path):
    """LPS mm of every second non-zero voxel of the fixed volume along each axis (as depvr's TRE)."""
    image = nibabel.load(path)
    data = np.asarray(image.dataobj)[::2, ::2, ::2]
    ijk = np.argwhere(data > 0) * 2
    ras = ijk @ image.affine[:3, :3].T + image.affine[:3, 3]
    return ras * np.array([-1.0, -1.0, 1.0])  # RAS -> LPS (ITK)


def tre(estimated, truth, points):
    d = np.linalg.norm(apply(estimated, points) - apply(truth, points), axis=1)
    return float(d.mean()), float(d.max())


def run(command, log):
    start = time.monotonic()
    with open(log, "w") as out:
        code = subprocess.call(command, stdout=out, stderr=subprocess.STDOUT)
    seconds = time.monotonic() - start
    if code != 0:
        sys.exit("failed (%d): %s; see %s" % (code, " ".join(command), log))
    return seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--depvr", default=os.path.join(HERE, "..", "build", "bin", "depvr"))
    parser.add_argument("--elastix", default="elastix")
    parser.add_argument("--data", default=None, help="folder of ch2bet.nii.gz and aal.nii.gz")
    parser.add_argument("--cases", type=int, default=20, help="random cases after the zero case")
    parser.add_argument("--seed", type=int, default=19)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--work", default="benchmark-registration")
    parser.add_argument("--json", default=None, help="also write the table as JSON")
    parser.add_argument("--skip-elastix", action="store_true", help="depvr only (the test in make test)")
    parser.add_argument("--max-tre", type=float, default=None,
                        help="exit 1 when a depvr mean TRE exceeds this (mm)")
    args = parser.parse_args()
    data = args.data or subprocess.check_output(["bash", os.path.join(HERE, "..", "Data", "mricron-data.sh")],
                                                text=True).strip()
    fixed, atlas = os.path.join(data, "ch2bet.nii.gz"), os.path.join(data, "aal.nii.gz")
    os.makedirs(args.work, exist_ok=True)
    points = brain_points(fixed)
    parameters = os.path.join(HERE, "elastix-rigid.txt")

    rows = []
    header = ("case rot_deg(x,y,z)     centre_off_mm trans_mm(x,y,z)    vox  | depvr mean   max  time_s "
              "| elastix mean   max  time_s")
    print(header)
    for case in range(args.cases + 1):
        rng = random.Random(args.seed * 1000 + case)
        if case == 0:
            angles, offset, shift, voxel, orientation, tilt = [0.0] * 3, np.zeros(3), np.zeros(3), 3.0, "LPS", 0.0
        else:
            angles = [rng.uniform(-15, 15) for _ in range(3)]
            direction = np.array([rng.gauss(0, 1) for _ in range(3)])
            offset = direction / np.linalg.norm(direction) * rng.uniform(30, 60)
            shift = np.array([rng.uniform(-20, 20) for _ in range(3)])
            voxel = round(rng.uniform(2.0, 4.0), 2)
            orientation = rng.choice(["LPS", "RAS", "LAS", "RPI"])
            tilt = round(rng.uniform(-10, 10), 1)
        # simulate-pet rotates about the brain's centre c: a rotation M about p = c + offset and
        # then a shift t is M about c followed by the shift t + (M - I)(c - p).
        m = euler_zxy(*[math.radians(a) for a in angles])
        equivalent = shift + (m - np.eye(3)) @ (-offset)
        base = os.path.join(args.work, "case%02d" % case)
        pet, truth_path = base + "-pet.nii.gz", base + "-true.tfm"
        run([args.depvr, "simulate-pet", "--mri", fixed, "--atlas", atlas, "-o", pet, "--true-transform", truth_path,
             "--seed", str(case + 1), "--voxel-size", str(voxel), "--noise-model", "scanner", "--orientation",
             orientation, "--oblique", str(tilt), "--rotation", ",".join("%.4f" % a for a in angles),
             "--translation", ",".join("%.4f" % v for v in equivalent)], base + "-simulate.log")
        truth = read_itk_affine(truth_path)

        def depvr():
            out = base + "-depvr.tfm"
            s = run([args.depvr, "register", "-f", fixed, "-m", pet, "-o", out, "--threads", str(args.threads)],
                    base + "-depvr.log")
            return read_itk_affine(out), s

        def elastix():
            out = base + "-elastix"
            os.makedirs(out, exist_ok=True)
            s = run([args.elastix, "-f", fixed, "-m", pet, "-p", parameters, "-out", out, "-threads",
                     str(args.threads)], base + "-elastix.log")
            return read_elastix_euler(os.path.join(out, "TransformParameters.0.txt")), s

        if args.skip_elastix:
            (dt, ds), (et, es) = depvr(), (None, float("nan"))
        elif case % 2 == 0:
            (dt, ds), (et, es) = depvr(), elastix()
        else:
            (et, es), (dt, ds) = elastix(), depvr()
        dmean, dmax = tre(dt, truth, points)
        emean, emax = tre(et, truth, points) if et else (float("nan"), float("nan"))
        row = {"case": case, "rotation_deg": angles, "centre_offset_mm": float(np.linalg.norm(offset)),
               "translation_mm": shift.tolist(), "voxel_mm": voxel, "orientation": orientation, "oblique_deg": tilt,
               "depvr": {"mean": dmean, "max": dmax, "seconds": ds},
               "elastix": {"mean": emean, "max": emax, "seconds": es}}
        rows.append(row)
        print("%4d %5.1f,%5.1f,%5.1f %6.1f  %5.1f,%5.1f,%5.1f %4.2f | %6.3f %6.3f %6.1f | %6.3f %6.3f %6.1f" % (
            case, *angles, row["centre_offset_mm"], *shift, voxel, dmean, dmax, ds, emean, emax, es), flush=True)

    if args.skip_elastix:
        worst = max(r["depvr"]["mean"] for r in rows)
        print("summary: %d cases; depvr mean TRE at most %.3f mm, max at most %.3f mm" % (
            len(rows), worst, max(r["depvr"]["max"] for r in rows)))
        if args.max_tre is not None and worst > args.max_tre:
            print("FAILED: a mean TRE above %.3f mm" % args.max_tre)
            return 1
        return 0
    random_rows = rows[1:] if len(rows) > 1 else rows
    accurate = sum(r["depvr"]["mean"] <= r["elastix"]["mean"] for r in random_rows)
    faster = sum(r["depvr"]["seconds"] <= r["elastix"]["seconds"] for r in random_rows)
    def mean(key, what):
        return sum(r[key][what] for r in random_rows) / len(random_rows)
    print("summary: %d random cases; mean TRE depvr %.3f mm (worst case max %.3f), elastix %.3f mm (worst case max "
          "%.3f); mean time depvr %.1f s, elastix %.1f s; depvr TRE <= elastix on %d/%d, time <= elastix on %d/%d" % (
              len(random_rows), mean("depvr", "mean"), max(r["depvr"]["max"] for r in random_rows),
              mean("elastix", "mean"), max(r["elastix"]["max"] for r in random_rows), mean("depvr", "seconds"),
              mean("elastix", "seconds"), accurate, len(random_rows), faster, len(random_rows)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
