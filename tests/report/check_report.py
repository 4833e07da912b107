#!/usr/bin/env python3
"""Runs `glint-sim report --quick` and checks what it wrote (the ctest entry report.quick).

    check_report.py --sim GLINT_SIM --scenes DIR --out DIR [--mcu-reports DIR]
    check_report.py --existing DIR [--mcu-reports DIR]      check a report already written (e.g. docs/report)

- report.csv, report.md and report.svg exist; the CSV has one row per configuration, the Markdown's table of
  every configuration the same rows, and the SVG one point per row;
- rows differing only in band height or depth buffer have the same error (bands change the time only);
- the Pareto marks are right, scene by scene: a marked row is dominated by no other row (no other at least as
  fast and at least as accurate, strictly better in one; accuracy = mean LSB, ties by max LSB), an unmarked
  row is dominated by one; by host ms over every row, by M3 instructions over the rows that have them;
- M3 / M0 counts are those of the mcu CSV lines in --mcu-reports, on rows of the scene's own configuration only;
- bad options exit with 2 and write nothing.
"""
import argparse
import csv
import glob
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

failures = []


def check(ok, message):
    if not ok:
        failures.append(message)
        print("FAIL: " + message, file=sys.stderr)


def dominates(a, b):
    no_slower = a[0] <= b[0]
    acc_ge = a[1] < b[1] or (a[1] == b[1] and a[2] <= b[2])
    acc_gt = a[1] < b[1] or (a[1] == b[1] and a[2] < b[2])
    return no_slower and acc_ge and (a[0] < b[0] or acc_gt)


def check_front(rows, cost_key, mark_key, label):
    by_scene = {}
    for r in rows:
        if r[cost_key] != "":
            by_scene.setdefault(r["scene"], []).append(r)
    marked = 0
    for scene, rs in by_scene.items():
        pts = [(float(r[cost_key]), float(r["mean_lsb"]), float(r["max_lsb"])) for r in rs]
        for i, r in enumerate(rs):
            dominated = any(j != i and dominates(pts[j], pts[i]) for j in range(len(pts)))
            on = r[mark_key] == "1"
            marked += on
            check(on != dominated, f"{label}: {scene} row {i} ({r['shading']} band {r['band']} depth {r['depth']}, "
                                   f"{pts[i]}) marked {on} but {'dominated' if dominated else 'not dominated'}")
        check(any(r[mark_key] == "1" for r in rs), f"{label}: {scene} has no front")
    for r in rows:
        if r[cost_key] == "":
            check(r[mark_key] == "0", f"{label}: a row without {cost_key} is marked")
    return marked


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim")
    ap.add_argument("--scenes")
    ap.add_argument("--out")
    ap.add_argument("--mcu-reports")
    ap.add_argument("--existing", help="only check the report in this directory")
    a = ap.parse_args()
    if a.existing:
        a.out = a.existing
        return check_outputs(a, None)
    if not (a.sim and a.scenes and a.out):
        ap.error("--sim, --scenes and --out, or --existing")

    for name in ("report.csv", "report.md", "report.svg"):
        if os.path.exists(os.path.join(a.out, name)):
            os.remove(os.path.join(a.out, name))
    cmd = [a.sim, "report", "--quick", "-o", a.out, "--scenes", a.scenes]
    if a.mcu_reports:
        # A snapshot: the mcu tests may be writing their lines while this runs (ctest -j).
        snapshot = os.path.join(a.out, "mcu-snapshot")
        shutil.rmtree(snapshot, ignore_errors=True)
        os.makedirs(snapshot)
        for path in glob.glob(os.path.join(a.mcu_reports, "mcu.*.csv")):
            shutil.copy(path, snapshot)
        a.mcu_reports = snapshot
        cmd += ["--mcu-reports", a.mcu_reports]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    print(p.stdout, end="")
    progress = [l for l in p.stderr.splitlines() if re.match(r"^\[\d+/\d+\] ", l)]
    check(p.returncode == 0, f"glint-sim report exited {p.returncode}: {p.stderr[-2000:]}")
    if p.returncode != 0:
        return 1
    return check_outputs(a, progress)


