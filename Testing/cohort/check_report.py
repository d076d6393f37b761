#!/usr/bin/env python3
"""Opens a cohort report in headless Chromium and checks what a reader sees (issue 25):
  - the table, as the page's script builds it (--dump-dom), has one row per subject;
  - each ok subject's metric and TRE are the ones in its register sidecar (depvr register's own
    JSON, read here independently of the report code), to the 4 significant digits shown, and
    each landmark's PET value the one in its pick JSON;
  - each expected failure shows status failed and its one-line 'depvr: error:' message;
  - clicking a header sorts (depvrSortBy, the headers' click handler, run in the page before
    the dump: by TRE max descending, or by subject descending with --quick);
  - the screenshot is not blank: a decoded PNG (zlib + struct here) with many colours.
usage: check_report.py REPORT.html --subjects a,b,c [--failed sub=text,...] [--shot OUT.png]
"""
import argparse
import html.parser
import json
import os
import struct
import subprocess
import sys
import tempfile
import zlib


def chromium(args):
    exe = next((c for c in ("chromium", "chromium-browser", "google-chrome") if
                subprocess.run(["sh", "-c", "command -v " + c], capture_output=True).returncode == 0), None)
    if exe is None:
        print("check_report: chromium not installed", file=sys.stderr)
        sys.exit(77)
    with tempfile.TemporaryDirectory() as profile:
        run = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", "--user-data-dir=" + profile,
                              "--no-first-run", "--allow-file-access-from-files"] + args,
                             capture_output=True, text=True, timeout=120)
    if run.returncode != 0:
        sys.exit("check_report: chromium failed: " + run.stderr[-500:])
    return run.stdout


class Rows(html.parser.HTMLParser):
    """The cells of #cohort-table's body rows, by data-key."""

    def __init__(self):
        super().__init__()
        self.rows, self.row, self.key, self.in_table, self.in_body = [], None, None, False, False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table" and a.get("id") == "cohort-table":
            self.in_table = True
        elif self.in_table and tag == "tbody":
            self.in_body = True
        elif self.in_body and tag == "tr":
            self.row = {}
        elif self.row is not None and tag == "td":
            self.key = a.get("data-key")
            self.row[self.key] = ""

    def handle_endtag(self, tag):
        if tag == "td":
            self.key = None
        elif tag == "tr" and self.row is not None:
            self.rows.append(self.row)
            self.row = None
        elif tag == "table":
            self.in_table = self.in_body = False

    def handle_data(self, data):
        if self.row is not None and self.key:
            self.row[self.key] += data


