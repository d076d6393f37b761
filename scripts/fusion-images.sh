#!/usr/bin/env bash
# The README's comparison of HSV and perceptual fusion (docs/images/fusion_*.png): the pots with the
# options of Data/demo.sh and the real pair with those of Data/demo-real.sh, each fused 3D picture
# beside its slice panel and colour bar (render --with-slices), once per fusion.
# Usage: scripts/fusion-images.sh DEPVR DEMO_OUTDIR IMAGEDIR   (DEMO_OUTDIR: after Data/demo.sh)
set -euo pipefail
depvr=${1:?usage: fusion-images.sh DEPVR DEMO_OUTDIR IMAGEDIR}
demo=${2:?usage: fusion-images.sh DEPVR DEMO_OUTDIR IMAGEDIR}
images=${3:?usage: fusion-images.sh DEPVR DEMO_OUTDIR IMAGEDIR}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$images"
pots=(--reference "$demo/pots/reference.nii.gz" --dependent "$demo/pots/dependent.nii.gz"
  --view anterior --elevation 45 --size 320x320 --step 0.5
  --ref-opacity "0.3:0,0.55:0.35,0.65:0.35,0.9:1"
  --ref-color "0.3:0.1:0.7:0.1,0.7:0.1:0.7:0.1,0.9:0.85:0.85:0.85,1:0.85:0.85:0.85"
  --dep-sigmoid 0.3,20 --dep-sigmoid-max 0.4 --dep-color "0.1:0:0:0,0.7:1:1:1")
mri="$(bash "$here/../Data/mricron-data.sh")/ch2bet.nii.gz"
real=(--reference "$mri" --dependent "$demo/real/pet.nii.gz" --transform "$demo/real/T.tfm" --size 320x320
  --dep-sigmoid 5,2 --dep-sigmoid-max 0.7 --dep-color "2:0:0:0,6.5:1:1:1"
  --view left --azimuth -30 --cursor 20,-10,15 --clip-plane "x<cursor")
for fusion in hsv perceptual; do
  "$depvr" render "${pots[@]}" --fusion "$fusion" --with-slices -o "$images/fusion_pots_$fusion.png"
  "$depvr" render "${real[@]}" --fusion "$fusion" --with-slices -o "$images/fusion_real_$fusion.png"
done
# The pictures only: their sidecars name this machine's paths.
rm -f "$images"/fusion_pots_*.json "$images"/fusion_real_*.json
