#!/usr/bin/python3
"""The install test: `cmake --install` into a temporary prefix, then use what it installed from
outside the source and build trees, as another project would.

    test_install.py BUILD_DIR WORK_DIR

1. the files: libraries, headers, CMake package, hybridvr, the Python package, hybridvr.pth, the
   examples;
2. the installed hybridvr program (no LD_LIBRARY_PATH; its libraries are the prefix's): --version,
   info, render;
3. Python: the package from the prefix (PYTHONPATH, and through hybridvr.pth as Debian's python3
   reads it for /usr/local), then the installed render_volume.py example;
4. C++: the installed examples (a CMake project that calls find_package(hybridvr)) configured
   against the prefix, built, and MapperSwap run.
Exit 0 on success; 125 ("SKIP: ...") when everything but rendering passed and no OpenGL window
backend works here; 1 otherwise.
"""
import glob
import os
import shutil
import subprocess
import sys

PYTHON = "/usr/bin/python3"


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def run(command, cwd, env=None, timeout=600):
    """Run with a clean environment: no LD_LIBRARY_PATH, no PYTHONPATH unless given."""
    base = {k: v for k, v in os.environ.items() if k not in ("LD_LIBRARY_PATH", "PYTHONPATH")}
    base.update(env or {})
    result = subprocess.run(command, cwd=cwd, env=base, capture_output=True, text=True,
                            timeout=timeout)
    return result


def check(result, what):
    if result.returncode != 0:
        fail("%s exited with %d:\n%s\n%s" % (what, result.returncode, result.stdout, result.stderr))
    return result


def write_volume(path):
    """A small ball volume (VTK XML, ASCII), so that the test needs no data."""
    n = 24
    c = (n - 1) / 2.0
    values = " ".join(str(int(max(0.0, 1.0 - ((i - c) ** 2 + (j - c) ** 2 + (k - c) ** 2) ** 0.5
                                  / 10.0) * 1000))
                      for k in range(n) for j in range(n) for i in range(n))
    with open(path, "w") as out:
        out.write('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="0.1">\n'
                  '<ImageData WholeExtent="0 %d 0 %d 0 %d" Origin="0 0 0" Spacing="1 1 1">\n'
                  '<Piece Extent="0 %d 0 %d 0 %d"><PointData Scalars="d">\n'
                  '<DataArray type="UInt16" Name="d" format="ascii">%s</DataArray>\n'
                  '</PointData></Piece></ImageData></VTKFile>\n' % ((n - 1,) * 6 + (values,)))


def libraries_from(binary, prefix):
    """Every libhybridvr library the binary loads must come from the prefix."""
    result = run(["ldd", binary], cwd="/")
    for line in result.stdout.splitlines():
        if "libhybridvr" in line and (prefix + "/") not in line:
            fail("%s loads %s from outside the prefix" % (binary, line.strip()))