def png_pixels(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA PNG (what Chromium writes)."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), "PNG colour type %d depth %d" % (colour, depth)
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(height):
        f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
        rows.append([tuple(line[k:k + 3]) for k in range(0, stride, channels)])
        prev = line
    return width, height, rows


def with_sort(report, key, clicks=2):
    """A copy of the report beside it whose last script clicks KEY's header CLICKS times (a new
    key sorts ascending, a second click descending; the page opens sorted by subject)."""
    with open(report) as f:
        page = f.read()
    path = os.path.join(os.path.dirname(report), ".report-sorted-check.html")
    with open(path, "w") as f:
        f.write(page.replace("</body>", "<script>%s</script></body>" % ("depvrSortBy('%s');" % key * clicks)))
    return path


def main():
    p = argparse.ArgumentParser()
    p.add_argument("report")
    p.add_argument("--subjects", required=True)
    p.add_argument("--failed", default="", help="sub=expected text in its error, comma-separated")
    p.add_argument("--shot", default="")
    p.add_argument("--quick", action="store_true",
                   help="one Chromium start: the table sorted by subject, descending (no TRE sort, no screenshot)")
    a = p.parse_args()
    report = os.path.abspath(a.report)
    root = os.path.dirname(report)
    url = "file://" + report
    subjects = a.subjects.split(",")
    failed = dict(x.split("=", 1) for x in a.failed.split(",") if x)
    problems = []

    # One Chromium start for the table: the page as its script builds it, then sorted by the
    # page's own sort function (as a click on a header): by TRE max, descending, or with --quick
    # by subject, descending.
    key, clicks = ("subject", 1) if a.quick else ("tre_max_mm", 2)
    page = with_sort(report, key, clicks)
    parser = Rows()
    try:
        parser.feed(chromium(["--dump-dom", "file://" + page]))
    finally:
        os.remove(page)
    rows = {r.get("subject"): r for r in parser.rows}
    if sorted(rows) != sorted(subjects) or len(parser.rows) != len(subjects):
        problems.append("table rows %s, expected one per subject %s" % ([r.get("subject") for r in parser.rows],
                                                                          subjects))
    if a.quick:
        order = [r.get("subject") for r in parser.rows]
        if order != sorted(subjects, reverse=True):
            problems.append("sorting by subject (descending) gave %s" % order)
    else:
        tre = [float(r["tre_max_mm"]) for r in parser.rows if r.get("tre_max_mm")]
        if tre != sorted(tre, reverse=True) or len(tre) != len(parser.rows):
            problems.append("sorting by TRE max (descending) gave %s" % tre)
    for sub in subjects:
        r = rows.get(sub)
        if r is None:
            continue
        if sub in failed:
            if r.get("status") != "failed" or failed[sub] not in r.get("error", "") or \
                    "depvr: error:" not in r.get("error", ""):
                problems.append("%s: status %r error %r, expected failed with %r" % (sub, r.get("status"),
                                                                                     r.get("error"), failed[sub]))
            continue
        sidecar = os.path.join(root, sub, "xfm", sub + "_from-T1w_to-pet_xfm.json")
        with open(sidecar) as f:
            reg = json.load(f)
        if r.get("status") != "ok" or r.get("error"):
            problems.append("%s: status %r error %r, expected ok" % (sub, r.get("status"), r.get("error")))
        if "final_metric" in reg:
            want = {"metric": reg["final_metric"], "tre_mean_mm": reg["target_registration_error_mm"]["mean"],
                    "tre_max_mm": reg["target_registration_error_mm"]["max"]}
            for key, value in want.items():
                shown = r.get(key, "")
                if not shown or abs(float(shown) - value) > 1e-3 * max(abs(value), 1e-3):
                    problems.append("%s: %s shows %r, the register sidecar has %r" % (sub, key, shown, value))
            iterations = sum(l["iterations"] for l in reg["levels"])
            if r.get("iterations") != str(iterations):
                problems.append("%s: iterations %r, sidecar %d" % (sub, r.get("iterations"), iterations))
            # The simulation's misalignment is known: the registration recovers it to a voxel.
            if not want["tre_mean_mm"] < 3.0:
                problems.append("%s: TRE mean %.3f mm, expected below one 3 mm voxel" % (sub, want["tre_mean_mm"]))
        # Each landmark's PET value is the one of its pick JSON (depvr pick's output).
        picks = os.path.join(root, sub, "pick")
        for name in sorted(os.listdir(picks)) if os.path.isdir(picks) else []:
            landmark = name[len(sub + "_landmark-"):-len("_pick.json")]
            with open(os.path.join(picks, name)) as f:
                value = json.load(f)["dependent"]["value"]
            shown = r.get("pick_" + landmark, "")
            if not shown or abs(float(shown) - value) > 1e-3 * max(abs(value), 1e-3):
                problems.append("%s: PET at %s shows %r, the pick has %r" % (sub, landmark, shown, value))
        if not r.get("register_s") or not r.get("render_s"):
            problems.append("%s: no timings shown (%r, %r)" % (sub, r.get("register_s"), r.get("render_s")))

    if a.quick:
        for problem in problems:
            print("check_report: FAIL: " + problem, file=sys.stderr)
        print("check_report: %d rows checked" % len(rows))
        return 1 if problems else 0

    shot = a.shot or os.path.join(tempfile.mkdtemp(), "report.png")
    chromium(["--screenshot=" + shot, "--window-size=1000,800", "--hide-scrollbars", url])
    width, height, pixels = png_pixels(shot)
    colours = set()
    background = pixels[0][0]
    other = 0
    for row in pixels[::2]:
        for px in row[::2]:
            colours.add(px)
            other += px != background
    fraction = other / float(len(pixels[::2]) * len(pixels[0][::2]))
    if width != 1000 or len(colours) < 200 or fraction < 0.1:
        problems.append("screenshot %dx%d: %d colours, %.1f%% not background: blank?" % (width, height, len(colours),
                                                                                         100 * fraction))
    print("check_report: %d rows; screenshot %dx%d, %d colours, %.0f%% not background" % (
        len(rows), width, height, len(colours), 100 * fraction))
    for problem in problems:
        print("check_report: FAIL: " + problem, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
