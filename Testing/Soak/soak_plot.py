"""Plots a hybridvr-soak CSV: memory, OpenGL objects and frame time against the frame number.

    python3 soak_plot.py SOAK.csv OUT.png [--summary SOAK.json] [--copy-summary DEST.json]

(`cmake --build build --target soak` runs the 10,000-frame soak and this script.)
"""
import argparse
import csv
import json
import shutil

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

KINDS = ["textures", "buffers", "framebuffers", "renderbuffers", "vertex_arrays", "queries",
         "programs", "shaders"]


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    frame = np.array([int(r["frame"]) for r in rows])
    data = {
        "frame": frame,
        "frame_ms": np.array([float(r["frame_ms"]) for r in rows]),
        "rss_mib": np.array([float(r["rss_kib"]) for r in rows]) / 1024.0,
        "heap_mib": np.array([float(r["heap_kib"]) for r in rows]) / 1024.0,
    }
    sampled = [r for r in rows if r["gl_total"] != ""]
    data["gl_frame"] = np.array([int(r["frame"]) for r in sampled])
    data["gl_total"] = np.array([int(r["gl_total"]) for r in sampled])
    for kind in KINDS:
        data["gl_" + kind] = np.array([int(r["gl_" + kind]) for r in sampled])
    return data


def rolling_median(values, window):
    half = window // 2
    padded = np.pad(values, half, mode="edge")
    return np.array([np.median(padded[i:i + window]) for i in range(len(values))])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("png")
    parser.add_argument("--summary", help="the soak's JSON summary, for the title")
    parser.add_argument("--copy-summary", help="copy the summary here (e.g. results/)")
    args = parser.parse_args()
    d = read(args.csv)
    summary = {}
    if args.summary:
        with open(args.summary) as f:
            summary = json.load(f)
        if args.copy_summary:
            shutil.copyfile(args.summary, args.copy_summary)

    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    releases = [f for f in range(249, int(d["frame"].max()) + 1, 250)]

    ax = axes[0]
    ax.plot(d["frame"], d["rss_mib"], color="tab:blue", lw=1, label="resident set (RSS)")
    ax.plot(d["frame"], d["heap_mib"], color="tab:orange", lw=1,
            label="heap in use (malloc, mallinfo2)")
    ax.set_ylabel("MiB")
    ax.set_ylim(0, max(d["rss_mib"].max(), d["heap_mib"].max()) * 1.15)
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title("memory")

    ax = axes[1]
    ax.plot(d["gl_frame"], d["gl_total"], color="black", lw=1.2, label="all")
    for kind in KINDS:
        values = d["gl_" + kind]
        if values.max() > 0:
            ax.plot(d["gl_frame"], values, lw=0.8, label=kind.replace("_", " "))
    ax.set_ylabel("objects")
    ax.set_ylim(0, d["gl_total"].max() * 1.25)
    ax.legend(loc="upper right", fontsize=7, ncol=5)
    ax.set_title("OpenGL objects in the context (probed with glIs*)")

    ax = axes[2]
    ax.plot(d["frame"], d["frame_ms"], ".", ms=1, color="tab:gray", alpha=0.5,
            label="frame (Render + glFinish)")
    window = 101 if len(d["frame"]) > 1000 else 21
    ax.plot(d["frame"], rolling_median(d["frame_ms"], window), color="tab:red", lw=1.2,
            label="rolling median (%d frames)" % window)
    ax.set_yscale("log")
    ax.set_ylabel("ms")
    ax.set_xlabel("frame")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("frame time")
    for a in axes:
        for f in releases:
            a.axvline(f, color="tab:green", lw=0.4, alpha=0.35)
        a.grid(True, alpha=0.3)

    title = "hybridvr-soak: %d frames" % (int(d["frame"].max()) + 1)
    if summary:
        title += ("  (heap %+.1f KiB/frame, GL objects %+.4f/frame after frame %d; "
                  "green: ReleaseGraphicsResources)" % (
                      summary["heap_kib"]["slope_per_frame"],
                      summary["gl_objects"]["slope_per_frame"], summary["warmup"]))
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(args.png, dpi=110)
    print("wrote", args.png)


if __name__ == "__main__":
    main()
