#!/usr/bin/python3
"""Stability suite report: every case x mapper, each in a process of its own.

Runs `hybridvr-stability --case C --mapper M --out RESULT.json` for every case of
`hybridvr-stability --list` and every mapper (reference first, so that the others compare with
its image instead of integrating it again), with a timeout, so that a crash or a hang of one
mapper on one case is recorded instead of taking the suite down. Writes a Markdown table
(case x mapper, with the error numbers) to --report, and to --source-report when given.

The documented command (from a configured build directory):

    cmake --build BUILD --target stability-report

which runs this script and refreshes Testing/Stability/REPORT.md in the source tree; or by hand

    /usr/bin/python3 Testing/Stability/stability_report.py \\
        --driver BUILD/Testing/bin/hybridvr-stability --work BUILD/Testing/Stability/report \\
        --report BUILD/Testing/Stability/REPORT.md --source-report Testing/Stability/REPORT.md

Exit status: 0 when every case passes with the hybrid mapper and the reference's images are
finite; 1 otherwise (VTK's mappers are only recorded); 2 on usage errors.
"""

import argparse
import concurrent.futures
import json
import os
import signal
import subprocess
import sys
import time

MAPPERS = ["hybrid", "vtk-gpu", "vtk-cpu", "reference"]
MAPPER_TITLES = {
    "hybrid": "hybrid (vtkHybridVolumeRayCastMapper)",
    "vtk-gpu": "vtk-gpu (vtkGPUVolumeRayCastMapper)",
    "vtk-cpu": "vtk-cpu (vtkFixedPointVolumeRayCastMapper)",
    "reference": "reference (vtkHybridReferenceIntegrator)",
}


def run_one(driver, case, mapper, work, timeout, reference_image=None):
    """Runs one (case, mapper); returns the result dict (the driver's JSON, or what happened)."""
    out = os.path.join(work, f"{case}.{mapper}.json")
    log = os.path.join(work, f"{case}.{mapper}.log")
    for stale in (out, out + ".tmp"):
        if os.path.exists(stale):
            os.remove(stale)
    cmd = [driver, "--case", case, "--mapper", mapper, "--out", out, "--timeout", str(timeout)]
    if mapper == "reference":
        cmd += ["--write-image", os.path.join(work, f"{case}.reference.exr")]
    elif reference_image is not None:
        cmd += ["--reference-image", reference_image]
    start = time.monotonic()
    result = None
    with open(log, "w") as logf:
        try:
            proc = subprocess.run(cmd, stdout=logf, stderr=subprocess.STDOUT,
                                  timeout=timeout + 15, start_new_session=True)
            rc = proc.returncode
        except subprocess.TimeoutExpired:
            rc = None
    wall = time.monotonic() - start
    if os.path.exists(out):
        try:
            with open(out) as f:
                result = json.load(f)
        except (OSError, ValueError) as e:
            result = {"status": "error", "message": f"unreadable result file: {e}"}
    if result is None:
        result = {"status": "error", "message": "no result file"}
    result["case"] = case
    result["mapper"] = mapper
    result["rc"] = rc
    result["wall_s"] = round(wall, 2)
    if rc is None:
        result["status"] = "hang"
        result["message"] = f"killed after {timeout + 15} s in phase '{result.get('phase', '?')}'"
    elif rc < 0 or rc > 128:
        # A signal: negative from subprocess, 128 + N through a shell or wrapper.
        sig = -rc if rc < 0 else rc - 128
        try:
            name = signal.Signals(sig).name
        except ValueError:
            name = f"signal {sig}"
        result["status"] = "crash"
        result["message"] = f"{name} in phase '{result.get('phase', '?')}'"
    elif rc == 124:
        result["status"] = "timeout"
    elif rc == 125:
        result["status"] = "skip"
    elif rc not in (0, 1):
        result["status"] = "error"
        result.setdefault("message", f"exit status {rc}")
    result["log"] = os.path.basename(log)
    return result


def run_case(driver, case, expected, work, timeout, mappers):
    results = {}
    ref_image = None
    if "reference" in mappers:
        results["reference"] = run_one(driver, case, "reference", work, timeout)
    if expected == "reference":
        # The others compare with the reference's image; a missing image is their error.
        ref_image = os.path.join(work, f"{case}.reference.exr")
        if not os.path.exists(ref_image) and "reference" in mappers:
            ref_image = ref_image + ".missing"
        elif "reference" not in mappers:
            ref_image = None
    for m in mappers:
        if m != "reference":
            results[m] = run_one(driver, case, m, work, timeout, ref_image)
    return case, results


