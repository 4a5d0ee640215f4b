"""Example: a volume in a window on the screen, with VTK's trackball camera (left drag turns,
right drag zooms, middle drag pans, q closes). It needs an X display; run it under
`xvfb-run -a` for a virtual one.

    /usr/bin/python3 interactive_window.py [VOLUME] [--frames=N] [--screenshot=OUT.png]

--frames=N renders N frames turning the camera a full circle and returns (no interaction);
--screenshot saves a headless image of the view afterwards.
"""
import sys

import numpy as np

from hybridvr.simple import HybridVRError, Interact, OpenVolume, SaveScreenshot, Show, VolumeFromArray


def main(argv):
    options = dict(a[2:].split("=", 1) for a in argv[1:] if a.startswith("--") and "=" in a)
    args = [a for a in argv[1:] if not a.startswith("--")]
    if args:
        volume = OpenVolume(args[0])
    else:  # a ball with a soft edge
        z, y, x = np.mgrid[-32:32, -32:32, -32:32]
        volume = VolumeFromArray(np.clip(1.0 - np.sqrt(x * x + y * y + z * z) / 28.0, 0, 1))
    Show(volume, preset="mri")
    frames = int(options["frames"]) if "frames" in options else None
    try:
        Interact(frames=frames)
    except HybridVRError as error:
        print(error, file=sys.stderr)
        return 1
    if frames:
        print("rendered %d frames in a window on the screen" % frames)
    if "screenshot" in options:
        SaveScreenshot(options["screenshot"])
        print("wrote", options["screenshot"])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
