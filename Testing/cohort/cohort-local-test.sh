#!/usr/bin/env bash
# The cohort workflow on this machine (issue 25), over the fixture's 3-subject BIDS cohort:
#  1. a run with one job at a time (A) writes every output and a BIDS-derivatives description;
#  2. a second run with nothing changed starts no job and touches no file;
#  3. a changed study scene re-renders (scene, render, slices, pick) and does not re-register;
#  4. a run with two cores (B, jobs in parallel) gives A's bytes (compare_outputs.py: all files
#     byte for byte but logs/, report.html and the timing keys of the sidecars);
#  5. --keep-going over a manifest with a broken subject (its PET is not an image) and a subject
#     with a given transform: the good one completes, the report lists the broken one with its
#     one-line error, the run exits non-zero;
#  6. the reports in headless Chromium (check_report.py): rows, values, sorting, a non-blank
#     screenshot.
# Usage: cohort-local-test.sh DEPVR DATA WORK SOURCE_DIR
set -euo pipefail
depvr=${1:?}; data=${2:?}; work=${3:?}; here=${4:?}/Testing/cohort
rm -rf "$work"; mkdir -p "$work"
scene=$work/scene.json
cp "$here/test-scene.json" "$scene"
reg=(--register-args "--samples 20000")
run() { "$depvr" cohort run "$data" --scene "$scene" "${reg[@]}" "$@"; }
d=derivatives/depvr

echo "== 1. run A, one job at a time"
run --out "$work/A" --cores 1 >"$work/A1.log" 2>&1 || { tail -30 "$work/A1.log"; exit 1; }
for s in sub-01 sub-02 sub-03; do
  for f in xfm/${s}_from-T1w_to-pet_xfm.tfm xfm/${s}_from-T1w_to-pet_xfm.json scene/${s}_scene.json \
    render/${s}_view-left_render.png render/${s}_view-superior_render.png render/${s}_view-left_render.json \
    slices/${s}_slices.png pick/${s}_landmark-centre_pick.json logs/${s}_register.log; do
    [[ -s $work/A/$d/$s/$f ]] || { echo "FAIL: no $s/$f"; exit 1; }
  done
done
python3 - "$work/A/$d" "$("$depvr" --version)" <<'PY'
import json, sys
d, version = sys.argv[1], sys.argv[2].split()[-1]
desc = json.load(open(d + "/dataset_description.json"))
assert desc["DatasetType"] == "derivative" and desc["BIDSVersion"] and desc["Name"], desc
assert desc["GeneratedBy"][0]["Name"] == "depvr" and desc["GeneratedBy"][0]["Version"] == version, desc
# The per-subject override (sub-02: zoom 1.2) reached sub-02's scene and render only.
for s, zoom in (("sub-01", None), ("sub-02", 1.2)):
    scene = json.load(open("%s/%s/scene/%s_scene.json" % (d, s, s)))
    assert scene.get("zoom") == zoom and "cohort" not in scene and scene["size"] == "128x128", scene
print("ok: derivatives description (depvr %s), per-subject scene overrides" % version)
PY
stamp() { find "$work/A/$d" -path '*/logs' -prune -o -type f -printf '%P %T@\n' | sort; }

echo "== 2. nothing changed: no job"
before=$(stamp)
run --out "$work/A" --cores 1 >"$work/A2.log" 2>&1
grep -q "Nothing to be done" "$work/A2.log" || { echo "FAIL: the second run did something:"; cat "$work/A2.log"; exit 1; }
! grep -qE "^(local)?rule " "$work/A2.log" || { echo "FAIL: the second run started jobs"; exit 1; }
[[ $(stamp) == "$before" ]] || { echo "FAIL: the second run changed files"; exit 1; }

echo "== 3. scene changed: re-render, no re-registration"
python3 - "$scene" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); s["azimuth"] = 20; json.dump(s, open(sys.argv[1], "w"), indent=2)
PY
xfm_before=$(stat -c %Y.%y "$work/A/$d"/sub-0?/xfm/*)
png_before=$(md5sum "$work/A/$d/sub-01/render/sub-01_view-left_render.png")
run --out "$work/A" --cores 1 >"$work/A3.log" 2>&1 || { tail -30 "$work/A3.log"; exit 1; }
! grep -q "^rule register" "$work/A3.log" || { echo "FAIL: a scene change re-registered"; exit 1; }
[[ $(grep -c "^rule render" "$work/A3.log") -eq 6 ]] || { echo "FAIL: not 6 renders after the scene change"; exit 1; }
[[ $(stat -c %Y.%y "$work/A/$d"/sub-0?/xfm/*) == "$xfm_before" ]] || { echo "FAIL: transforms rewritten"; exit 1; }
[[ $(md5sum "$work/A/$d/sub-01/render/sub-01_view-left_render.png") != "$png_before" ]] ||
  { echo "FAIL: the render did not change with the azimuth"; exit 1; }

echo "== 4. run B, two cores: A's bytes"
run --out "$work/B" --cores 2 >"$work/B.log" 2>&1 || { tail -30 "$work/B.log"; exit 1; }
python3 "$here/compare_outputs.py" "$work/A" "$work/B"

echo "== 5. --keep-going with a broken subject"
mkdir -p "$work/C-in"
echo "not an image" | gzip >"$work/C-in/broken_pet.nii.gz"
cat >"$work/C-in/manifest.csv" <<CSV
subject,reference,dependent,transform,true_transform
01,$data/sub-01/anat/sub-01_T1w.nii.gz,$data/sub-01/pet/sub-01_pet.nii.gz,$work/A/$d/sub-01/xfm/sub-01_from-T1w_to-pet_xfm.tfm,
02,$data/sub-02/anat/sub-02_T1w.nii.gz,broken_pet.nii.gz,,
CSV
status=0
"$depvr" cohort run --manifest "$work/C-in/manifest.csv" --scene "$scene" --out "$work/C" --cores 2 --keep-going \
  >"$work/C.log" 2>&1 || status=$?
[[ $status -ne 0 ]] || { echo "FAIL: a run with a broken subject exited 0"; exit 1; }
tsv=$work/C/$d/cohort.tsv
[[ -s $work/C/$d/report.html && -s $tsv ]] || { echo "FAIL: no report after --keep-going"; tail -20 "$work/C.log"; exit 1; }
grep -qP '^sub-01\tok\t' "$tsv" || { echo "FAIL: sub-01 not ok:"; cat "$tsv"; exit 1; }
grep -qP '^sub-02\tfailed\t.*\tregister: depvr: error: .*broken_pet' "$tsv" || { echo "FAIL: sub-02's error:"; cat "$tsv"; exit 1; }
# The given transform was used as it is (no registration for sub-01).
cmp "$work/C/$d/sub-01/xfm/sub-01_from-T1w_to-pet_xfm.tfm" "$work/A/$d/sub-01/xfm/sub-01_from-T1w_to-pet_xfm.tfm"
cmp "$work/C/$d/sub-01/render/sub-01_view-left_render.png" "$work/A/$d/sub-01/render/sub-01_view-left_render.png"

echo "== 6. the reports in headless Chromium"
python3 "$here/check_report.py" "$work/A/$d/report.html" --subjects sub-01,sub-02,sub-03 --shot "$work/A-report.png"
python3 "$here/check_report.py" "$work/C/$d/report.html" --subjects sub-01,sub-02 --failed "sub-02=broken_pet" \
  --quick
echo "ok: cohort local run"
