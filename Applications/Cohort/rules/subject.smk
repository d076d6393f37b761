# Per-subject rules. Registration reads the volumes (and the true transform) only; the views read
# the subject's scene, which is made from the study scene: a scene change re-renders, it does not
# re-register.

D = OUT + "/{sub}"


def register_command(wildcards, input, output):
    s = subject(wildcards)
    if "transform" in s:
        # A given transform (manifest or *_xfm.tfm): no registration, the file is used as it is.
        return "%s %s/given_transform.py %s %s %s" % (PY, SCRIPTS, s["transform"], output.tfm, output.json)
    cmd = [DEPVR, "register", "--fixed", s["reference"], "--moving", s["dependent"], "-o", output.tfm,
           "--threads", "1"]
    if "true_transform" in s:
        cmd += ["--true-transform", s["true_transform"]]
    return " ".join(cmd) + " " + config.get("register_args", "")


rule register:
    input:
        reference=lambda w: subject(w)["reference"],
        dependent=lambda w: subject(w)["dependent"],
        extra=lambda w: [subject(w)[k] for k in ("transform", "true_transform") if k in subject(w)],
    output:
        tfm=D + "/xfm/{sub}_from-T1w_to-pet_xfm.tfm",
        json=D + "/xfm/{sub}_from-T1w_to-pet_xfm.json",
    log:
        D + "/logs/{sub}_register.log",
    benchmark:
        D + "/logs/{sub}_register.benchmark.tsv"
    params:
        cmd=lambda w, input, output: register_command(w, input, output),
    # One thread: ITK's multi-threaded Mattes metric sums in a thread-dependent order, so two
    # threads give transforms that differ in their last bits from run to run (measured: two runs
    # of --threads 2 differ, --threads 1 does not).
    threads: 1
    resources:
        mem_mb=lambda w: int(200 + 8 * pair_megabytes(w)),
        runtime=lambda w: 10 + int(pair_megabytes(w) / 4),
    shell:
        "{params.cmd} > {log} 2>&1"


rule scene:
    input:
        study=SCENE,
    output:
        D + "/scene/{sub}_scene.json",
    log:
        D + "/logs/{sub}_scene.log",
    shell:
        "{PY} {SCRIPTS}/cohort_scene.py {input.study} {wildcards.sub} {output} > {log} 2>&1"


rule render:
    input:
        reference=lambda w: subject(w)["reference"],
        dependent=lambda w: subject(w)["dependent"],
        tfm=D + "/xfm/{sub}_from-T1w_to-pet_xfm.tfm",
        scene=D + "/scene/{sub}_scene.json",
    output:
        png=D + "/render/{sub}_view-{view}_render.png",
        json=D + "/render/{sub}_view-{view}_render.json",
    log:
        D + "/logs/{sub}_view-{view}_render.log",
    benchmark:
        D + "/logs/{sub}_view-{view}_render.benchmark.tsv"
    threads: lambda w: int(config.get("render_threads", 2))
    resources:
        mem_mb=lambda w: int(200 + 6 * pair_megabytes(w)),
        runtime=5,
    shell:
        "{DEPVR} render --scene {input.scene} --reference {input.reference} --dependent {input.dependent}"
        " --transform {input.tfm} --view {wildcards.view} --threads {threads} -o {output.png} > {log} 2>&1"


rule slices:
    input:
        reference=lambda w: subject(w)["reference"],
        dependent=lambda w: subject(w)["dependent"],
        tfm=D + "/xfm/{sub}_from-T1w_to-pet_xfm.tfm",
        scene=D + "/scene/{sub}_scene.json",
    output:
        png=D + "/slices/{sub}_slices.png",
        json=D + "/slices/{sub}_slices.json",
    log:
        D + "/logs/{sub}_slices.log",
    benchmark:
        D + "/logs/{sub}_slices.benchmark.tsv"
    params:
        cursor=lambda w: cohort_scene.subject_cursor(SCENE, w.sub),
    threads: 1
    resources:
        mem_mb=lambda w: int(200 + 4 * pair_megabytes(w)),
        runtime=5,
    shell:
        "{DEPVR} slices --reference {input.reference} --dependent {input.dependent} --transform {input.tfm}"
        " {params.cursor} -o {output.png} > {log} 2>&1"


rule pick:
    input:
        reference=lambda w: subject(w)["reference"],
        dependent=lambda w: subject(w)["dependent"],
        tfm=D + "/xfm/{sub}_from-T1w_to-pet_xfm.tfm",
        scene=D + "/scene/{sub}_scene.json",
    output:
        D + "/pick/{sub}_landmark-{landmark}_pick.json",
    log:
        D + "/logs/{sub}_landmark-{landmark}_pick.log",
    benchmark:
        D + "/logs/{sub}_landmark-{landmark}_pick.benchmark.tsv"
    params:
        view=lambda w: LANDMARKS[w.landmark]["view"],
        pixel=lambda w: LANDMARKS[w.landmark]["pixel"],
    threads: 1
    resources:
        mem_mb=lambda w: int(200 + 6 * pair_megabytes(w)),
        runtime=5,
    shell:
        "{DEPVR} pick --scene {input.scene} --reference {input.reference} --dependent {input.dependent}"
        " --transform {input.tfm} --view {params.view} --pixel {params.pixel} --threads 1"
        " > {output}.tmp 2> {log} && mv {output}.tmp {output}"
