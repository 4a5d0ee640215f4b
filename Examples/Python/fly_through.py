"""Example: a fly-through inside a volume, as in virtual colonoscopy, with hybridvr.simple.

    /usr/bin/python3 fly_through.py OUT.gif|OUT.mp4 [--frames=N] [--volume=CT --path=POINTS.txt]

Without --volume it builds a synthetic "colon" (a tube with folds) and flies along its
centerline. With your own CT: --volume=ct.nii.gz --path=centerline.txt (one "x y z" world point
per line) uses the ct-soft-tissue preset. The frames become an animated GIF (or MP4 where ffmpeg
is installed); the first one is also saved as OUT_first.png.
"""
import math
import os
import sys

import numpy as np

from hybridvr.simple import (CreateView, FlyThrough, OpenVolume, SaveAnimation, SaveScreenshot,
                             SetCamera, Show, VolumeFromArray)

LENGTH, WIDTH = 128, 48


def center(x):
    """The centerline of the synthetic tube at x (voxel = world coordinates)."""
    return [x, 0.5 * (WIDTH - 1) + 6.0 * math.sin(2 * math.pi * x / LENGTH),
            0.5 * (WIDTH - 1) + 4.0 * math.sin(4 * math.pi * x / LENGTH)]


def synthetic_colon():
    """A tube wall of radius ~12 voxels with folds every 16 voxels (values in [0, 1])."""
    k, j, i = np.meshgrid(np.arange(WIDTH), np.arange(WIDTH), np.arange(LENGTH), indexing="ij")
    cy = 0.5 * (WIDTH - 1) + 6.0 * np.sin(2 * np.pi * i / LENGTH)
    cz = 0.5 * (WIDTH - 1) + 4.0 * np.sin(4 * np.pi * i / LENGTH)
    radius = 12.0 * (1.0 - 0.15 * np.cos(2 * np.pi * i / 16.0))
    r = np.hypot(j - cy, k - cz)
    return np.exp(-((r - radius) / 2.0) ** 2).astype(np.float32)


def main(argv):
    options = dict(a[2:].split("=", 1) for a in argv[1:] if a.startswith("--") and "=" in a)
    args = [a for a in argv[1:] if not a.startswith("--")]
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    output = args[0]
    frames = int(options.get("frames", "24"))

    CreateView(size=(192, 192))
    if "volume" in options:
        volume = OpenVolume(options["volume"])
        Show(volume, preset="ct-soft-tissue")
        path = np.loadtxt(options["path"], ndmin=2).tolist()
    else:
        volume = VolumeFromArray(synthetic_colon())
        Show(volume, opacity=[[0, 0], [0.25, 0], [0.6, 0.5], [1, 0.9]],
             color=[[0, 0.6, 0.25, 0.2], [1, 1.0, 0.75, 0.65]], shade=True)
        path = [center(x) for x in np.linspace(6, LENGTH - 8, 12)]

    # The first frame as an image, then the whole flight as an animation.
    first = path[0]
    ahead = path[1]
    SetCamera(position=first, focal_point=ahead, view_up=[0, 0, 1], view_angle=70)
    root, _ = os.path.splitext(output)
    SaveScreenshot(root + "_first.png")
    SaveAnimation(output, FlyThrough(path, frames=frames, look_ahead=8.0, view_angle=70), fps=12)
    print("wrote %s (%d frames) and %s_first.png" % (output, frames, root))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
