#!/usr/bin/python3
"""hybridvr benchmark: error against run time, over the benchmark scenes.

Runs build/bin/hybridvr-benchmark once per scene (one process, one window, the reference image
cached next to the results) over a list of mapper configurations: the hybrid mapper with several
slab steps N, tile sizes, hole prediction and empty-space skipping on/off, hole filling by points
or by pixels, AutoBalance, at sample distances of 2, 1, 0.5 and 0.25 voxel; vtkGPUVolumeRayCastMapper
and vtkFixedPointVolumeRayCastMapper at the same sample distances. Every error number is
vtkOIIOImageCompare's (RMSE, max abs, PSNR over RGBA) against vtkHybridReferenceIntegrator.

Writes to --out (default <build>/benchmark/):
  rows/<scene>.jsonl   the program's rows, as they came
  results.json         {"meta": machine, GL_RENDERER, VTK, ..., "rows": [...]}
  results.csv          one row per scene and configuration
  results.md           a table per scene (median ms, RMSE, max abs, PSNR, GPU samples, speedup)
  plot.png             RMSE (log) against median frame time (log), one panel per scene, with the
                       Pareto front of each panel
  summary.md           headline ratios: the fastest hybrid configuration at equal or lower RMSE
                       than vtkGPUVolumeRayCastMapper, per scene
and copies plot.png and summary.md to --copy-to-readme-dir (default Testing/Benchmark/results
for a full run; a --quick run copies only when the option is given).

  benchmark.py --build BUILD [--quick] [--scenes a,b] [--scene FILE ...] [--out DIR]
               [--size N] [--frames K] [--warmup W] [--rounds R] [--time-budget S]
               [--copy-to-readme-dir DIR | --no-copy] [--report-only ROWS.jsonl ...]
"""
import argparse
import datetime
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENES_DIR = os.path.join(HERE, "scenes")
DEFAULT_SCENES = ["brainsmall_opaque", "brainsmall_semi", "ch2_semi", "ch2_inside",
                  "mni152_opaque", "frog_opaque", "frog_semi", "analytic_sphere"]
MAPPER_NAMES = {"hybrid": "hybrid (vtkHybridVolumeRayCastMapper)",
                "vtk-gpu": "vtkGPUVolumeRayCastMapper",
                "vtk-cpu": "vtkFixedPointVolumeRayCastMapper"}


def log(msg):
    print("benchmark: " + msg, file=sys.stderr, flush=True)


# ----------------------------------------------------------------------------- configurations
def configs(quick):
    """The configurations of one scene: VTK's mappers first, then the hybrid mapper."""
    rows = []
    sds = [1.0, 0.5] if quick else [2.0, 1.0, 0.5, 0.25]
    for sdf in sds:
        rows.append({"mapper": "vtk-gpu", "sdf": sdf})
    for sdf in ([0.5] if quick else sds):
        rows.append({"mapper": "vtk-cpu", "sdf": sdf})
    for sdf in sds:  # the default hybrid configuration at every sample distance
        rows.append({"mapper": "hybrid", "n": 32, "tile": 64, "sdf": sdf})
    variants = ([{"n": 100000}, {"ess": False}] if quick else
                [{"n": 8}, {"n": 128}, {"n": 100000}, {"tile": 32}, {"tile": 256},
                 {"hp": False}, {"ess": False}, {"hole_fill": "points"}, {"ab": True}])
    for v in variants:
        c = {"mapper": "hybrid", "n": 32, "tile": 64, "sdf": 0.5}
        c.update(v)
        rows.append(c)
    return rows


def spec(c):
    def val(v):
        return ("1" if v else "0") if isinstance(v, bool) else str(v)
    return ",".join("%s=%s" % (k, val(v)) for k, v in c.items())


