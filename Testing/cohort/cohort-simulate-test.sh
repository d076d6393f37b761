#!/usr/bin/env bash
# depvr cohort simulate writes a tiny BIDS cohort (3 subjects, 3 mm T1, 4 mm PET) that the other
# cohort tests share (CTest fixture): one T1w, one PET, one true transform per subject, the
# description, the participants' parameters; each subject's misalignment is its own.
# Usage: cohort-simulate-test.sh DEPVR DATA
set -euo pipefail
depvr=${1:?}; data=${2:?}
rm -rf "$data"
"$depvr" cohort simulate 3 "$data" --factor 3 --pet-voxel 4 --fwhm 8 --seed 1
for s in sub-01 sub-02 sub-03; do
  for f in anat/${s}_T1w.nii.gz pet/${s}_pet.nii.gz pet/${s}_pet.json pet/${s}_desc-true_xfm.tfm; do
    [[ -s $data/$s/$f ]] || { echo "FAIL: no $s/$f"; exit 1; }
  done
done
python3 - "$data" <<'PY'
import json, sys
d = sys.argv[1]
desc = json.load(open(d + "/dataset_description.json"))
assert desc["DatasetType"] == "raw" and desc["BIDSVersion"], desc
rows = [l.split("\t") for l in open(d + "/participants.tsv").read().splitlines()]
assert [r[0] for r in rows[1:]] == ["sub-01", "sub-02", "sub-03"], rows
moves = {tuple(r[2:4]) for r in rows[1:]}
assert len(moves) == 3, "the subjects share a misalignment: %s" % moves
# The true transforms differ too (what registration must recover).
tfms = {open("%s/%s/pet/%s_desc-true_xfm.tfm" % (d, s, s)).read() for s in ("sub-01", "sub-02", "sub-03")}
assert len(tfms) == 3
print("ok: 3 subjects, each its own misalignment and pattern")
PY
