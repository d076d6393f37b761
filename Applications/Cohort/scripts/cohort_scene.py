#!/usr/bin/env python3
"""The study scene of a cohort and each subject's scene (standard library only).

A study scene is what 'depvr render --scene' reads (long option names as keys) plus an optional
"cohort" object that the workflow reads and never passes on:
  "cohort": {
    "views": ["left", "right", "superior"],         the renders per subject (named views)
    "cursor": "X,Y,Z",                              LPS mm, for the slices (default: the centre)
    "landmarks": {"centre": {"view": "left", "pixel": "U,V"}},   pick at these pixels
    "subjects": {"sub-02": {"zoom": 1.2}, ...}      per-subject overrides of render keys (and
                                                    of "cursor")
  }
'cohort_scene.py STUDY SUBJECT OUT' writes SUBJECT's scene: the render keys with that subject's
overrides, keys sorted (the same study scene gives the same bytes).
"""
import json
import os
import re
import sys

VIEWS = ("right", "left", "anterior", "posterior", "superior", "inferior")
NAME = re.compile(r"^[A-Za-z0-9]+$")


class SceneError(Exception):
    """A study scene the workflow cannot use: one line that says why."""


def _load(path):
    try:
        with open(path) as f:
            scene = json.load(f)
    except OSError as e:
        raise SceneError("scene %s: %s" % (path, e.strerror))
    except ValueError as e:
        raise SceneError("scene %s: not JSON (%s)" % (path, e))
    if not isinstance(scene, dict):
        raise SceneError("scene %s: not a JSON object of option names and values" % path)
    cohort = scene.get("cohort", {})
    if not isinstance(cohort, dict):
        raise SceneError("scene %s: \"cohort\" must be an object" % path)
    return scene, cohort


def _size(scene):
    m = re.match(r"^(\d+)x(\d+)$", str(scene.get("size", "512x512")))
    return (int(m.group(1)), int(m.group(2))) if m else (512, 512)


def read_plan(path):
    """{"views": [...], "landmarks": {name: {"view", "pixel"}}} of a study scene, checked."""
    scene, cohort = _load(path)
    views = cohort.get("views", ["left", "right", "superior"])
    if not isinstance(views, list) or not views or any(v not in VIEWS for v in views) or len(set(views)) != len(views):
        raise SceneError("scene %s: cohort.views must be a list of distinct view names (%s)" % (path, ", ".join(VIEWS)))
    w, h = _size(scene)
    landmarks = cohort.get("landmarks", {"centre": {"view": views[0], "pixel": "%d,%d" % (w // 2, h // 2)}})
    if not isinstance(landmarks, dict):
        raise SceneError("scene %s: cohort.landmarks must be an object of name: {view, pixel}" % path)
    plan = {}
    for name, mark in landmarks.items():
        if not NAME.match(name) or not isinstance(mark, dict) or mark.get("view", views[0]) not in VIEWS or \
                not re.match(r"^\d+,\d+$", str(mark.get("pixel", ""))):
            raise SceneError("scene %s: landmark '%s' needs a name of letters and digits, a view and a pixel \"U,V\""
                             % (path, name))
        plan[name] = {"view": mark.get("view", views[0]), "pixel": str(mark["pixel"])}
    subjects = cohort.get("subjects", {})
    if not isinstance(subjects, dict) or any(not isinstance(v, dict) for v in subjects.values()):
        raise SceneError("scene %s: cohort.subjects must be an object of subject: {overrides}" % path)
    return {"views": views, "landmarks": plan}


def subject_scene(path, subject):
    scene, cohort = _load(path)
    merged = {k: v for k, v in scene.items() if k != "cohort"}
    merged.update({k: v for k, v in cohort.get("subjects", {}).get(subject, {}).items() if k != "cursor"})
    return merged


def subject_cursor(path, subject):
    """'--cursor X,Y,Z' for the slices of a subject, or '' (the slices' default: the centre)."""
    _, cohort = _load(path)
    cursor = cohort.get("subjects", {}).get(subject, {}).get("cursor", cohort.get("cursor", ""))
    if isinstance(cursor, list):
        cursor = ",".join(repr(float(c)) for c in cursor)
    return "--cursor %s" % cursor if cursor else ""


def main(argv):
    if len(argv) != 3:
        print("usage: cohort_scene.py STUDY_SCENE SUBJECT OUT", file=sys.stderr)
        return 2
    try:
        read_plan(argv[0])
        merged = subject_scene(argv[0], argv[1])
    except SceneError as e:
        print("depvr: error: " + str(e), file=sys.stderr)
        return 2
    tmp = argv[2] + ".tmp"
    with open(tmp, "w") as f:
        json.dump(merged, f, indent=2, sort_keys=True)
        f.write("\n")
    os.replace(tmp, argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
