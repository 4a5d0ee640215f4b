"""The object-factory plugin in unmodified VTK programs.

An ordinary VTK Python script (volume_rendering.py, vtkGPUVolumeRayCastMapper) and an ordinary
C++ program (VolumeRenderingProgram, vtkSmartVolumeMapper) are run as they are under an Xvfb
of the test's own, once with the plugin's folder in VTK_AUTOLOAD_PATH and once without. With it
their frames must come from the hybrid mapper (the mapper's frame log, HYBRIDVR_FRAME_LOG, says
which mapper drew each frame), the image must match its baseline and VTK's own image within a
stated RMSE. What the hybrid mapper cannot render (here: 2-component scalars) must come out
exactly as VTK's mapper draws it, with one warning. And the factory installs explicitly from
Python, before or after VTK's OpenGL factory is registered.
"""
import os
import pathlib
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "Testing"))

from plugin_testing import frame_log, run, xvfb  # noqa: E402

import hybridvr  # noqa: E402
from hybridvr.testing import compare_to_baseline, file_metrics  # noqa: E402

PLUGIN_DIR = os.environ.get("HYBRIDVR_VTK_PLUGIN_DIR", "")
PROGRAM = os.environ.get("HYBRIDVR_VTK_PLUGIN_PROGRAM", "")
SCRIPT = HERE / "volume_rendering.py"
BASELINES = HERE.parent / "Data" / "Baseline"
TEMP = pathlib.Path(os.environ.get("HYBRIDVR_TEMP_DIR", "/tmp")) / "VTKPlugin"
VOLUME = pathlib.Path(os.environ.get("HYBRIDVR_DATA_DIR", "data")) / "brainsmall.vti"
WARNING = "hybrid ray casting cannot render this volume"


@pytest.fixture(scope="module")
def display():
    if not VOLUME.exists():
        pytest.skip(f"{VOLUME} is missing (run Utilities/prepare_data.py)")
    try:
        with xvfb() as env:
            yield env
    except FileNotFoundError as err:
        pytest.skip(str(err))


def render(command, env, name, plugin):
    """Runs command + [out.png]; returns (png path, frame-log entries, completed process)."""
    TEMP.mkdir(parents=True, exist_ok=True)
    out = TEMP / f"{name}.png"
    log = TEMP / f"{name}.jsonl"
    for stale in (out, log):
        if stale.exists():
            stale.unlink()
    env = dict(env)
    env.pop("VTK_AUTOLOAD_PATH", None)
    env["HYBRIDVR_FRAME_LOG"] = str(log)  # only the plugin's mapper writes it
    if plugin:
        env["VTK_AUTOLOAD_PATH"] = PLUGIN_DIR
    done = run(list(command) + [out], env)
    assert done.returncode == 0, f"{command} failed:\n{done.stdout}\n{done.stderr}"
    assert out.exists()
    return out, frame_log(log), done


def read_png(path):
    reader = hybridvr.vtkOIIOImageReader()
    reader.SetFileName(str(path))
    reader.Update()
    assert not reader.GetErrorMessage(), reader.GetErrorMessage()
    return reader.GetOutput()


def check_switched(command, env, name, frames):
    vtk_png, vtk_log, _ = render(command, env, name + "_vtk", plugin=False)
    assert vtk_log == [], "without the plugin no frame may come from the hybrid mapper"
    png, log, done = render(command, env, name, plugin=True)
    assert WARNING not in done.stderr, done.stderr
    assert len(log) >= frames, log  # vtkWindowToImageFilter may render once more
    for entry in log:
        assert entry["mapper"] == "hybrid", entry
        assert entry["rays"] > 0 and entry["gpu_samples"] > 0, entry
    print(compare_to_baseline(read_png(png), name, 0.01, baseline_dir=BASELINES))
    against_vtk = file_metrics(png, vtk_png)
    print("against VTK's own mapper:", against_vtk["summary"])
    assert against_vtk["rmse"] < 0.02
    # The two mappers do sample differently: a zero difference would mean VTK's drew both.
    assert against_vtk["rmse"] > 0.0


def test_python_script_switches(display):
    check_switched([sys.executable, SCRIPT, VOLUME], display, "VTKPlugin_python_brainsmall", 2)


def test_cxx_program_switches(display):
    if not PROGRAM:
        pytest.skip("HYBRIDVR_VTK_PLUGIN_PROGRAM is not set")
    check_switched([PROGRAM, VOLUME], display, "VTKPlugin_cxx_brainsmall", 1)


def test_fallback_is_vtk_image_with_one_warning(display):
    command = [sys.executable, SCRIPT, VOLUME, "--two-components", "--frames", "3"]
    vtk_png, _, _ = render(command, display, "VTKPlugin_fallback_vtk", plugin=False)
    png, log, done = render(command, display, "VTKPlugin_fallback", plugin=True)
    warnings = [line for line in done.stderr.splitlines() if WARNING in line]
    print("\n".join(warnings))
    assert len(warnings) == 1, done.stderr
    assert "(2-component scalars)" in warnings[0]
    assert len(log) >= 3, log
    assert {entry.get("fallback") for entry in log} == {"2-component scalars"}, log
    metrics = file_metrics(png, vtk_png)
    print("against VTK's own mapper:", metrics["summary"])
    assert metrics["max_abs_error"] == 0.0
    assert not hybridvr.testing.is_blank(read_png(png))


EXPLICIT = """
{before}
from vtkmodules.vtkRenderingVolume import vtkGPUVolumeRayCastMapper
{after}
print(vtkGPUVolumeRayCastMapper().GetClassName())
"""
INSTALL = "import hybridvr; hybridvr.vtkHybridVolumeObjectFactory.Install()"
VTK_FACTORY = "import vtkmodules.vtkRenderingVolumeOpenGL2"


@pytest.mark.parametrize("before, after", [
    (INSTALL, VTK_FACTORY),  # the plugin first, VTK's factory after it
    (VTK_FACTORY, INSTALL),  # VTK's factory first: the plugin must take precedence
], ids=["install-first", "install-after-vtk"])
def test_explicit_install_from_python(before, after):
    env = dict(os.environ)
    env.pop("VTK_AUTOLOAD_PATH", None)
    done = run([sys.executable, "-c", EXPLICIT.format(before=before, after=after)], env)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "vtkHybridGPUVolumeRayCastMapper", done.stdout + done.stderr