def fmt(v):
    if v is None:
        return "NaN"
    if isinstance(v, float):
        if v == 0.0:
            return "0"
        return f"{v:.2g}" if abs(v) < 1e-3 or abs(v) >= 1e3 else f"{v:.3g}"
    return str(v)


def primary_metric(result, bound):
    """The error numbers of one result, for the table cell."""
    out = result.get("output", {})
    m = out.get("metrics", {})
    parts = []
    if "max_relative" in m:
        parts.append(f"rel {fmt(m['max_relative'])}")
    elif "RMSE" in bound and "rmse" in m:
        parts.append(f"RMSE {fmt(m['rmse'])}")
    if "max_abs" in m and ("max" in bound or not parts):
        parts.append(f"max {fmt(m['max_abs'])}")
    if "rmse_vs_hybrid_convention" in m:
        parts.append(f"conv {fmt(m['rmse_vs_hybrid_convention'])}")
    if "max_abs_vs_slab_steps_32" in m:
        parts.append(f"vs N=32 {fmt(m['max_abs_vs_slab_steps_32'])}")
    return ", ".join(parts)


def cell(result, bound):
    status = result.get("status", "?")
    out = result.get("output", {})
    if status in ("hang", "crash", "timeout", "skip", "error"):
        return f"**{status}**: {result.get('message', '')}"
    text = []
    finite = out.get("finite", False)
    if result["mapper"] == "reference" and result.get("expected") == "reference":
        text.append("finite" if finite else "**FAIL**")
        metric = ""
    else:
        if status in ("pass", "fail"):
            text.append("pass" if status == "pass" else "**FAIL**")
        else:
            text.append("within" if result.get("within_bound") else "**outside**")
        metric = primary_metric(result, bound)
        if out.get("expected_finite") is False:
            metric = "n/a (reference image not finite)"
    if not finite:
        text.append(f"**non-finite** (NaN {out.get('nan', '?')}, Inf {out.get('inf', '?')})")
    if metric:
        text.append(metric)
    if out.get("accepted_error"):
        text.append(f"(clear error: {out['accepted_error']})")
    elif result.get("mapper_error") or (status == "recorded" and result.get("message")):
        text.append(f"(error: {result.get('message') or '?'})")
    ms = result.get("mapper_info", {}).get("frame_ms")
    if isinstance(ms, (int, float)):
        text.append(f"{ms:.0f} ms")
    return " ".join(text)


def md_escape(s):
    return str(s).replace("|", "\\|").replace("\n", " ")


