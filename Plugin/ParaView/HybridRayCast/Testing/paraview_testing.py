"""Runs hybrid_ray_cast.py under pvbatch (one rank, or several under mpiexec) for the tests.

The tests themselves run in the system Python with hybridvr (python3-vtk9); pvbatch runs with
ParaView's Python modules from python3-paraview, unpacked into the build tree, on PYTHONPATH.
"""
import glob
import json
import os
import pathlib
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "Testing"))

from plugin_testing import frame_log, run  # noqa: E402

SCRIPT = HERE / "hybrid_ray_cast.py"
BASELINES = HERE / "Data" / "Baseline"
VOLUME = pathlib.Path(os.environ.get("HYBRIDVR_DATA_DIR", "data")) / "brainsmall.vti"
TEMP = pathlib.Path(os.environ.get("HYBRIDVR_TEMP_DIR", "/tmp")) / "ParaViewPlugin"
BUILD = os.environ.get("HYBRIDVR_PARAVIEW_BUILD_DIR", "")
PVBATCH = os.environ.get("HYBRIDVR_PVBATCH", "")
MPIEXEC = os.environ.get("HYBRIDVR_MPIEXEC", "")
PVPYTHONPATH = os.environ.get("HYBRIDVR_PARAVIEW_PYTHONPATH", "")


def plugin_library():
    found = glob.glob(os.path.join(BUILD, "lib", "paraview-*", "plugins", "HybridRayCast",
                                   "HybridRayCast.so"))
    return found[0] if found else None


def require():
    """Skips (with the reason) where something the tests need is missing."""
    if not VOLUME.exists():
        pytest.skip(f"{VOLUME} is missing (run Utilities/prepare_data.py)")
    if not PVBATCH or not os.path.exists(PVBATCH):
        pytest.skip("pvbatch was not found (Debian: paraview)")
    if not os.path.isdir(os.path.join(PVPYTHONPATH, "paraview")):
        pytest.skip(f"ParaView's Python modules are not in {PVPYTHONPATH}")
    if not plugin_library():
        pytest.fail(f"the plugin library was not built under {BUILD}")


def pvbatch(name, env, ranks=1, extra=()):
    """Runs the script; returns (output folder, run.json as a dict, frame logs by process)."""
    out = TEMP / name
    out.mkdir(parents=True, exist_ok=True)
    for stale in list(out.glob("*.png")) + list(out.glob("*.json")) + list(out.glob("*.jsonl")):
        stale.unlink()
    env = dict(env)
    env["PYTHONPATH"] = PVPYTHONPATH
    env["HYBRIDVR_FRAME_LOG"] = str(out / "frames-%p.jsonl")
    env.pop("VTK_AUTOLOAD_PATH", None)  # ParaView's own Volume must stay VTK's mapper
    command = [PVBATCH, SCRIPT, "--plugin", plugin_library(), "--data", VOLUME, "--out", out]
    command += list(extra)
    if ranks > 1:
        if os.geteuid() == 0:  # Open MPI refuses root unless told twice
            env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
            env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
        forwarded = []
        for name_ in ("DISPLAY", "XAUTHORITY", "PYTHONPATH", "HYBRIDVR_FRAME_LOG"):
            if name_ in env:
                forwarded += ["-x", name_]
        command = [MPIEXEC, "--oversubscribe", "-n", str(ranks)] + forwarded + command
    done = run(command, env, timeout=500)
    assert done.returncode == 0, f"{command} failed ({done.returncode}):\n{done.stdout}\n{done.stderr}"
    with open(out / "run.json") as f:
        result = json.load(f)
    logs = {path.name: frame_log(path) for path in sorted(out.glob("frames-*.jsonl"))}
    return out, result, logs
