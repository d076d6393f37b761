# Per-cohort rules: the BIDS-derivatives description and the report.


rule dataset_description:
    output:
        OUT + "/dataset_description.json",
    params:
        version=VERSION,
    shell:
        "{PY} {SCRIPTS}/make_report.py --out {OUT} --scene {SCENE} --version {params.version} --description-only"


def subject_outputs(sub):
    d = OUT + "/" + sub
    files = [d + "/xfm/%s_from-T1w_to-pet_xfm.json" % sub, d + "/slices/%s_slices.png" % sub]
    files += [d + "/render/%s_view-%s_render.png" % (sub, v) for v in VIEWS]
    files += [d + "/pick/%s_landmark-%s_pick.json" % (sub, l) for l in LANDMARKS]
    return files


rule report:
    input:
        OUT + "/dataset_description.json",
        [f for sub in SUBJECTS for f in subject_outputs(sub)],
    output:
        html=OUT + "/report.html",
        table=OUT + "/cohort.tsv",
    params:
        dataset=config.get("dataset", ""),
        manifest=config.get("manifest", ""),
        version=VERSION,
    shell:
        "{PY} {SCRIPTS}/make_report.py --out {OUT} --dataset '{params.dataset}' --manifest '{params.manifest}'"
        " --scene {SCENE} --version {params.version}"
