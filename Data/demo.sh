#!/usr/bin/env bash
# The main job on built-in data: the thesis' pots phantom (section 5.1.1.2) and the four panels
# of its figure 5.3. Usage: Data/demo.sh DEPVR OUTDIR
set -euo pipefail
depvr=${1:?usage: demo.sh DEPVR OUTDIR}
out=${2:?usage: demo.sh DEPVR OUTDIR}
mkdir -p "$out"
data="$out/pots"
if [ ! -f "$data/reference.nii.gz" ] || [ ! -f "$data/dependent.nii.gz" ]; then
  "$depvr" phantom pots --output-dir "$data"
fi
# Pots (value 1) opaque and grey, the cooling tubes (0.6) green and nearly opaque; the heat
# with the thesis' S-shaped opacity: cold air almost transparent, hot parts opaque.
common=(--reference "$data/reference.nii.gz" --dependent "$data/dependent.nii.gz"
  --view anterior --elevation 45 --size 512x512 --step 0.5
  --ref-opacity "0.3:0,0.55:0.35,0.65:0.35,0.9:1"
  --ref-color "0.3:0.1:0.7:0.1,0.7:0.1:0.7:0.1,0.9:0.85:0.85:0.85,1:0.85:0.85:0.85"
  --dep-sigmoid 0.3,20 --dep-sigmoid-max 0.4 --dep-color "0.1:0:0:0,0.7:1:1:1")
"$depvr" render "${common[@]}" --mode independent -o "$out/pots_a_independent.png"
"$depvr" render "${common[@]}" --mode fused --fusion hsv -o "$out/pots_b_fused.png"
"$depvr" render "${common[@]}" --mode dependent -o "$out/pots_c_dependent.png"
"$depvr" render "${common[@]}" --mode fused --fusion weighted --weights 0.4,1.0 -o "$out/pots_d_fused_weighted.png"
for f in pots_a_independent pots_b_fused pots_c_dependent pots_d_fused_weighted; do
  echo "$out/$f.png  (sidecar $out/$f.json)"
done
# The real pair (Debian's mricron-data): simulated PET, registration, fused views.
bash "$(dirname "$0")/demo-real.sh" "$depvr" "$out"
