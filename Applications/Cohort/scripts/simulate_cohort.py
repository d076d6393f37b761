#!/usr/bin/env python3
"""A synthetic cohort as a BIDS folder: N subjects, each the mricron T1 (ch2bet, block-averaged to
--factor mm voxels) and a simulated FDG-PET (depvr simulate-pet) with its own seed, misalignment
and hypometabolism pattern, and the true transform for the target registration error.

usage: simulate_cohort.py N OUT --depvr DEPVR [--templates DIR] [--factor F] [--pet-voxel MM]
                          [--fwhm MM] [--seed S]
Writes OUT/dataset_description.json, OUT/participants.tsv (the simulation's parameters),
OUT/sub-NN/anat/sub-NN_T1w.nii.gz, OUT/sub-NN/pet/sub-NN_pet.nii.gz (+ .json: the pattern) and
OUT/sub-NN/pet/sub-NN_desc-true_xfm.tfm. The same arguments give the same bytes.
"""
import argparse
import json
import os
import random
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import nifti_small  # noqa: E402

# Cortical centres (LPS mm, ch2 space) for the hypometabolic spheres: left/right parietal,
# frontal, occipital. Away from the simulation's two hot spots (right putamen, right supramarginal).
CENTRES = [(45.0, 50.0, 35.0), (-40.0, -35.0, 30.0), (40.0, -30.0, 30.0), (-20.0, 80.0, 15.0)]


def fail(message):
    print("depvr: error: " + message, file=sys.stderr)
    sys.exit(2)


def templates(args, out):
    """The block-averaged T1 and the atlas at its block centres, made once under sourcedata/."""
    folder = os.path.join(out, "sourcedata", "mricron-%dmm" % args.factor)
    mri, atlas = os.path.join(folder, "ch2bet.nii.gz"), os.path.join(folder, "aal.nii.gz")
    if os.path.exists(mri) and os.path.exists(atlas):
        return mri, atlas
    os.makedirs(folder, exist_ok=True)
    for name, target, reduce in (("ch2bet", mri, nifti_small.block_mean), ("aal", atlas, nifti_small.block_centre)):
        source = os.path.join(args.templates, name + ".nii.gz")
        if not os.path.isfile(source):
            fail("%s: no such file (Debian's mricron-data; Data/mricron-data.sh prints its folder)" % source)
        header, values = nifti_small.read_volume(source)
        if args.factor == 1:
            dim, values, srow = header["dim"][:3], values, header["srow"]
            import array
            values = array.array("f", values)
        else:
            dim, values, srow = reduce(header, values, args.factor)
        nifti_small.write_float_volume(target + ".tmp.nii.gz", dim, values, srow)
        os.replace(target + ".tmp.nii.gz", target)
    return mri, atlas


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("n", type=int)
    p.add_argument("out")
    p.add_argument("--depvr", required=True)
    p.add_argument("--templates", default="/usr/share/mricron/templates")
    p.add_argument("--factor", type=int, default=1, help="T1 block size in voxels (1: the 1 mm template)")
    p.add_argument("--pet-voxel", type=float, default=2.0)
    p.add_argument("--fwhm", type=float, default=6.0)
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args()
    if not 1 <= args.n <= 999:
        fail("cohort simulate: N must be from 1 to 999")
    if not 1 <= args.factor <= 8:
        fail("cohort simulate: --factor must be from 1 to 8")
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    mri, atlas = templates(args, out)
    with open(os.path.join(out, "dataset_description.json"), "w") as f:
        json.dump({"Name": "depvr synthetic cohort (mricron ch2bet + simulated FDG-PET)", "BIDSVersion": "1.8.0",
                   "DatasetType": "raw", "GeneratedBy": [{"Name": "depvr cohort simulate"}]}, f, indent=2)
        f.write("\n")
    rows = ["participant_id\tseed\trotation_deg\ttranslation_mm\ttemporal_side\ttemporal_factor\tsphere"]
    for i in range(1, args.n + 1):
        sub = "sub-%02d" % i
        rng = random.Random(args.seed * 1000 + i)
        rotation = [round(rng.uniform(-6, 6), 1) for _ in range(3)]
        translation = [round(rng.uniform(-8, 8), 1) for _ in range(3)]
        side = "left" if i % 2 else "right"
        factor = 1.0 if i % 3 == 1 else round(rng.uniform(0.45, 0.7), 2)
        c = CENTRES[(i - 1) % len(CENTRES)]
        sphere = [c[0], c[1], c[2], round(rng.uniform(15, 25), 1), round(rng.uniform(0.3, 0.6), 2)]
        anat, pet = os.path.join(out, sub, "anat"), os.path.join(out, sub, "pet")
        os.makedirs(anat, exist_ok=True)
        os.makedirs(pet, exist_ok=True)
        with open(mri, "rb") as src, open(os.path.join(anat, sub + "_T1w.nii.gz"), "wb") as dst:
            dst.write(src.read())
        cmd = [args.depvr, "simulate-pet", "--mri", mri, "--atlas", atlas, "--seed", str(args.seed * 1000 + i),
               "--noise-model", "scanner", "--voxel-size", str(args.pet_voxel), "--fwhm", str(args.fwhm),
               "--rotation", ",".join(map(str, rotation)), "--translation", ",".join(map(str, translation)),
               "--hypometabolism-side", side, "--hypometabolism-factor", str(factor),
               "--hypometabolism", ",".join(map(str, sphere)),
               "-o", os.path.join(pet, sub + "_pet.nii.gz"),
               "--true-transform", os.path.join(pet, sub + "_desc-true_xfm.tfm")]
        run = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if run.returncode != 0:
            fail("simulate-pet for %s: %s" % (sub, run.stderr.strip().splitlines()[-1] if run.stderr else "failed"))
        with open(os.path.join(pet, sub + "_pet.json"), "w") as f:
            json.dump({"TracerName": "FDG (simulated)", "Units": "arbitrary (grey matter 10)",
                       "SimulationSeed": args.seed * 1000 + i, "MisalignmentRotationDeg": rotation,
                       "MisalignmentTranslationMm": translation, "TemporalHypometabolism": [side, factor],
                       "HypometabolicSphere": {"CentreMm": sphere[:3], "RadiusMm": sphere[3], "Fraction": sphere[4]}},
                      f, indent=2)
            f.write("\n")
        rows.append("\t".join([sub, str(args.seed * 1000 + i), ",".join(map(str, rotation)),
                               ",".join(map(str, translation)), side, str(factor), ",".join(map(str, sphere))]))
        print("%s: rotation %s deg, translation %s mm, temporal %s x%s, sphere %s" %
              (sub, rotation, translation, side, factor, sphere))
    with open(os.path.join(out, "participants.tsv"), "w") as f:
        f.write("\n".join(rows) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
