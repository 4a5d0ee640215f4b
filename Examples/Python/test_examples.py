"""Runs the Python example as a user would and checks the picture it writes is not blank."""
import os
import subprocess
import sys

import OpenImageIO as oiio
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))


def coverage(path):
    spec = oiio.ImageSpec()
    spec.attribute("oiio:UnassociatedAlpha", 1)
    inp = oiio.ImageInput.open(path, spec)
    pixels = inp.read_image("float")
    inp.close()
    alpha = pixels[..., 3]
    return float((alpha > 0.02).mean())


def run(args, out):
    result = subprocess.run([sys.executable, os.path.join(HERE, "hybrid_volume_rendering.py")] + args + [out],
                            capture_output=True, text=True, timeout=120)
    if result.returncode != 0 and "egl" in result.stderr.lower() and "glx" in result.stderr.lower():
        pytest.skip("no headless OpenGL window: " + result.stderr.strip())
    assert result.returncode == 0, result.stderr
    assert "wrote" in result.stdout
    return result


def test_wavelet(tmp_path):
    out = str(tmp_path / "wavelet.png")
    run([""], out)
    assert coverage(out) > 0.1


def test_real_volume(tmp_path):
    volume = os.path.join(os.environ.get("HYBRIDVR_DATA_DIR", ""), "brainsmall.vti")
    if not os.path.exists(volume):
        pytest.skip(volume + " is missing (Utilities/prepare_data.py)")
    out = str(tmp_path / "brainsmall.png")
    run([volume], out)
    assert coverage(out) > 0.05
