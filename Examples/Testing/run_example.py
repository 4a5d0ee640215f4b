#!/usr/bin/python3
"""Runs one example as a user would and checks what it wrote (the examples' ctest driver).

    run_example.py [--out DIR] [--volume NAME.vti ...] [--require FILE ...] [--display]
                   [--expect FILE ...] [--stdout REGEX] -- COMMAND ARGS...

--out DIR       emptied first; the command runs in it (relative names in ARGS land there)
--volume NAME   write a small synthetic volume NAME.vti into DIR first (a soft ball, uint16)
--require FILE  skip (exit 125, "SKIP: ...") when FILE is missing (e.g. a volume of data/)
--display       the command needs an X display: $DISPLAY, else xvfb-run -a, else skip
--expect FILE   FILE (relative to DIR) must exist afterwards and hold a picture that is not blank
--stdout REGEX  the command's stdout must match
A command that finds no OpenGL window backend at all is reported as skipped, not passed.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys


def skip(why):
    print("SKIP: " + why)
    sys.exit(125)


def write_volume(path, n=32):
    """A ball of radius n/2.5 with a soft edge: uint16 values 0..1000, VTK XML ASCII."""
    values = []
    c = (n - 1) / 2.0
    for k in range(n):
        for j in range(n):
            for i in range(n):
                r = ((i - c) ** 2 + (j - c) ** 2 + (k - c) ** 2) ** 0.5 / (n / 2.5)
                values.append(str(int(max(0.0, 1.0 - r) * 1000)))
    with open(path, "w") as out:
        out.write('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="0.1">\n'
                  '<ImageData WholeExtent="0 %d 0 %d 0 %d" Origin="0 0 0" Spacing="1 1 1">\n'
                  '<Piece Extent="0 %d 0 %d 0 %d"><PointData Scalars="density">\n'
                  '<DataArray type="UInt16" Name="density" format="ascii">\n%s\n</DataArray>\n'
                  '</PointData></Piece></ImageData></VTKFile>\n'
                  % ((n - 1,) * 6 + (" ".join(values),)))


def check_picture(path):
    """The file holds a picture that is not one flat color (first subimage)."""
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        return "was not written"
    try:
        import numpy as np
        import OpenImageIO as oiio
    except ImportError:
        return None  # no OpenImageIO for Python: existence is all we can check
    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)
    image = oiio.ImageInput.open(path, config)
    if not image:
        return "cannot be read: " + oiio.geterror()
    pixels = np.asarray(image.read_image(format=oiio.FLOAT), dtype=float)
    image.close()
    channels = pixels.reshape(-1, pixels.shape[-1])
    if not np.all(np.isfinite(channels)):
        return "holds values that are not finite"
    spread = float(channels[:, :3].std(axis=0).max())
    if spread < 1e-3:
        return "is blank (one flat color)"
    return None


def main():
    argv = sys.argv[1:]
    if "--" not in argv:
        sys.exit("usage: run_example.py [options] -- COMMAND ARGS...")
    split = argv.index("--")
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default=".")
    parser.add_argument("--volume", action="append", default=[])
    parser.add_argument("--require", action="append", default=[])
    parser.add_argument("--display", action="store_true")
    parser.add_argument("--expect", action="append", default=[])
    parser.add_argument("--stdout")
    parser.add_argument("--timeout", type=float, default=240)
    options = parser.parse_args(argv[:split])
    command = argv[split + 1:]

    for path in options.require:
        if not os.path.exists(path):
            skip("%s is missing (Utilities/prepare_data.py puts the real volumes there)" % path)
    if os.path.isdir(options.out):
        shutil.rmtree(options.out)
    os.makedirs(options.out)
    for name in options.volume:
        write_volume(os.path.join(options.out, name))
    if options.display and not os.environ.get("DISPLAY"):
        if not shutil.which("xvfb-run"):
            skip("the example needs an X display: DISPLAY is not set and xvfb-run is missing "
                 "(Debian: apt-get install xvfb xauth)")
        command = ["xvfb-run", "-a", "-s", "-screen 0 1024x768x24"] + command

    result = subprocess.run(command, cwd=options.out, capture_output=True, text=True,
                            timeout=options.timeout)
    sys.stdout.write(result.stdout)
    sys.stderr.write(result.stderr)
    if result.returncode != 0:
        if "no OpenGL window backend works" in result.stderr:
            skip("no OpenGL window backend works here")
        print("FAIL: %s exited with %d" % (command[0], result.returncode))
        return 1
    if options.stdout and not re.search(options.stdout, result.stdout):
        print("FAIL: the output does not match %r" % options.stdout)
        return 1
    for name in options.expect:
        problem = check_picture(os.path.join(options.out, name))
        if problem:
            print("FAIL: %s %s" % (name, problem))
            return 1
        print("ok: %s" % name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
