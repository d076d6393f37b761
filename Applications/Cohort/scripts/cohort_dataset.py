#!/usr/bin/env python3
"""The subjects of a cohort: a BIDS-style folder or a CSV manifest (standard library only).

BIDS: sub-*/[ses-*/]anat/*_T1w.nii[.gz] is the reference, sub-*/[ses-*/]pet/*_pet.nii[.gz] the
dependent; a known true transform (reference point -> dependent point, for the target registration
error) is *_desc-true_xfm.tfm in the pet folder, a given transform (no registration) *_xfm.tfm.
Manifest: a CSV with a header naming at least subject, reference, dependent; optional transform
(use it instead of registering) and true_transform; relative paths are relative to the manifest.

Used by the Snakefile (import) and by 'depvr cohort run' to check a dataset before Snakemake
starts ('python3 cohort_dataset.py --check DATASET [--manifest M] [--scene S]': one line, exit 2 on error).
"""
import csv
import glob
import os
import re
import sys

SUBJECT_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]*$")


class DatasetError(Exception):
    """A dataset the workflow cannot run: one line that says why."""


def _first(pattern_list):
    found = []
    for pattern in pattern_list:
        found.extend(glob.glob(pattern))
    return sorted(found)


def _bids_subjects(root):
    subjects = {}
    for sub in sorted(glob.glob(os.path.join(root, "sub-*"))):
        if not os.path.isdir(sub):
            continue
        name = os.path.basename(sub)
        sessions = sorted(d for d in glob.glob(os.path.join(sub, "ses-*")) if os.path.isdir(d))
        for folder in [sub] + sessions:
            anat = _first([os.path.join(folder, "anat", "*_T1w.nii.gz"), os.path.join(folder, "anat", "*_T1w.nii")])
            pet = _first([os.path.join(folder, "pet", "*_pet.nii.gz"), os.path.join(folder, "pet", "*_pet.nii")])
            if not anat or not pet:
                continue
            key = name if folder == sub else name + "_" + os.path.basename(folder)
            entry = {"reference": os.path.abspath(anat[0]), "dependent": os.path.abspath(pet[0])}
            true = _first([os.path.join(folder, "pet", "*_desc-true_xfm.tfm")])
            given = [p for p in _first([os.path.join(folder, "pet", "*_xfm.tfm")]) if "_desc-true_" not in p]
            if true:
                entry["true_transform"] = os.path.abspath(true[0])
            if given:
                entry["transform"] = os.path.abspath(given[0])
            subjects[key] = entry
    return subjects


def _manifest_subjects(path):
    base = os.path.dirname(os.path.abspath(path))
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise DatasetError("manifest %s: %s" % (path, e.strerror))
    except (csv.Error, UnicodeDecodeError) as e:
        raise DatasetError("manifest %s: not a CSV file (%s)" % (path, e))
    subjects = {}
    for number, row in enumerate(rows, start=2):
        missing = [k for k in ("subject", "reference", "dependent") if not (row.get(k) or "").strip()]
        if missing:
            raise DatasetError("manifest %s line %d: no %s" % (path, number, ", ".join(missing)))
        name = row["subject"].strip()
        if not name.startswith("sub-"):
            name = "sub-" + name
        if not SUBJECT_ID.match(name):
            raise DatasetError("manifest %s line %d: subject '%s' is not a BIDS label (letters, digits, - and _)"
                               % (path, number, row["subject"]))
        if name in subjects:
            raise DatasetError("manifest %s line %d: subject '%s' appears twice" % (path, number, name))
        entry = {}
        for key in ("reference", "dependent", "transform", "true_transform"):
            value = (row.get(key) or "").strip()
            if value:
                entry[key] = os.path.abspath(os.path.join(base, value))
        subjects[name] = entry
    return subjects


def find_subjects(dataset, manifest=""):
    """{subject: {reference, dependent[, transform][, true_transform]}} (absolute paths), sorted."""
    if manifest:
        if not os.path.isfile(manifest):
            raise DatasetError("manifest %s: no such file" % manifest)
        subjects = _manifest_subjects(manifest)
    else:
        if not dataset or not os.path.isdir(dataset):
            raise DatasetError("dataset %s: no such folder" % dataset)
        subjects = _bids_subjects(dataset)
    if not subjects:
        where = ("manifest " + manifest) if manifest else ("dataset " + dataset)
        raise DatasetError("%s: no subjects found (expected sub-*/[ses-*/]anat/*_T1w.nii[.gz] with "
                           "sub-*/[ses-*/]pet/*_pet.nii[.gz], or manifest rows)" % where)
    return dict(sorted(subjects.items()))


def main(argv):
    if len(argv) < 2 or argv[0] != "--check":
        print("usage: cohort_dataset.py --check DATASET [--manifest M] [--scene S]", file=sys.stderr)
        return 2
    dataset, options = argv[1], dict(zip(argv[2::2], argv[3::2]))
    try:
        subjects = find_subjects(dataset, options.get("--manifest", ""))
        if options.get("--scene"):
            sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
            import cohort_scene
            try:
                cohort_scene.read_plan(options["--scene"])
            except cohort_scene.SceneError as e:
                raise DatasetError(str(e))
    except DatasetError as e:
        print("depvr: error: " + str(e), file=sys.stderr)
        return 2
    print("%d subject(s): %s" % (len(subjects), " ".join(subjects)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
