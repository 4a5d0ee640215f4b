#!/usr/bin/python3
"""Runs the README's "From the shell" and "From Python" code as a new user would, in a folder
of its own: head.nii.gz is Colin27 (data/ch2.nii.gz) where Utilities/prepare_data.py put it, else
a synthetic head-sized NIfTI; a.nii.gz and b.nii.gz are copies. The code blocks are taken from
README.md as they are written; only the view is made small first (64 x 64) to keep the test short.

    test_readme.py README.md BUILD_DIR WORK_DIR
"""
import os
import re
import shutil
import subprocess
import sys


def block(readme, heading, language):
    """The first ```language block after the heading."""
    at = readme.index(heading)
    match = re.compile(r"```%s\n(.*?)```" % language, re.S).search(readme, at)
    return match.group(1)


def write_head(path):
    import numpy as np
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkNIFTIImageWriter

    z, y, x = np.mgrid[0:90, 0:108, 0:90]
    r = np.sqrt(((x - 45) / 40.0) ** 2 + ((y - 54) / 50.0) ** 2 + ((z - 45) / 40.0) ** 2)
    values = (np.clip(1.2 - r, 0, 1) * 254).astype(np.uint8)
    image = vtkImageData()
    image.SetDimensions(90, 108, 90)
    image.SetSpacing(2, 2, 2)
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(values.ravel(), deep=True))
    writer = vtkNIFTIImageWriter()
    writer.SetInputData(image)
    writer.SetFileName(path)
    writer.Write()


def main():
    readme_path, build, work = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
    readme = open(readme_path).read()
    shell = block(readme, "### From the shell", "sh")
    python = block(readme, "### From Python", "python")
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    data = os.path.join(os.environ.get("HYBRIDVR_DATA_DIR", ""), "ch2.nii.gz")
    head = os.path.join(work, "head.nii.gz")
    if os.path.exists(data):
        shutil.copy(data, head)
    else:
        print("note: %s is missing; a synthetic head stands in" % data)
        write_head(head)
    for name in ("a.nii.gz", "b.nii.gz"):
        shutil.copy(head, os.path.join(work, name))
    env = dict(os.environ, PATH=os.path.join(build, "bin") + os.pathsep + os.environ["PATH"],
               PYTHONPATH=os.path.join(build, "lib", "python3", "dist-packages"))
    env.pop("LD_LIBRARY_PATH", None)

    result = subprocess.run(["bash", "-e", "-c", shell], cwd=work, env=env, capture_output=True,
                            text=True, timeout=600)
    print(result.stdout, result.stderr)
    if "no OpenGL window backend works" in result.stderr:
        print("SKIP: no OpenGL window backend works here")
        return 125
    if result.returncode != 0:
        print("FAIL: the README's shell code exited with %d" % result.returncode)
        return 1
    for name in ("head.png", "head_stats.json", "head.gif", "frames/head_0011.png"):
        if not os.path.exists(os.path.join(work, name)):
            print("FAIL: the README's shell code did not write %s" % name)
            return 1

    script = "from hybridvr.simple import CreateView\nCreateView(size=(64, 64))\n" + python
    result = subprocess.run([sys.executable, "-c", script], cwd=work, env=env, capture_output=True,
                            text=True, timeout=600)
    print(result.stdout, result.stderr)
    if result.returncode != 0:
        print("FAIL: the README's Python code exited with %d" % result.returncode)
        return 1
    for name in ("head.png", "head_stats.json", "orbit_11.exr", "orbit.gif", "flight.gif", "a.png", "b.png"):
        if not os.path.exists(os.path.join(work, name)):
            print("FAIL: the README's Python code did not write %s" % name)
            return 1
    print("ok: the README's shell and Python code ran and wrote their files")
    return 0


if __name__ == "__main__":
    sys.exit(main())