def main():
    build, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    prefix = os.path.join(work, "prefix")
    outside = os.path.join(work, "elsewhere")  # the current directory of every program run
    os.makedirs(outside)
    write_volume(os.path.join(outside, "ball.vti"))

    # 1. cmake --install and the files.
    check(run(["cmake", "--install", build, "--prefix", prefix], cwd=work), "cmake --install")
    version = "%d.%d" % sys.version_info[:2]
    expected = ["bin/hybridvr", "lib/cmake/hybridvr/hybridvr-config.cmake",
                "lib/cmake/hybridvr/hybridvr-config-version.cmake",
                "lib/cmake/hybridvr/hybridvr-targets.cmake",
                "include/hybridvr/vtkHybridVolumeRayCastMapper.h",
                "include/hybridvr/vtkHybridRenderWindowFactory.h",
                "include/hybridvr/vtkHybridFloatCapture.h",
                "lib/python3/dist-packages/hybridvr/__init__.py",
                "lib/python3/dist-packages/hybridvr/simple.py",
                "lib/python%s/dist-packages/hybridvr.pth" % version,
                "share/hybridvr/examples/Cxx/CMakeLists.txt",
                "share/hybridvr/examples/Python/render_volume.py"]
    for name in expected:
        if not os.path.exists(os.path.join(prefix, name)):
            fail("cmake --install did not install %s" % name)
    if not glob.glob(os.path.join(prefix, "lib*", "libhybridvrRenderingHybridVolume.so*")):
        fail("cmake --install did not install libhybridvrRenderingHybridVolume.so")
    if not glob.glob(os.path.join(prefix, "lib/python3/dist-packages/hybridvr/hybridvrRenderingTools*.so")):
        fail("cmake --install did not install the wrapped Python modules")
    print("ok: installed files")

    # 2. The installed program.
    hybridvr = os.path.join(prefix, "bin", "hybridvr")
    libraries_from(hybridvr, prefix)
    out = check(run([hybridvr, "--version"], cwd=outside), "hybridvr --version").stdout
    if not out.startswith("hybridvr "):
        fail("hybridvr --version printed %r" % out)
    info = check(run([hybridvr, "info", "ball.vti", "--json"], cwd=outside), "hybridvr info")
    if '"dimensions"' not in info.stdout:
        fail("hybridvr info printed no dimensions: " + info.stdout)
    with open(os.path.join(outside, "scene.json"), "w") as scene:
        scene.write('{"volume": {"file": "ball.vti"}, "image": {"width": 48, "height": 48}}')
    render = run([hybridvr, "render", "scene.json", "--output", "cli.png"], cwd=outside)
    no_gl = "no OpenGL window backend works" in render.stderr
    if not no_gl:
        check(render, "the installed hybridvr render")
    print("ok: installed hybridvr" + (" (rendering skipped: no OpenGL)" if no_gl else ""))

    # 3. Python, from the prefix only: PYTHONPATH, then hybridvr.pth as a site folder.
    site_packages = os.path.join(prefix, "lib", "python3", "dist-packages")
    probe = ("import hybridvr, hybridvr.simple; print(hybridvr.__file__); "
             "print(hybridvr.vtkHybridImageFormats.KeepsFloat('a.exr'))")
    got = check(run([PYTHON, "-c", probe], cwd=outside, env={"PYTHONPATH": site_packages}),
                "import hybridvr (PYTHONPATH)").stdout.split()
    if not got or not got[0].startswith(prefix) or got[-1] != "True":
        fail("import hybridvr found %r, not the prefix's package" % got)
    pth_site = os.path.join(prefix, "lib", "python%s" % version, "dist-packages")
    via_pth = "import site; site.addsitedir(%r); " % pth_site + probe
    got = check(run([PYTHON, "-c", via_pth], cwd=outside), "import hybridvr (hybridvr.pth)").stdout.split()
    if not got or not got[0].startswith(prefix):
        fail("hybridvr.pth did not lead to the prefix's package: %r" % got)
    if not no_gl:
        example = os.path.join(prefix, "share/hybridvr/examples/Python/render_volume.py")
        check(run([PYTHON, example, "ball.vti", "py.png"], cwd=outside,
                  env={"PYTHONPATH": site_packages}), "the installed render_volume.py")
        if not os.path.getsize(os.path.join(outside, "py.png")):
            fail("render_volume.py wrote an empty py.png")
    print("ok: Python package")

    # 4. C++: the installed examples as a project of their own, against the prefix.
    source = os.path.join(prefix, "share", "hybridvr", "examples", "Cxx")
    binary = os.path.join(work, "examples-build")
    check(run(["cmake", "-S", source, "-B", binary, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
               "-DCMAKE_PREFIX_PATH=" + prefix], cwd=work), "configuring the examples")
    check(run(["cmake", "--build", binary, "--target", "MapperSwap", "BatchRender"], cwd=work),
          "building the examples")
    swap = os.path.join(binary, "MapperSwap")
    libraries_from(swap, prefix)
    if not no_gl:
        check(run([swap, "ball.vti", "--output", "cxx.png"], cwd=outside), "the installed MapperSwap")
        check(run([os.path.join(binary, "BatchRender"), "--views", "1", "--size", "48",
                   "--output-dir", "batch", "ball.vti"], cwd=outside), "the installed BatchRender")
    print("ok: C++ project with find_package(hybridvr)")
    if no_gl:
        print("SKIP: everything but rendering passed; no OpenGL window backend works here")
        return 125
    return 0


if __name__ == "__main__":
    sys.exit(main())
