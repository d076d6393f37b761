#!/usr/bin/env bash
# Refactoring check: writes the demo, the real pair's renders and the figures with one depvr
# binary, then (with two directories) compares two such runs byte for byte. Sidecars are compared
# as JSON without their timings and with each run's folder taken out of paths, numbers to 1e-12
# relative. Registration outputs (.tfm, the resampled PET, its T.json) are left out: ITK's
# multi-threaded metric does not give the same last bits run to run, and what is rendered from
# them differs only that far (the pictures have been byte-identical across runs).
# Usage: scripts/same-bytes.sh run DEPVR OUTDIR     writes the outputs
#        scripts/same-bytes.sh compare DIR_A DIR_B  exit 0 when they agree
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
case "${1:-}" in
run)
  depvr=$2 out=$3
  mkdir -p "$out"
  bash "$here/../Data/demo.sh" "$depvr" "$out" > /dev/null
  real="$out/real"
  mri="$(bash "$here/../Data/mricron-data.sh")/ch2bet.nii.gz"
  common=(--reference "$mri" --dependent "$real/pet.nii.gz" --transform "$real/T.tfm" --size 256x256
    --dep-sigmoid 5,2 --dep-sigmoid-max 0.7 --dep-color "2:0:0:0,6.5:1:1:1")
  i=0
  while read -r extra; do
    i=$((i + 1))
    # shellcheck disable=SC2086
    "$depvr" render "${common[@]}" $extra -o "$out/extra_$i.png" --output-depth "$out/extra_$i.depth.nrrd" \
      --output-termination "$out/extra_$i.term.nrrd" --output-reference "$out/extra_$i.ref.nrrd"
  done <<'LIST'
--view anterior --elevation 30 --azimuth 20
--view superior --mode reference --step 1
--view left --depth-limit two-pass --threshold 0.99
--view right --mode independent --skipping off
--view posterior --dep-composite mip
--view left --dep-composite intermix --clip-box -40,40,-60,60,-20,60
--view anterior --search-depth 8 --cut-box 0,90,-120,0,0,90
--view inferior --fusion weighted --weights 0.5,0.5 --shading off --vectorize off
--view left --ref-window 20,80 --gradient-weight 0.7 --dep-window 2,8 --ref-window-mode zero
LIST
  "$depvr" figures --output-dir "$out/figures" --templates "$(bash "$here/../Data/mricron-data.sh")" > /dev/null
  ;;
compare)
  a=$2 b=$3 bad=0
  while IFS= read -r f; do
    rel=${f#"$a"/}
    if [ ! -f "$b/$rel" ]; then echo "missing in $b: $rel"; bad=1; continue; fi
    case "$f" in
    *.tfm | */pet_on_mri.nii.gz | */T.json) continue ;;
    *.json)
      python3 - "$f" "$b/$rel" "$a" "$b" <<'PY' || { echo "differs: $rel"; bad=1; }
import json, math, sys
def strip(x, root):
    if isinstance(x, dict):
        return {k: strip(v, root) for k, v in x.items()
                if not (k.endswith("_ms") or "timings" in k or "milliseconds" in k or k.startswith("peak_rss"))}
    if isinstance(x, list):
        return [strip(v, root) for v in x]
    if isinstance(x, str):
        return x.replace(root, "OUT")
    return x
def same(a, b):
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)
    return a == b
a = strip(json.load(open(sys.argv[1])), sys.argv[3])
b = strip(json.load(open(sys.argv[2])), sys.argv[4])
sys.exit(0 if same(a, b) else 1)
PY
      ;;
    *) cmp -s "$f" "$b/$rel" || { echo "differs: $rel"; bad=1; } ;;
    esac
  done < <(find "$a" -type f | sort)
  [ $bad -eq 0 ] && echo "same bytes: $(find "$a" -type f | wc -l) files"
  exit $bad
  ;;
*) echo "usage: same-bytes.sh run DEPVR OUTDIR | compare DIR_A DIR_B" >&2; exit 2 ;;
esac
