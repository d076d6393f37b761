#!/usr/bin/env bash
# depvr cohort's front refuses bad input with one 'depvr: error:' line and exit 2, before Snakemake
# starts: a missing dataset, a folder without subjects, a manifest row without its files' columns,
# a missing or broken study scene, snakemake absent, an unknown profile, a missing --out; and an
# installed workflow (bin/../share/depvr/cohort) is preferred to the source tree's.
# Usage: cohort-front-test.sh DEPVR WORK
set -uo pipefail
depvr=${1:?}; work=${2:?}
rm -rf "$work"; mkdir -p "$work/empty" "$work/one/sub-01/anat" "$work/one/sub-01/pet" "$work/nosnake"
touch "$work/one/sub-01/anat/sub-01_T1w.nii.gz" "$work/one/sub-01/pet/sub-01_pet.nii.gz"
printf 'subject,reference\n01,a.nii.gz\n' >"$work/bad.csv"
echo '{"size": "128x128", "cohort": {"views": ["sideways"]}}' >"$work/badscene.json"
ln -s "$(command -v python3)" "$work/nosnake/python3"
failures=0
expect() { # expect WHAT TEXT -- command...
  local what=$1 text=$2; shift 3
  local err status
  err=$("$@" 2>&1 >/dev/null); status=$?
  local lines; lines=$(grep -c . <<<"$err")
  if [[ $status -ne 2 || $lines -ne 1 || $err != "depvr: error: "*"$text"* ]]; then
    echo "FAIL: $what: exit $status, stderr: $err (expected exit 2 and one line with '$text')"
    failures=$((failures + 1))
  else
    echo "ok: $what: $err"
  fi
}
expect "missing dataset" "no such dataset folder" -- "$depvr" cohort run "$work/nowhere" --out "$work/o"
expect "no subjects" "no subjects found" -- "$depvr" cohort run "$work/empty" --out "$work/o"
expect "bad manifest" "no dependent" -- "$depvr" cohort run --manifest "$work/bad.csv" --out "$work/o"
expect "missing scene" "no such file" -- "$depvr" cohort run "$work/one" --scene "$work/none.json" --out "$work/o"
expect "snakemake absent" "snakemake not found" -- env PATH="$work/nosnake" "$depvr" cohort run "$work/one" --out "$work/o"
expect "unknown profile" "no such profile" -- "$depvr" cohort run "$work/one" --profile nosuch --out "$work/o"
expect "no --out" "--out is required" -- "$depvr" cohort run "$work/one"
expect "unknown subcommand" "unknown subcommand" -- "$depvr" cohort frob
expect "simulate without OUT" "needs N and OUT" -- "$depvr" cohort simulate 3
expect "broken scene" "cohort.views must be a list" -- "$depvr" cohort run "$work/one" --scene "$work/badscene.json" --out "$work/o2"
[[ -e $work/o2/derivatives ]] && { echo "FAIL: broken scene: outputs written"; failures=$((failures + 1)); }
# Discovery: sessions give one entry each, .nii and .nii.gz both count, a subject without a PET
# is left out, *_desc-true_xfm.tfm is the true transform and another *_xfm.tfm a given one; a
# manifest's relative paths are relative to the manifest.
b=$work/bids
mkdir -p "$b/sub-01/ses-1/anat" "$b/sub-01/ses-1/pet" "$b/sub-01/ses-2/anat" "$b/sub-01/ses-2/pet" \
  "$b/sub-02/anat" "$b/sub-02/pet" "$b/sub-03/anat" "$b/m/data"
touch "$b/sub-01/ses-1/anat/sub-01_ses-1_T1w.nii.gz" "$b/sub-01/ses-1/pet/sub-01_ses-1_pet.nii.gz" \
  "$b/sub-01/ses-2/anat/sub-01_ses-2_T1w.nii" "$b/sub-01/ses-2/pet/sub-01_ses-2_pet.nii" \
  "$b/sub-02/anat/sub-02_T1w.nii.gz" "$b/sub-02/pet/sub-02_pet.nii.gz" "$b/sub-03/anat/sub-03_T1w.nii.gz" \
  "$b/sub-02/pet/sub-02_desc-true_xfm.tfm" "$b/sub-02/pet/sub-02_xfm.tfm"
printf 'subject,reference,dependent,true_transform\nA1,data/t1.nii.gz,data/pet.nii.gz,data/T.tfm\n' >"$b/m/m.csv"
if ! python3 - "$(dirname "$0")/../../Applications/Cohort/scripts" "$b" <<'PY'
import os, sys
sys.path.insert(0, sys.argv[1])
import cohort_dataset
b = sys.argv[2]
s = cohort_dataset.find_subjects(b)
assert list(s) == ["sub-01_ses-1", "sub-01_ses-2", "sub-02"], list(s)
assert s["sub-01_ses-2"]["reference"].endswith("sub-01_ses-2_T1w.nii"), s
assert s["sub-02"]["true_transform"].endswith("_desc-true_xfm.tfm") and s["sub-02"]["transform"].endswith("sub-02_xfm.tfm"), s
assert "transform" not in s["sub-01_ses-1"] and "true_transform" not in s["sub-01_ses-1"], s
m = cohort_dataset.find_subjects("", b + "/m/m.csv")
assert list(m) == ["sub-A1"] and m["sub-A1"]["dependent"] == os.path.join(b, "m", "data", "pet.nii.gz"), m
assert m["sub-A1"]["true_transform"] == os.path.join(b, "m", "data", "T.tfm") and "transform" not in m["sub-A1"], m
PY
then
  echo "FAIL: discovery"; failures=$((failures + 1))
else
  echo "ok: BIDS discovery (sessions, .nii, transforms) and manifest paths"
fi
# Installed beside bin/ (bin/../share/depvr/cohort), the workflow there is the one run, before the
# source tree's: a copy whose Snakefile only says where it is.
mkdir -p "$work/prefix/bin" "$work/prefix/share/depvr/cohort"
cp "$depvr" "$work/prefix/bin/depvr"
cp -r "$(dirname "$0")/../../Applications/Cohort/scripts" "$work/prefix/share/depvr/cohort/"
echo 'print("INSTALLED WORKFLOW " + workflow.basedir)' >"$work/prefix/share/depvr/cohort/Snakefile"
out=$("$work/prefix/bin/depvr" cohort run "$work/one" --out "$work/o3" -- --dry-run 2>&1) || true
if [[ $out != *"INSTALLED WORKFLOW "*"/prefix/share/depvr/cohort"* ]]; then
  echo "FAIL: the installed workflow was not the one run: $out"; failures=$((failures + 1))
else
  echo "ok: the installed workflow is found beside bin/"
fi
[[ $failures -eq 0 ]]
