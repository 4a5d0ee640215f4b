"""Example: headless batches with hybridvr.simple: many files, then many camera positions.

    /usr/bin/python3 batch_render.py OUTDIR VOLUME [VOLUME ...] [--preset=NAME] [--views=K]

Each volume is rendered to OUTDIR/<name>.png with a preset; then the first volume from K
directions around it (OUTDIR/orbit_000.exr, ..., float values kept) and as OUTDIR/orbit.gif.
A progress bar shows on stderr. Statistics go to OUTDIR/orbit.json.
"""
import os
import sys

from hybridvr.simple import (BatchError, CreateView, OpenVolume, Orbit, RenderFiles, ResetCamera,
                             SaveAnimation, SaveScreenshots, Show)


def main(argv):
    options = dict(a[2:].split("=", 1) for a in argv[1:] if a.startswith("--") and "=" in a)
    args = [a for a in argv[1:] if not a.startswith("--")]
    if len(args) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    outdir, volumes = args[0], args[1:]
    preset = options.get("preset", "mri")
    views = int(options.get("views", "8"))
    os.makedirs(outdir, exist_ok=True)

    CreateView(size=(256, 256), background=(0.05, 0.05, 0.08))

    # 1. A batch over files: one image each (a file that fails is reported; the rest go on).
    try:
        results = RenderFiles(volumes, os.path.join(outdir, "{stem}.png"), preset=preset)
    except BatchError as error:
        print("some files failed:", error, file=sys.stderr)
        results = error.results
    for r in results:
        print("%s -> %s" % (r["input"], r["output"] or r["error"]))

    # 2. A batch over camera positions: an orbit of the first volume.
    Show(OpenVolume(volumes[0]), preset=preset)
    ResetCamera()
    frames = SaveScreenshots(os.path.join(outdir, "orbit_%03d.exr"), Orbit(views, elevation=20),
                             statistics=os.path.join(outdir, "orbit.json"))
    SaveAnimation(os.path.join(outdir, "orbit.gif"), Orbit(views, elevation=20), fps=8)
    print("wrote %d orbit frames and orbit.gif, %.0f ms a frame on average"
          % (len(frames), sum(f["frame_ms"] for f in frames) / len(frames)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
