#!/usr/bin/python3
"""Morph every examples/pairs/*.json with both methods and measure both ends densely (issue 11's test bed).

    /usr/bin/python3 tools/bench_landmark_pairs.py [--cli build/native/meshmorph]
        [--measure build/native/bench/meshmorph_measure_morph] [--meshes .cache/meshes]
        [--work /tmp/bench_landmark_pairs] [PAIRS.json ...]

Prints a Markdown table, one row per pair: the common method's result (ok, or its one-line error), its
seconds, metamesh vertices and their ratio to N_s + N_t, fold-freeness and landmark error from the report,
the dense Hausdorff and mean distance (% of the input's bounding-box diagonal) and faces facing against the
input at t = 0 (source) and t = 1 (target) from meshmorph_measure_morph, and whether the thesis method ran.
Needs only the standard library (no numpy).
"""

import argparse
import glob
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd):
    t = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p, time.monotonic() - t


def short(message):
    """The table's form of a failure: the list of all pair names and the closing advice left out."""
    m = message.replace("meshmorph: ", "")
    m = re.sub(r"the feature pairs ('[^']*'(, )?)+ could not", "the feature pairs (all) could not", m)
    return re.sub(r" \((\d+% of the way); is their order.*$", r" (\1)", m)


def one_line(p):
    lines = [l for l in (p.stderr or p.stdout).strip().splitlines() if l.strip()]
    return (lines[-1] if lines else f"exit {p.returncode}").replace("|", "/")


def measure(tool, obj, mesh):
    p, _ = run([tool, obj, mesh, "--json"])
    if p.returncode != 0:
        return None
    measured = json.loads(p.stdout)
    return dict(measured["fidelity"], self_intersections=measured["self_intersections"])


def bench_pair(path, args):
    spec = json.load(open(path))
    name = os.path.splitext(os.path.basename(path))[0]
    src = os.path.join(args.meshes, spec["source"])
    tgt = os.path.join(args.meshes, spec["target"])
    row = {"pair": f'{spec["source"][:-4]} → {spec["target"][:-4]}', "landmarks": len(spec["pairs"])}
    for method in ("common", "thesis"):
        out = os.path.join(args.work, name, method)
        os.makedirs(out, exist_ok=True)
        p, secs = run([args.cli, "morph", src, tgt, "--pairs", path, "--out", out, "--method", method])
        row[method] = {"ok": p.returncode == 0, "message": "" if p.returncode == 0 else one_line(p),
                       "seconds": secs}
        if p.returncode != 0:
            continue
        rep = json.load(open(os.path.join(out, "report.json")))
        r = row[method]
        r["vertices"] = rep["metamesh"]["vertices"]
        n = rep["input"]["source"]["vertices"] + rep["input"]["target"]["vertices"]
        r["ratio"] = r["vertices"] / n
        corr = rep.get("correspondence", {})
        ff = corr.get("fold_free", {})
        r["fold_free"] = ff.get("source_domain") is True and ff.get("target_domain") is True if ff else None
        r["landmark_error"] = corr.get("distortion", {}).get("landmark_error", rep["alignment"]["landmark_gap"])
        if method == "common":
            r["t0"] = measure(args.measure, os.path.join(out, "metamesh_source.obj"), src)
            r["t1"] = measure(args.measure, os.path.join(out, "metamesh_target.obj"), tgt)
    return row


def fmt_end(f):
    if f is None:
        return "-", "-", "-", "-"
    crossing = f["self_intersections"]
    return (f'{f["hausdorff_percent"]:.3f}', f'{f["mean_percent"]:.4f}', f'{f["facing_against"]:,}',
            f'{crossing["metamesh"]:,} ({crossing["input"]:,})')


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("pairs", nargs="*")
    ap.add_argument("--cli", default=os.path.join(ROOT, "build/native/meshmorph"))
    ap.add_argument("--measure", default=os.path.join(ROOT, "build/native/bench/meshmorph_measure_morph"))
    ap.add_argument("--meshes", default=os.path.join(ROOT, ".cache/meshes"))
    ap.add_argument("--work", default="/tmp/bench_landmark_pairs")
    ap.add_argument("--json", help="also write the rows here")
    args = ap.parse_args()
    files = args.pairs or sorted(glob.glob(os.path.join(ROOT, "examples/pairs/*.json")))
    print(f"load at start: {os.getloadavg()[0]:.2f}", file=sys.stderr)
    rows = []
    print("| pair | pairs | common | s | N_mm | N_mm / (N_s+N_t) | fold-free | landmark error | H t=0 % | mean t=0 % "
          "| against t=0 | crossing t=0 (input) | H t=1 % | mean t=1 % | against t=1 | crossing t=1 (input) | thesis "
          "| thesis s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for path in files:
        row = bench_pair(path, args)
        rows.append(row)
        c, t = row["common"], row["thesis"]
        if c["ok"]:
            cells = ["ok", f'{c["seconds"]:.1f}', f'{c["vertices"]:,}', f'{c["ratio"]:.2f}',
                     "yes" if c["fold_free"] else "NO", f'{c["landmark_error"]:.3g}',
                     *fmt_end(c.get("t0")), *fmt_end(c.get("t1"))]
        else:
            cells = [f'**fails**: {short(c["message"])}', f'{c["seconds"]:.1f}'] + ["-"] * 12
        cells += ["ok" if t["ok"] else f'fails: {short(t["message"])}', f'{t["seconds"]:.1f}']
        print(f'| {row["pair"]} | {row["landmarks"]} | ' + " | ".join(cells) + " |", flush=True)
    print(f"load at end: {os.getloadavg()[0]:.2f}", file=sys.stderr)
    if args.json:
        json.dump(rows, open(args.json, "w"), indent=1)


if __name__ == "__main__":
    main()
