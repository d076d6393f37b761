#!/usr/bin/env python3
"""A subject's PET over its T1 from nibabel images (docs/python.md).

    PYTHONPATH=build/python python3 Applications/Python/examples/pet_over_t1.py t1.nii.gz pet.nii.gz out.png

Registers the PET to the T1 (unless a transform file is given with --transform), renders the
PET dependently on the T1 from the left, and writes the picture (and its JSON sidecar). With
Debian's mricron-data and `make demo`: t1 = /usr/share/mricron/templates/ch2bet.nii.gz,
pet = out/demo/real/pet.nii.gz.
"""

import argparse

import nibabel as nib
import numpy as np

import depvr


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("t1", help="T1 MRI (the reference)")
    parser.add_argument("pet", help="PET of the same subject (the dependent)")
    parser.add_argument("output", help="picture to write (.png; a .json sidecar goes beside it)")
    parser.add_argument("--transform", help="ITK transform file, T1 point -> PET point (skips the registration)")
    parser.add_argument("--view", default="left", help="right | left | anterior | posterior | superior | inferior")
    args = parser.parse_args()

    t1, pet = nib.load(args.t1), nib.load(args.pet)
    if args.transform:
        transform = args.transform
    else:
        # A 4x4 matrix in nibabel's RAS+ world: a T1 point -> the PET point that shows it.
        transform = depvr.register(t1, pet)
        print("registration (RAS, T1 -> PET):\n%s" % np.array2string(transform, precision=3, suppress_small=True))
    result = depvr.render(t1, pet, transform=transform, view=args.view, size=(512, 512))
    result.save(args.output)
    hit = np.isfinite(result.depth)
    print("%s: %dx%d, %.0f%% of the rays meet the cortex" % (args.output, result.picture.shape[1],
                                                            result.picture.shape[0], 100.0 * hit.mean()))


if __name__ == "__main__":
    main()
