#!/usr/bin/env python3
"""A subject with a given transform (manifest 'transform' column, or *_xfm.tfm in BIDS): copy it
as the subject's transform and write the sidecar register would, saying it was given (no metric)."""
import json
import os
import shutil
import sys

source, tfm, sidecar = sys.argv[1:4]
shutil.copyfile(source, tfm + ".tmp")
os.replace(tfm + ".tmp", tfm)
with open(sidecar + ".tmp", "w") as f:
    json.dump({"command": "given transform", "given_transform": source, "transform": tfm}, f, indent=2)
    f.write("\n")
os.replace(sidecar + ".tmp", sidecar)