def check_outputs(a, progress) -> int:
    paths = {n: os.path.join(a.out, n) for n in ("report.csv", "report.md", "report.svg")}
    for n, path in paths.items():
        check(os.path.isfile(path) and os.path.getsize(path) > 0, f"{path} missing or empty")
    check(not glob.glob(os.path.join(a.out, ".report-tmp-*")), "the temporary directory was left behind")
    if failures:
        return 1

    with open(paths["report.csv"], newline="") as f:
        rows = list(csv.DictReader(f))
    n = len(rows)
    check(n >= 20, f"only {n} rows")
    if progress is not None:
        check(len(progress) == n and progress[-1].startswith(f"[{n}/{n}] "), f"{len(progress)} progress lines for {n} rows")

    md = open(paths["report.md"]).read()
    every = md.split("## Every configuration", 1)
    check(len(every) == 2, "report.md has no table of every configuration")
    table = [l for l in every[1].splitlines() if l.startswith("| ") and not l.startswith("| scene |")]
    check(len(table) == n, f"report.md lists {len(table)} configurations, report.csv {n}")
    md_marked = sum(1 for l in table if l.rstrip().endswith("** |"))
    csv_marked = sum(1 for r in rows if r["pareto_host"] == "1" or r["pareto_m3"] == "1")
    check(md_marked == csv_marked, f"report.md marks {md_marked} rows Pareto-optimal, report.csv {csv_marked}")
    front_md = md.split("## Pareto-optimal configurations of every scene", 1)[1].split("## Every configuration", 1)[0]
    front_rows = [l for l in front_md.splitlines() if l.startswith("| ") and not l.startswith("| scene |")]
    check(len(front_rows) == csv_marked, f"report.md's Pareto table has {len(front_rows)} rows, {csv_marked} are marked")
    for r, l in zip(rows, table):
        cells = [c.strip() for c in l.strip().strip("|").split("|")]
        check(cells[0] == r["scene"] and cells[9] == f"{float(r['mean_lsb']):.3f}", f"report.md row {cells[:3]} differs from report.csv")

    svg = ET.parse(paths["report.svg"]).getroot()
    ns = "{http://www.w3.org/2000/svg}"
    points = [c for c in svg.iter(ns + "circle") if c.get("class") == "pt"]
    check(len(points) == n, f"report.svg has {len(points)} points, report.csv {n} rows")
    scenes = sorted({r["scene"] for r in rows})
    fronts = [p for p in svg.iter(ns + "path") if p.get("class") == "front"]
    check(len(fronts) == len(scenes), f"report.svg draws {len(fronts)} fronts for {len(scenes)} scenes")

    # Bands and the depth buffer change the time only.
    err_cols = ["max_r", "max_g", "max_b", "mean_r", "mean_g", "mean_b", "psnr_db", "exact_share", "worst_x", "worst_y",
                "coverage_mismatches", "fx_max_lsb", "fx_mean_lsb"]
    units = {}
    for r in rows:
        key = (r["scene"], r["shading"], r["specular"], r["mesh"], r["normals"], r["triangles"])
        units.setdefault(key, []).append(r)
    for key, rs in units.items():
        check({r["band"] for r in rs} >= {"0", "16", "32"}, f"{key}: not every band height")
        for r in rs:
            check([r[c] for c in err_cols] == [rs[0][c] for c in err_cols], f"{key}: band {r['band']} depth {r['depth']} has another error")
    for r in rows:
        check(float(r["host_ms"]) > 0, f"{r['scene']} {r['shading']}: no host time")
        check(float(r["fx_max_lsb"]) <= 1, f"{r['scene']} {r['shading']}: fixed-point error above 1 LSB against its own reference")

    hosts = check_front(rows, "host_ms", "pareto_host", "host front")
    m3s = check_front(rows, "m3_instructions", "pareto_m3", "M3 front")

    # The QEMU counts, joined on scene, shading, depth and band, never anywhere else.
    mcu = {}
    if a.mcu_reports:
        for path in glob.glob(os.path.join(a.mcu_reports, "mcu.*.csv")):
            with open(path, newline="") as f:
                for m in csv.DictReader(f):
                    mcu[(m["cpu"], m["scene"] + ".toml", m["shading"], m["depth"], m["band"])] = m["instructions_per_frame"]
    joined = 0
    for r in rows:
        for cpu, col in (("cortex-m3", "m3_instructions"), ("cortex-m0plus", "m0_instructions")):
            want = mcu.get((cpu, r["scene"], r["shading"], r["depth"], r["band"]), "") if r["own"] == "1" else ""
            check(r[col] == want, f"{r['scene']} {r['shading']} band {r['band']} depth {r['depth']}: {col} {r[col]!r}, the mcu lines say {want!r}")
            joined += want != ""

    # Bad options: exit code 2, nothing written.
    if progress is None:
        print(f"{a.out}: {n} rows, {hosts} on the host fronts, {m3s} on the M3 fronts, {joined} QEMU counts joined, {len(failures)} failures")
        return 1 if failures else 0
    bad_out = os.path.join(a.out, "bad")
    for args in (["--no-such-option"], ["--mcu-reports", os.path.join(a.out, "does-not-exist")],
                 ["--scenes", os.path.join(a.out, "does-not-exist")], ["--write-baseline", os.path.join(bad_out, "b.csv"), "--quick"],
                 ["--readme", paths["report.csv"]], ["--mcu-reports"], ["extra-argument"]):
        q = subprocess.run([a.sim, "report", "--quick", "-o", bad_out] + [x for x in args if x != "--quick"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=a.out)
        check(q.returncode == 2 and q.stderr.strip() != "", f"glint-sim report {' '.join(args)}: exit {q.returncode}, stderr {q.stderr!r}")
        check(not os.path.exists(os.path.join(bad_out, "report.csv")), f"glint-sim report {' '.join(args)} wrote a report")

    print(f"report.quick: {n} rows, {hosts} on the host fronts, {m3s} on the M3 fronts, {joined} QEMU counts joined, "
          f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
