"""Example: an image of your own volume in a few lines, with hybridvr.simple.

    /usr/bin/python3 render_volume.py VOLUME [OUT.png] [--preset=ct-bone|ct-soft-tissue|mri|label-map]

VOLUME: .vti, .mhd, .mha, .nii, .nii.gz, .nrrd, .nhdr, .vtk or a DICOM folder. OUT: any format
OpenImageIO writes (.png, .jpg, .exr keeps float values, ...). Writes OUT.json beside it with the
frame's statistics. (hybridvr installed, or PYTHONPATH=<build>/lib/python3/dist-packages.)
"""
import sys

from hybridvr.simple import *  # noqa: F401,F403


def main(argv):
    options = dict(a[2:].split("=", 1) for a in argv[1:] if a.startswith("--") and "=" in a)
    args = [a for a in argv[1:] if not a.startswith("--")]
    if not args:
        print(__doc__, file=sys.stderr)
        return 2
    output = args[1] if len(args) > 1 else "volume.png"
    preset = options.get("preset", "mri")

    volume = OpenVolume(args[0])
    Show(volume, preset=preset)
    SetViewSize(400, 400)
    ResetCamera()
    Azimuth(30)
    Elevation(15)
    stats = SaveScreenshot(output, statistics=output + ".json")
    print("wrote %s: %d x %d, %.0f ms, %d rays" % (output, stats["width"], stats["height"],
                                                  stats["frame_ms"], stats["rays"]))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except (ValueError, OSError, HybridVRError) as error:  # noqa: F405
        print("render_volume.py: %s" % error, file=sys.stderr)
        sys.exit(1)