# ----------------------------------------------------------------------------- synthetic data
def make_sphere(path):
    """64^3 float: 1 inside a ball of radius 24 voxels, 0 outside, a 2-voxel linear edge."""
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
    n = 64
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float64)
    c = (n - 1) / 2.0
    r = np.sqrt((x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2)
    v = np.clip((24.0 - r) / 2.0 + 0.5, 0.0, 1.0).astype(np.float32)
    img = vtkImageData()
    img.SetDimensions(n, n, n)
    arr = numpy_to_vtk(v.ravel(), deep=True)
    arr.SetName("density")
    img.GetPointData().SetScalars(arr)
    w = vtkXMLImageDataWriter()
    w.SetFileName(path + ".part.vti")
    w.SetInputData(img)
    w.SetCompressorTypeToZLib()
    if not w.Write():
        raise RuntimeError("cannot write " + path)
    os.replace(path + ".part.vti", path)


def volume_of(scene_file):
    with open(scene_file) as f:
        s = json.load(f)
    return os.path.normpath(os.path.join(os.path.dirname(scene_file), s["volume"]["file"]))


# ----------------------------------------------------------------------------- running
def run_scene(exe, scene_file, out_dir, args):
    name = os.path.splitext(os.path.basename(scene_file))[0]
    rows_dir = os.path.join(out_dir, "rows")
    os.makedirs(rows_dir, exist_ok=True)
    rows_file = os.path.join(rows_dir, name + ".jsonl")
    cfg = {"comment": "benchmark.py %s run" % ("quick" if args.quick else "full"), "warmup": args.warmup, "frames": args.frames,
           "rounds": args.rounds,
           "time_budget_s": args.time_budget, "configs": configs(args.quick)}
    cfg_file = os.path.join(rows_dir, name + ".config.json")
    with open(cfg_file, "w") as f:
        json.dump(cfg, f, indent=1)
    cmd = [exe, scene_file, "--config", cfg_file, "--output", rows_file,
           "--cache", os.path.join(out_dir, "reference-cache"),
           "--width", str(args.size), "--height", str(args.size)]
    if args.images:
        cmd += ["--images", os.path.join(out_dir, "images")]
    log("%s: %d configurations at %dx%d" % (name, len(cfg["configs"]), args.size, args.size))
    t0 = time.time()
    proc = subprocess.run(cmd)
    log("%s: done in %.0f s (exit %d)" % (name, time.time() - t0, proc.returncode))
    if proc.returncode in (2, 3, 4):
        raise RuntimeError("hybridvr-benchmark failed on %s (exit %d)" % (name, proc.returncode))
    if proc.returncode != 0 and not os.path.exists(rows_file):
        # It died (a signal): keep the rows it wrote and say where it stopped.
        rows = read_rows([rows_file + ".part"]) if os.path.exists(rows_file + ".part") else []
        done = len(rows)
        if done < len(cfg["configs"]):
            bad = dict(rows[0]) if rows else {"scene": name, "machine": "", "gl_renderer": ""}
            c = cfg["configs"][done]
            bad.update({"index": done, "label": spec(c), "mapper": c["mapper"], "status": "failed",
                        "error": "hybridvr-benchmark died (exit %d) in this configuration" % proc.returncode,
                        "median_ms": None, "rmse": None})
            rows.append(bad)
        return rows
    return read_rows([rows_file])


def read_rows(files):
    rows = []
    for path in files:
        with open(path) as f:
            for line in f:
                if line.strip():
                    rows.append(json.loads(line))
    return rows


# ----------------------------------------------------------------------------- analysis
def finite(v):
    return isinstance(v, (int, float)) and math.isfinite(v)


def ok_rows(rows):
    return [r for r in rows if r.get("status") == "ok" and finite(r.get("median_ms"))
            and finite(r.get("rmse"))]


def short_label(r):
    """The configuration without the scene, compact, for tables."""
    if r["mapper"] != "hybrid":
        return "sd=%g vox" % round(r["sample_distance_factor"], 4)
    parts = ["N=auto" if r.get("auto_balance") else "N=%s" % r.get("slab_steps"),
             "tile=%s" % r.get("tile_size")]
    if r.get("hole_prediction") is False:
        parts.append("no HP")
    if r.get("empty_space_skipping") is False:
        parts.append("no ESS")
    if r.get("hole_fill") not in (None, "default"):
        parts.append(r["hole_fill"])
    parts.append("sd=%g vox" % round(r["sample_distance_factor"], 4))
    return " ".join(parts)


def variant_label(r):
    """What a hybrid row changes against the default configuration (N=32, tile 64, ...)."""
    parts = []
    if r.get("auto_balance"):
        parts.append("N=auto")
    elif r.get("slab_steps") != 32:
        parts.append("N=%s" % r.get("slab_steps"))
    if r.get("tile_size") != 64:
        parts.append("tile=%s" % r.get("tile_size"))
    if r.get("hole_prediction") is False:
        parts.append("no HP")
    if r.get("empty_space_skipping") is False:
        parts.append("no ESS")
    if r.get("hole_fill") not in (None, "default"):
        parts.append(r["hole_fill"])
    return " ".join(parts) or "default"


def is_default_hybrid(r):
    return (r["mapper"] == "hybrid" and r.get("slab_steps") == 32 and r.get("tile_size") == 64
            and r.get("hole_prediction") and r.get("empty_space_skipping")
            and not r.get("auto_balance") and r.get("hole_fill") in (None, "default"))


def sd_key(r):
    return round(r["sample_distance"], 9)


def speedups(rows):
    """speedup vs vtk-gpu at the same sample distance (vtk-gpu median / row median)."""
    gpu = {(r["scene"], sd_key(r)): r["median_ms"] for r in ok_rows(rows) if r["mapper"] == "vtk-gpu"}
    out = {}
    for r in ok_rows(rows):
        g = gpu.get((r["scene"], sd_key(r)))
        out[id(r)] = g / r["median_ms"] if g and r["median_ms"] > 0 else None
    return out


def pareto(points):
    """Pareto front (minimise time and error) of (time, error, row) tuples, by time."""
    front, best = [], float("inf")
    for p in sorted(points, key=lambda p: (p[0], p[1])):
        if p[1] < best:
            front.append(p)
            best = p[1]
    return front


def by_scene(rows):
    scenes = {}
    for r in rows:
        scenes.setdefault(r["scene"], []).append(r)
    return scenes


def headline(rows):
    """Per vtk-gpu row: the fastest hybrid row with RMSE <= it, and the ratio of times."""
    good = ok_rows(rows)
    hybrid = [r for r in good if r["mapper"] == "hybrid"]
    out = []
    for g in sorted((r for r in good if r["mapper"] == "vtk-gpu"), key=lambda r: -r["sample_distance"]):
        cands = [h for h in hybrid if h["rmse"] <= g["rmse"]]
        best = min(cands, key=lambda h: h["median_ms"]) if cands else None
        out.append((g, best, g["median_ms"] / best["median_ms"] if best else None))
    return out


def fmt(v, spec_="%.3g"):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return spec_ % v


def fmt_count(v):
    if not finite(v):
        return "-"
    v = float(v)
    return "%.3gM" % (v / 1e6) if v >= 1e5 else "%d" % v


# ----------------------------------------------------------------------------- outputs
CSV_COLUMNS = ["scene", "index", "mapper", "label", "sample_distance", "sample_distance_factor",
               "slab_steps", "tile_size", "hole_prediction", "empty_space_skipping",
               "auto_balance", "hole_fill", "status", "frames", "median_ms", "min_ms", "mean_ms",
               "rmse", "max_abs", "psnr", "rmse_8bit_reference", "speedup_vs_vtk_gpu", "rays", "hole_rays",
               "hole_candidates", "predicted_saturated", "gpu_samples", "slab_samples",
               "hole_samples", "skipped_samples", "stage_ray_determination_ms",
               "stage_upload_ms", "stage_slab_ms", "stage_hole_prediction_ms",
               "stage_hole_filling_ms", "stage_composite_ms", "gpu_timer_slab_ms",
               "gpu_timer_hole_filling_ms", "mapper_frame_ms", "error"]


def csv_value(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    s = str(v)
    if any(ch in s for ch in ",\"\n"):
        s = '"' + s.replace('"', '""') + '"'
    return s


def write_csv(path, rows, sp):
    with open(path, "w") as f:
        f.write(",".join(CSV_COLUMNS) + "\n")
        for r in rows:
            flat = dict(r)
            flat["speedup_vs_vtk_gpu"] = sp.get(id(r))
            for k, v in (r.get("stages_ms") or {}).items():
                flat["stage_%s_ms" % k] = v
            for k, v in (r.get("gpu_timer_ms") or {}).items():
                flat["gpu_timer_%s_ms" % k] = v
            f.write(",".join(csv_value(flat.get(c)) for c in CSV_COLUMNS) + "\n")


def mode_of_rows(files):
    """'full' or 'quick' from the configuration files benchmark.py left beside the rows."""
    modes = set()
    for f in files:
        try:
            with open(f[:-len(".jsonl")] + ".config.json" if f.endswith(".jsonl") else f) as c:
                modes.add(json.load(c).get("comment", "").split()[1])
        except (OSError, ValueError, IndexError):
            modes.add("rows")
    return "+".join(sorted(modes))


def load_text(rows):
    loads = [r["load_average_1min"] for r in rows if finite(r.get("load_average_1min"))]
    if loads:
        return "1-min load average during the run %.1f to %.1f (median %.1f)" % (
            min(loads), max(loads), sorted(loads)[len(loads) // 2])
    return "load average at report time %.2f" % os.getloadavg()[0]


def meta_of(rows, args):
    first = rows[0] if rows else {}
    return {
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "machine": first.get("machine", platform.node()),
        "gl_renderer": first.get("gl_renderer", ""),
        "window": first.get("window", ""),
        "vtk_version": first.get("vtk_version", ""),
        "python": platform.python_version(),
        "mode": (mode_of_rows(args.report_only) if getattr(args, "report_only", None)
                 else "quick" if getattr(args, "quick", False) else "full"),
        "image_size": "%sx%s" % (first.get("width"), first.get("height")),
        "load_average": load_text(rows),
        "frames": "%s rounds x (%s warm-up + %s timed) frames per configuration" % (
            first.get("rounds"), (first.get("warmup_frames") or 0) // max(1, first.get("rounds") or 1),
            (first.get("frames") or 0) // max(1, first.get("rounds") or 1)),
        "note": ("timings on a shared machine (other jobs were running): medians over few "
                 "frames, expect noise of tens of percent; with a software OpenGL renderer "
                 "(llvmpipe) the 'GPU' work also runs on the CPU cores, so the CPU/GPU overlap "
                 "of the hybrid mapper cannot happen and its CPU stages (hole prediction) are "
                 "pure cost"),
    }


def meta_lines(meta):
    return ["- Machine: %s" % meta["machine"],
            "- GL_RENDERER: %s (%s)" % (meta["gl_renderer"], meta["window"]),
            "- VTK %s; %s run, %s images, %s; %s; %s" % (
                meta["vtk_version"], meta["mode"], meta["image_size"], meta["date"],
                meta["frames"], meta["load_average"]),
            "- Note: %s." % meta["note"]]


def write_markdown(path, rows, sp, meta):
    out = ["# hybridvr benchmark: error against run time", ""] + meta_lines(meta) + [
        "",
        "Error: vtkOIIOImageCompare of each mapper's image against vtkHybridReferenceIntegrator "
        "(continuous model), over R, G, B, A. Time: median (and min) of the timed frames, each "
        "Render() followed by glFinish. Speedup: vtkGPUVolumeRayCastMapper's median at the same "
        "sample distance divided by this row's. sd is in voxels (smallest spacing). The window "
        "stores 8 bits per channel, so even an exact image has RMSE ~1.1e-3 against the float "
        "reference; 'RMSE vs 8-bit ref' compares with the reference rounded to 8 bits.", ""]
    for scene, srows in by_scene(rows).items():
        out += ["## %s" % scene, "",
                "| mapper | config | median ms | min ms | RMSE | max abs | PSNR dB | RMSE vs 8-bit ref "
                "| GPU samples | skipped | hole rays | speedup vs vtk-gpu |",
                "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for r in srows:
            if r.get("status") != "ok":
                out.append("| %s | %s | failed: %s |  |  |  |  |  |  |  |  |  |" % (
                    r["mapper"], short_label(r), r.get("error", "").replace("|", "/")))
                continue
            out.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                r["mapper"], short_label(r), fmt(r["median_ms"], "%.1f"), fmt(r["min_ms"], "%.1f"),
                fmt(r["rmse"], "%.2e"), fmt(r["max_abs"], "%.3f"), fmt(r["psnr"], "%.1f"),
                fmt(r.get("rmse_8bit_reference"), "%.2e"),
                fmt_count(r.get("gpu_samples")), fmt_count(r.get("skipped_samples")),
                fmt_count(r.get("hole_rays")), fmt(sp.get(id(r)), "%.2fx")))
        out.append("")
    with open(path, "w") as f:
        f.write("\n".join(out))


def write_summary(path, rows, meta):
    lines = ["# hybridvr benchmark summary", ""] + meta_lines(meta) + [
        "",
        "For each vtkGPUVolumeRayCastMapper run: the fastest hybrid configuration whose RMSE "
        "against the reference is equal or lower, and the ratio of median frame times "
        "(> 1: the hybrid mapper is faster). Also the default hybrid configuration (N=32, "
        "tile 64) against vtk-gpu at the same sample distance.", "",
        "| scene | vtk-gpu sd | vtk-gpu ms | vtk-gpu RMSE | fastest hybrid at <= RMSE | hybrid ms "
        "| hybrid RMSE | ratio | default hybrid same sd: ms, RMSE, ratio |",
        "|---|---:|---:|---:|---|---:|---:|---:|---|"]
    text = []
    for scene, srows in by_scene(rows).items():
        good = ok_rows(srows)
        default = {sd_key(r): r for r in good if is_default_hybrid(r)}
        best_ratio = None
        for g, h, ratio in headline(srows):
            d = default.get(sd_key(g))
            dtext = ("%.1f ms, %.2e, %.2fx" % (d["median_ms"], d["rmse"], g["median_ms"] / d["median_ms"])
                     if d else "-")
            lines.append("| %s | %g | %.1f | %.2e | %s | %s | %s | %s | %s |" % (
                scene, round(g["sample_distance_factor"], 4), g["median_ms"], g["rmse"],
                short_label(h) if h else "none", fmt(h["median_ms"], "%.1f") if h else "-",
                fmt(h["rmse"], "%.2e") if h else "-", fmt(ratio, "%.2fx"), dtext))
            if ratio is not None and (best_ratio is None or ratio > best_ratio[0]):
                best_ratio = (ratio, g, h)
        if best_ratio:
            ratio, g, h = best_ratio
            t = "%s: hybrid %s is %.2fx %s than vtk-gpu at sd=%g vox with RMSE %.2e <= %.2e" % (
                scene, short_label(h), ratio if ratio >= 1 else 1 / ratio,
                "faster" if ratio >= 1 else "slower", round(g["sample_distance_factor"], 4),
                h["rmse"], g["rmse"])
        else:
            t = "%s: no hybrid configuration reaches vtk-gpu's RMSE" % scene
        gpu_half = [r for r in good if r["mapper"] == "vtk-gpu" and abs(r["sample_distance_factor"] - 0.5) < 1e-6]
        d = default.get(sd_key(gpu_half[0])) if gpu_half else None
        if d:
            g = gpu_half[0]
            t += ("; matched sd=0.5 vox, default hybrid: %.0f ms vs %.0f ms (%.2fx; by min time "
                  "%.2fx), RMSE %.2e vs %.2e") % (
                d["median_ms"], g["median_ms"], g["median_ms"] / d["median_ms"],
                g["min_ms"] / d["min_ms"], d["rmse"], g["rmse"])
        text.append(t)
    failed = [r for r in rows if r.get("status") != "ok"]
    lines += ["", "Headlines (best ratio per scene):", ""] + ["- " + t for t in text]
    if failed:
        lines += ["", "Failed runs:", ""] + ["- %s %s: %s" % (r["scene"], r["label"], r.get("error"))
                                             for r in failed]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return text


def write_plot(path, rows, meta):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    scenes = by_scene(rows)
    n = len(scenes)
    cols = min(3, max(1, n))
    nrows = (n + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(5.2 * cols, 4.2 * nrows), squeeze=False)
    style = {"vtk-gpu": ("tab:blue", "s"), "vtk-cpu": ("tab:green", "^"), "hybrid": ("tab:red", "o")}
    for ax, (scene, srows) in zip(axes.flat, scenes.items()):
        good = ok_rows(srows)
        for mapper in ("vtk-gpu", "vtk-cpu"):
            pts = sorted((r for r in good if r["mapper"] == mapper), key=lambda r: r["sample_distance"])
            if pts:
                c, m = style[mapper]
                ax.plot([r["median_ms"] for r in pts], [max(r["rmse"], 1e-7) for r in pts], "-" + m,
                        color=c, label=mapper, ms=6)
                for r in pts:
                    ax.annotate("%g" % round(r["sample_distance_factor"], 3),
                                (r["median_ms"], max(r["rmse"], 1e-7)), fontsize=6, color=c,
                                xytext=(3, 3), textcoords="offset points")
        dflt = sorted((r for r in good if is_default_hybrid(r)), key=lambda r: r["sample_distance"])
        c, m = style["hybrid"]
        if dflt:
            ax.plot([r["median_ms"] for r in dflt], [max(r["rmse"], 1e-7) for r in dflt], "-" + m,
                    color=c, label="hybrid N=32 tile=64", ms=6)
            for r in dflt:
                ax.annotate("%g" % round(r["sample_distance_factor"], 3),
                            (r["median_ms"], max(r["rmse"], 1e-7)), fontsize=6, color=c,
                            xytext=(3, 3), textcoords="offset points")
        others = [r for r in good if r["mapper"] == "hybrid" and not is_default_hybrid(r)]
        if others:
            ax.plot([r["median_ms"] for r in others], [max(r["rmse"], 1e-7) for r in others], "o",
                    mfc="none", color="tab:orange", label="hybrid variants (sd 0.5)", ms=6)
            for r in others:
                ax.annotate(variant_label(r),
                            (r["median_ms"], max(r["rmse"], 1e-7)), fontsize=5, color="tab:orange",
                            xytext=(3, -7), textcoords="offset points")
        front = pareto([(r["median_ms"], max(r["rmse"], 1e-7), r) for r in good])
        if front:
            xs, ys = [], []
            for i, (t, e, _) in enumerate(front):
                if i:
                    xs.append(t)
                    ys.append(ys[-1])
                xs.append(t)
                ys.append(e)
            ax.plot(xs, ys, "--", color="black", lw=1, alpha=0.6, label="Pareto front")
        ax.axhline(1.0 / (255.0 * math.sqrt(12.0)), color="gray", lw=0.8, ls=":",
                   label="8-bit rounding floor (smooth image)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(scene, fontsize=10)
        ax.set_xlabel("median frame time (ms)", fontsize=8)
        ax.set_ylabel("RMSE vs reference (RGBA)", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="both", alpha=0.25)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=5, fontsize=8, frameon=False)
    fig.suptitle("hybridvr: error against run time (%s, %s images; numbers on markers: sample "
                 "distance in voxels)\n%s; VTK %s; %s" % (
                     meta["mode"], meta["image_size"], meta["gl_renderer"], meta["vtk_version"],
                     meta["machine"]), fontsize=9)
    fig.tight_layout(rect=(0, 0.04, 1, 0.95))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def report(rows, out_dir, args, copy_dir):
    os.makedirs(out_dir, exist_ok=True)
    meta = meta_of(rows, args)
    sp = speedups(rows)
    with open(os.path.join(out_dir, "results.json"), "w") as f:
        json.dump({"meta": meta, "rows": rows}, f, indent=1)
    write_csv(os.path.join(out_dir, "results.csv"), rows, sp)
    write_markdown(os.path.join(out_dir, "results.md"), rows, sp, meta)
    text = write_summary(os.path.join(out_dir, "summary.md"), rows, meta)
    write_plot(os.path.join(out_dir, "plot.png"), rows, meta)
    print("\n".join(meta_lines(meta)))
    print("\n".join(text))
    print("results: " + out_dir)
    if copy_dir:
        os.makedirs(copy_dir, exist_ok=True)
        for name in ("plot.png", "summary.md"):
            shutil.copyfile(os.path.join(out_dir, name), os.path.join(copy_dir, name))
        print("copied plot.png and summary.md to " + copy_dir)


# ----------------------------------------------------------------------------- main
def main(argv):
    p = argparse.ArgumentParser(description="hybridvr benchmark: error against run time")
    p.add_argument("--build", default=os.path.join(ROOT, "build"), help="build directory")
    p.add_argument("--out", help="results directory (default <build>/benchmark)")
    p.add_argument("--quick", action="store_true", help="128x128, fewer configurations and frames")
    p.add_argument("--scenes", help="comma-separated scene names of Testing/Benchmark/scenes")
    p.add_argument("--scene", action="append", default=[], help="an extra scene file (repeatable)")
    p.add_argument("--size", type=int, help="image edge in pixels (default 256, quick 128)")
    p.add_argument("--frames", type=int, help="timed frames per configuration and round (default 3)")
    p.add_argument("--warmup", type=int, help="warm-up frames per configuration and round (default 1)")
    p.add_argument("--rounds", type=int,
                   help="rounds over the configuration list, times pooled (default 3, quick 1)")
    p.add_argument("--time-budget", type=float, default=30.0,
                   help="seconds per configuration (all rounds) after which no more timed frames start")
    p.add_argument("--images", action="store_true", help="also save every configuration's image")
    p.add_argument("--copy-to-readme-dir", help="copy plot.png and summary.md there")
    p.add_argument("--no-copy", action="store_true", help="copy nothing into the source tree")
    p.add_argument("--report-only", nargs="+", metavar="ROWS.jsonl",
                   help="make the reports from existing rows, run nothing")
    args = p.parse_args(argv)
    args.size = args.size or (128 if args.quick else 256)
    args.frames = args.frames or 3
    args.warmup = args.warmup if args.warmup is not None else 1
    args.rounds = args.rounds or (1 if args.quick else 3)
    out_dir = os.path.abspath(args.out or os.path.join(args.build, "benchmark"))
    copy_dir = None
    if not args.no_copy:
        copy_dir = args.copy_to_readme_dir or (None if (args.quick or args.report_only)
                                               else os.path.join(HERE, "results"))

    if args.report_only:
        rows = read_rows(args.report_only)
        if not rows:
            log("no rows in " + ", ".join(args.report_only))
            return 1
        report(rows, out_dir, args, copy_dir)
        return 0

    exe = os.path.join(args.build, "bin", "hybridvr-benchmark")
    if not os.path.exists(exe):
        log("no %s: build the project first (cmake --build %s)" % (exe, args.build))
        return 2
    names = args.scenes.split(",") if args.scenes else list(DEFAULT_SCENES)
    files = [os.path.join(SCENES_DIR, n + ".json") for n in names] + [os.path.abspath(s) for s in args.scene]
    rows, skipped = [], []
    t0 = time.time()
    for scene_file in files:
        if not os.path.exists(scene_file):
            log("no scene " + scene_file)
            return 2
        volume = volume_of(scene_file)
        if not os.path.exists(volume) and os.path.basename(volume) == "bench_sphere.vti":
            os.makedirs(os.path.dirname(volume), exist_ok=True)
            make_sphere(volume)
        if not os.path.exists(volume):
            log("skipping %s: %s is missing (run Utilities/prepare_data.py)" % (scene_file, volume))
            skipped.append(scene_file)
            continue
        rows += run_scene(exe, scene_file, out_dir, args)
    log("all scenes in %.0f s" % (time.time() - t0))
    if not rows:
        log("no results")
        return 1
    report(rows, out_dir, args, copy_dir)
    return 0 if all(r.get("status") == "ok" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
