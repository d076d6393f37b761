#!/usr/bin/env python3
"""The cohort's report (standard library only): OUT/report.html, one static page (no server, no
network: images and sidecars are relative links, the script and style are inline) with a contact
sheet of every subject's views and slices and a sortable table of the registration metric, TRE,
timings and failures; OUT/cohort.tsv, the same table without timings (the same bytes whatever the
number of jobs or the machine); OUT/dataset_description.json (BIDS derivatives)."""
import html
import json
import os

STEPS = ("register", "render", "slices", "pick")


def write_dataset_description(path, version):
    d = {
        "Name": "depvr cohort: registration, dependent renders, slices and picks",
        "BIDSVersion": "1.8.0",
        "DatasetType": "derivative",
        "GeneratedBy": [{"Name": "depvr", "Version": version,
                         "Description": "depvr cohort workflow (Snakemake): register, render, slices, pick, report"}],
    }
    _write(path, json.dumps(d, indent=2) + "\n")


def _write(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def _json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _seconds(benchmark):
    """Wall seconds of a job from its Snakemake benchmark file, or None."""
    try:
        with open(benchmark) as f:
            lines = f.read().splitlines()
        return float(lines[1].split("\t")[0])
    except (OSError, IndexError, ValueError):
        return None


def _error_line(log):
    """The first 'depvr: error:' line of a job's log, else its last line."""
    try:
        with open(log, errors="replace") as f:
            lines = [l.strip() for l in f.read().splitlines() if l.strip()]
    except OSError:
        return None
    for l in lines:
        if l.startswith("depvr: error:"):
            return l
    return lines[-1] if lines else "failed (empty log)"


def _subject_files(out, sub, views, landmarks):
    d = os.path.join(out, sub)
    files = [("register", os.path.join(d, "xfm", sub + "_from-T1w_to-pet_xfm.json"),
              os.path.join(d, "logs", sub + "_register"))]
    files += [("render", os.path.join(d, "render", "%s_view-%s_render.png" % (sub, v)),
               os.path.join(d, "logs", "%s_view-%s_render" % (sub, v))) for v in views]
    files.append(("slices", os.path.join(d, "slices", sub + "_slices.png"), os.path.join(d, "logs", sub + "_slices")))
    files += [("pick", os.path.join(d, "pick", "%s_landmark-%s_pick.json" % (sub, l)),
               os.path.join(d, "logs", "%s_landmark-%s_pick" % (sub, l))) for l in landmarks]
    return files


def subject_row(out, sub, views, landmarks):
    row = {"subject": sub, "status": "ok", "error": "", "metric": None, "iterations": None, "tre_mean_mm": None,
           "tre_max_mm": None, "register_s": None, "render_s": None, "slices_s": None}
    missing = []
    for step, path, log in _subject_files(out, sub, views, landmarks):
        if not os.path.exists(path):
            missing.append((step, log))
    if missing:
        row["status"] = "failed"
        for step, log in missing:
            line = _error_line(log + ".log")
            if line is not None:
                row["error"] = "%s: %s" % (step, line)
                break
        if not row["error"]:
            row["status"] = "not run"
            row["error"] = "%s: not run (an earlier step failed or the run stopped)" % missing[0][0]
    reg = _json(os.path.join(out, sub, "xfm", sub + "_from-T1w_to-pet_xfm.json"))
    if reg:
        row["metric"] = reg.get("final_metric")
        levels = reg.get("levels")
        if levels:
            row["iterations"] = sum(int(l.get("iterations", 0)) for l in levels)
        tre = reg.get("target_registration_error_mm")
        if tre:
            row["tre_mean_mm"], row["tre_max_mm"] = tre.get("mean"), tre.get("max")
    logs = os.path.join(out, sub, "logs")
    row["register_s"] = _seconds(os.path.join(logs, sub + "_register.benchmark.tsv"))
    renders = [_seconds(os.path.join(logs, "%s_view-%s_render.benchmark.tsv" % (sub, v))) for v in views]
    row["render_s"] = sum(renders) if renders and None not in renders else None
    row["slices_s"] = _seconds(os.path.join(logs, sub + "_slices.benchmark.tsv"))
    # What each landmark's ray meets: the dependent (PET) value at its termination point.
    for name in landmarks:
        pick = _json(os.path.join(out, sub, "pick", "%s_landmark-%s_pick.json" % (sub, name)))
        dependent = (pick or {}).get("dependent") or {}
        row["pick_" + name] = dependent.get("value") if dependent.get("inside") else None
    return row


def _number(v, fmt="%.6g"):
    return "" if v is None else fmt % v


def _table_tsv(rows, landmarks):
    lines = ["\t".join(["subject", "status", "final_metric", "iterations", "tre_mean_mm", "tre_max_mm"] +
                       ["pick_%s_dependent" % l for l in landmarks] + ["error"])]
    for r in rows:
        lines.append("\t".join([r["subject"], r["status"], _number(r["metric"]), _number(r["iterations"], "%d"),
                                _number(r["tre_mean_mm"], "%.4f"), _number(r["tre_max_mm"], "%.4f")] +
                               [_number(r["pick_" + l]) for l in landmarks] + [r["error"].replace("\t", " ")]))
    return "\n".join(lines) + "\n"


STYLE = """
body{font:14px/1.4 sans-serif;margin:1em 2em;background:#fafafa;color:#222}
h1{font-size:1.4em} table{border-collapse:collapse;margin:1em 0}
th,td{border:1px solid #bbb;padding:3px 8px;text-align:right} td.t,th.t{text-align:left}
th{background:#e4e8ee;cursor:pointer;user-select:none} th:hover{background:#cdd6e2}
tr.failed td{background:#fde2e2} tr.notrun td{background:#fff3d6}
.sheet{display:flex;flex-direction:column;gap:10px}
.subject{display:flex;align-items:flex-start;gap:6px;background:#fff;border:1px solid #ccc;padding:6px}
.subject .name{width:9em;font-weight:bold} .subject img{height:128px;background:#000;display:block}
.subject figure{margin:0;text-align:center;font-size:11px} .err{color:#a00;max-width:40em}
.files{font-size:11px;max-width:16em}
"""

SCRIPT = """
(function(){
  var data = JSON.parse(document.getElementById('cohort-data').textContent);
  var rows = data.rows;
  var cols = [['subject','subject','t'],['status','status','t'],['metric','final metric (MI, lower is better)',''],
              ['iterations','iterations',''],['tre_mean_mm','TRE mean (mm)',''],['tre_max_mm','TRE max (mm)','']];
  data.landmarks.forEach(function(l){ cols.push(['pick_' + l, 'PET at ' + l, '']); });
  cols = cols.concat([['register_s','register (s)',''],['render_s','renders (s)',''],['slices_s','slices (s)',''],
                      ['error','error','t']]);
  var table = document.getElementById('cohort-table');
  var head = table.createTHead().insertRow();
  cols.forEach(function(c, i){
    var th = document.createElement('th'); th.textContent = c[1]; th.className = c[2]; th.dataset.key = c[0];
    th.addEventListener('click', function(){ sortBy(c[0]); }); head.appendChild(th);
  });
  var body = table.createTBody();
  var order = {key: 'subject', up: true};
  function fmt(v, k){
    if (v === null || v === undefined) return '';
    if (typeof v === 'number') return (k === 'iterations') ? String(v) : (k.slice(-2) === '_s' ? v.toFixed(2) : v.toPrecision(4));
    return String(v);
  }
  function render(){
    body.innerHTML = '';
    rows.forEach(function(r){
      var tr = body.insertRow(); tr.className = r.status.replace(' ', ''); tr.dataset.subject = r.subject;
      cols.forEach(function(c){ var td = tr.insertCell(); td.className = c[2]; td.dataset.key = c[0];
        if (c[0] === 'subject') { var a = document.createElement('a'); a.href = '#' + r.subject; a.textContent = r.subject; td.appendChild(a); }
        else td.textContent = fmt(r[c[0]], c[0]); });
    });
  }
  function sortBy(key){
    order.up = (order.key === key) ? !order.up : true; order.key = key;
    rows.sort(function(a, b){
      var x = a[key], y = b[key];
      if (x === null || x === '') return 1; if (y === null || y === '') return -1;
      var c = (typeof x === 'number') ? x - y : String(x).localeCompare(String(y));
      return order.up ? c : -c;
    });
    render();
  }
  window.depvrSortBy = sortBy;
  render();
  document.getElementById('summary').textContent = rows.length + ' subjects, ' +
    rows.filter(function(r){ return r.status === 'ok'; }).length + ' ok, ' +
    rows.filter(function(r){ return r.status !== 'ok'; }).length + ' failed or not run';
})();
"""


def write_report(out, subjects, views, landmarks, version):
    rows = [subject_row(out, sub, views, landmarks) for sub in subjects]
    _write(os.path.join(out, "cohort.tsv"), _table_tsv(rows, landmarks))
    e = html.escape
    parts = ["<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>depvr cohort report</title>",
             "<style>%s</style></head><body>" % STYLE,
             "<h1>depvr cohort report</h1><p>depvr %s &middot; <span id=\"summary\"></span> &middot; "
             "<a href=\"cohort.tsv\">cohort.tsv</a> &middot; <a href=\"dataset_description.json\">"
             "dataset_description.json</a></p>" % e(version),
             "<table id=\"cohort-table\"></table>",
             "<h2>Contact sheet</h2><div class=\"sheet\">"]
    for r in rows:
        sub = r["subject"]
        parts.append("<div class=\"subject\" id=\"%s\"><div class=\"name\">%s<br><small>%s</small></div>"
                     % (e(sub), e(sub), e(r["status"])))
        pictures = [("view-" + v, "%s/render/%s_view-%s_render.png" % (sub, sub, v)) for v in views]
        pictures.append(("slices", "%s/slices/%s_slices.png" % (sub, sub)))
        for label, rel in pictures:
            if os.path.exists(os.path.join(out, rel)):
                sidecar = rel[:-4] + ".json"
                parts.append("<figure><a href=\"%s\"><img src=\"%s\" alt=\"%s %s\"></a><figcaption>%s "
                             "(<a href=\"%s\">json</a>)</figcaption></figure>" % (e(rel), e(rel), e(sub), e(label),
                                                                                  e(label), e(sidecar)))
        if r["error"]:
            parts.append("<div class=\"err\">%s</div>" % e(r["error"]))
        links = []
        for rel in ["%s/xfm/%s_from-T1w_to-pet_xfm.tfm" % (sub, sub), "%s/xfm/%s_from-T1w_to-pet_xfm.json" % (sub, sub),
                    "%s/scene/%s_scene.json" % (sub, sub)] + \
                   ["%s/pick/%s_landmark-%s_pick.json" % (sub, sub, l) for l in landmarks]:
            if os.path.exists(os.path.join(out, rel)):
                links.append("<a href=\"%s\">%s</a>" % (e(rel), e(os.path.basename(rel))))
        links.append("<a href=\"%s/logs/\">logs</a>" % e(sub))
        parts.append("<div class=\"files\">%s</div></div>" % "<br>".join(links))
    parts.append("</div>")
    data = json.dumps({"rows": rows, "landmarks": list(landmarks)}, sort_keys=True).replace("</", "<\\/")
    parts.append("<script type=\"application/json\" id=\"cohort-data\">%s</script>" % data)
    parts.append("<script>%s</script></body></html>\n" % SCRIPT)
    _write(os.path.join(out, "report.html"), "\n".join(parts))
    return rows


def main(argv):
    import argparse
    import sys
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import cohort_dataset
    import cohort_scene
    p = argparse.ArgumentParser(description="the cohort report (what the workflow's report rule runs)")
    p.add_argument("--out", required=True, help="derivatives/depvr folder")
    p.add_argument("--dataset", default="")
    p.add_argument("--manifest", default="")
    p.add_argument("--scene", required=True)
    p.add_argument("--version", default="unknown")
    p.add_argument("--description-only", action="store_true")
    a = p.parse_args(argv)
    if a.description_only:
        write_dataset_description(os.path.join(a.out, "dataset_description.json"), a.version)
        return 0
    subjects = cohort_dataset.find_subjects(a.dataset, a.manifest)
    plan = cohort_scene.read_plan(a.scene)
    write_report(a.out, subjects, plan["views"], plan["landmarks"], a.version)
    return 0


if __name__ == "__main__":
    import sys
    sys.exit(main(sys.argv[1:]))