def write_report(path, cases, descriptions, results, mappers, renderer, elapsed, ok,
                 nominal_why):
    lines = []
    lines.append("# Stability suite report")
    lines.append("")
    lines.append("Generated by `cmake --build BUILD --target stability-report` "
                 "(Testing/Stability/stability_report.py); do not edit by hand.")
    lines.append(f"OpenGL: {renderer or 'unknown'}. Suite wall time: {elapsed:.0f} s. "
                 f"Verdict (hybrid mapper and reference finiteness only): "
                 f"**{'PASS' if ok else 'FAIL'}**.")
    lines.append("")
    lines.append("Each cell: pass/FAIL (hybrid: the suite's verdict; reference: finite), or "
                 "within/outside the case's bound (VTK's mappers: recorded only); the error "
                 "against the expected image (RMSE or max |d| over RGBA in [0,1] units, rel = "
                 "relative error); the frame time on this machine. Images are read from a float32 "
                 "framebuffer, so NaN/Inf are seen. The reference (adaptive, Tolerance 1e-4 per "
                 "pixel and channel) is the continuous model of Documentation/numerics.md.")
    lines.append("")
    header = "| case | " + " | ".join(mappers) + " |"
    lines.append(header)
    lines.append("|" + "---|" * (len(mappers) + 1))
    for c in cases:
        bound = descriptions[c]["bound"]
        row = [f"`{c}`"] + [md_escape(cell(results[c][m], bound)) if m in results[c] else "-"
                            for m in mappers]
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    lines.append("## Cases, expected images and bounds")
    lines.append("")
    lines.append("| case | scene | expected | bound | why |")
    lines.append("|---|---|---|---|---|")
    for c in cases:
        d = descriptions[c]
        lines.append(f"| `{c}` | {md_escape(d['summary'])} ({d['width']}x{d['height']}, "
                     f"d = {d['sample_distance']:g}) | {d['expected']} | {md_escape(d['bound'])} | "
                     f"{md_escape(d['why'])} |")
    lines.append("")
    lines.append(f"The nominal bound (RMSE <= 0.002, max <= 0.02 against the reference): {nominal_why}.")
    lines.append("")
    lines.append("Mappers: " + "; ".join(MAPPER_TITLES[m] for m in mappers) + ".")
    lines.append("")
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines))
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--driver", required=True, help="the hybridvr-stability executable")
    ap.add_argument("--work", required=True, help="folder for the per-run JSON, logs and images")
    ap.add_argument("--report", required=True, help="Markdown report to write")
    ap.add_argument("--source-report", help="also write the report here (the source tree's copy)")
    ap.add_argument("--expect-cases", help="comma-separated case list the build declares")
    ap.add_argument("--cases", help="comma-separated subset of cases")
    ap.add_argument("--mappers", default=",".join(MAPPERS), help="comma-separated mappers")
    ap.add_argument("--jobs", type=int, default=2, help="cases run at the same time")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per (case, mapper)")
    args = ap.parse_args()

    if not os.access(args.driver, os.X_OK):
        print(f"stability_report: the driver '{args.driver}' is not an executable", file=sys.stderr)
        return 2
    listed = subprocess.run([args.driver, "--list"], capture_output=True, text=True,
                            check=True).stdout.split()
    if args.expect_cases is not None:
        declared = [c for c in args.expect_cases.split(",") if c]
        if declared != listed:
            print("stability_report: the cases of Testing/Stability/CMakeLists.txt and of "
                  f"`hybridvr-stability --list` differ:\n  cmake: {declared}\n  driver: {listed}",
                  file=sys.stderr)
            return 1
    descriptions = {}
    nominal_why = ""
    for line in subprocess.run([args.driver, "--describe"], capture_output=True, text=True,
                               check=True).stdout.splitlines():
        d = json.loads(line)
        if "nominal_why" in d:
            nominal_why = d["nominal_why"]
        else:
            descriptions[d["case"]] = d
    cases = listed
    if args.cases:
        wanted = args.cases.split(",")
        unknown = [c for c in wanted if c not in listed]
        if unknown:
            print(f"stability_report: unknown cases {unknown}", file=sys.stderr)
            return 2
        cases = [c for c in listed if c in wanted]
    mappers = [m for m in MAPPERS if m in args.mappers.split(",")]
    os.makedirs(args.work, exist_ok=True)

    start = time.monotonic()
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = [pool.submit(run_case, args.driver, c, descriptions[c]["expected"], args.work,
                               args.timeout, mappers) for c in cases]
        for fut in concurrent.futures.as_completed(futures):
            case, res = fut.result()
            results[case] = res
            summary = ", ".join(f"{m}: {res[m].get('status')} ({res[m]['wall_s']} s)"
                                for m in mappers if m in res)
            print(f"{case}: {summary}", flush=True)
    elapsed = time.monotonic() - start

    failures = []
    for c in cases:
        r = results[c]
        if "hybrid" in r and r["hybrid"].get("status") != "pass":
            failures.append(f"{c}: hybrid {r['hybrid'].get('status')}: "
                            f"{primary_metric(r['hybrid'], descriptions[c]['bound'])} "
                            f"{r['hybrid'].get('message', '')}".strip())
        if "reference" in r and r["reference"].get("status") != "pass":
            failures.append(f"{c}: reference {r['reference'].get('status')} "
                            f"(finite: {r['reference'].get('output', {}).get('finite')}) "
                            f"{r['reference'].get('message', '')}".strip())
    ok = not failures
    renderer = next((r.get("gl_renderer") for c in cases for r in results[c].values()
                     if r.get("gl_renderer")), None)
    with open(os.path.join(args.work, "results.json"), "w") as f:
        json.dump({"cases": cases, "mappers": mappers, "results": results,
                   "descriptions": descriptions, "elapsed_s": elapsed}, f, indent=1)
    write_report(args.report, cases, descriptions, results, mappers, renderer, elapsed, ok,
                 nominal_why)
    print(f"report: {args.report}")
    if args.source_report:
        write_report(args.source_report, cases, descriptions, results, mappers, renderer,
                     elapsed, ok, nominal_why)
        print(f"report: {args.source_report}")
    for f in failures:
        print(f"FAILED: {f}")
    print(f"stability suite: {'PASS' if ok else 'FAIL'} ({len(cases)} cases x {len(mappers)} "
          f"mappers, {elapsed:.0f} s)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
