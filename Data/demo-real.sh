#!/usr/bin/env bash
# The real pair: a simulated FDG-PET built from Debian's ch2bet T1 and AAL atlas (left temporal
# hypometabolism, a deep and a superficial hot spot, 6 mm FWHM, 2 mm voxels, misaligned by a known
# rigid transform), registered back to the MRI, then rendered fused from the left, right and top.
# Usage: Data/demo-real.sh DEPVR OUTDIR
set -euo pipefail
depvr=${1:?usage: demo-real.sh DEPVR OUTDIR}
out=${2:?usage: demo-real.sh DEPVR OUTDIR}
here=$(cd "$(dirname "$0")" && pwd)
templates=$(bash "$here/mricron-data.sh")
data="$out/real"
mkdir -p "$data"
mri="$templates/ch2bet.nii.gz"
# As a scanner writes it: noise over the whole field of view (negative values kept), so that the
# default transfer functions and the registration meet what real PET carries.
"$depvr" simulate-pet --mri "$mri" --atlas "$templates/aal.nii.gz" --seed 1 --noise-model scanner \
  -o "$data/pet.nii.gz" --true-transform "$data/T_true.tfm"
"$depvr" register --fixed "$mri" --moving "$data/pet.nii.gz" -o "$data/T.tfm" \
  --true-transform "$data/T_true.tfm" --resampled "$data/pet_on_mri.nii.gz"
# Reference: the render defaults (percentiles of the non-zero T1 voxels). Dependent: in the
# simulation's uptake units (grey matter 10, white matter 3; the 6 mm blur halves the cortex at the
# brain's edge): nearly transparent below 5, colour ramp from 2 (black: blue hue) to 6.5 (white:
# red hue), so normal cortex reads yellow to red and the hypometabolic temporal lobe blue.
common=(--reference "$mri" --dependent "$data/pet.nii.gz" --transform "$data/T.tfm" --size 512x512
  --dep-sigmoid 5,2 --dep-sigmoid-max 0.7 --dep-color "2:0:0:0,6.5:1:1:1")
for view in left right superior; do
  "$depvr" render "${common[@]}" --view "$view" -o "$out/real_fused_$view.png"
  echo "$out/real_fused_$view.png  (sidecar $out/real_fused_$view.json)"
done
# Issue 6: the 2D fused viewer through a cursor, and the 3D picture with that cursor and the slices;
# pick what the centre pixel's ray meets.
cursor=20,-10,15
"$depvr" slices --reference "$mri" --dependent "$data/pet.nii.gz" --transform "$data/T.tfm" \
  --cursor "$cursor" -o "$out/real_slices.png"
"$depvr" render "${common[@]}" --view left --azimuth -30 --cursor "$cursor" --clip-plane "x<cursor" \
  --with-slices -o "$out/real_cursor_with_slices.png"
"$depvr" pick "${common[@]}" --view left --pixel 256,256 > "$out/real_pick_centre.json"
echo "$out/real_slices.png $out/real_cursor_with_slices.png $out/real_pick_centre.json"
