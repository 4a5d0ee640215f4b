"""Python tests of hybridvr.testing's regression check (vtkHybridImageRegression of
HybridVR::TestingRendering through the wrapping); the baselines it writes are checked with
OpenImageIO's own Python module (python3-openimageio)."""
import os

import numpy as np
import pytest

from hybridvr import testing

OpenImageIO = pytest.importorskip("OpenImageIO")


def gradient():
    y, x = np.mgrid[0:32, 0:32]
    return np.stack([x / 31.0, y / 31.0, np.full(x.shape, 0.5), np.ones(x.shape)],
                    axis=-1).astype(np.float32)


def test_regression_rules(tmp_path):
    base, temp = tmp_path / "baselines", tmp_path / "temp"
    base.mkdir()
    temp.mkdir()
    dirs = dict(baseline_dir=base, temp_dir=temp, update=False)
    image = testing.image_from_array(gradient())

    black = testing.image_from_array(np.zeros((32, 32, 4), np.float32))
    assert testing.is_blank(black)
    with pytest.raises(testing.ImageMismatch, match="blank"):
        testing.compare_to_baseline(black, "Black", 0.5, **dirs)

    with pytest.raises(testing.ImageMismatch, match="baseline is missing"):
        testing.compare_to_baseline(image, "Gradient", 0.0, **dirs)
    assert (temp / "Gradient.png").is_file()
    assert not (base / "Gradient.png").exists()

    passed, report, regression = testing.check_baseline(
        image, "Gradient", 0.0, baseline_dir=base, temp_dir=temp, update=True)
    assert passed and regression.GetBaselineWritten() and "baseline was written" in report
    assert (base / "Gradient.png").is_file()

    report = testing.compare_to_baseline(image, "Gradient", 0.0, **dirs)
    assert "PASS" in report
    assert (temp / "Gradient.diff.png").is_file()

    changed = gradient()
    changed[:8, :8, 0] = 1.0
    with pytest.raises(testing.ImageMismatch) as failure:
        testing.compare_to_baseline(testing.image_from_array(changed), "Gradient", 0.01, **dirs)
    assert "RMSE=" in failure.value.report and "PSNR=" in failure.value.report
    assert failure.value.regression.GetComparison().GetRMSE() > 0.01

    # The baseline written by the C++ class is a plain 8-bit PNG, top row first.
    config = OpenImageIO.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)
    png = OpenImageIO.ImageInput.open(str(base / "Gradient.png"), config)
    assert png, OpenImageIO.geterror()
    assert png.spec().format == OpenImageIO.UINT8
    pixels = np.asarray(png.read_image(OpenImageIO.FLOAT))
    png.close()
    expected = np.floor(np.clip(gradient()[::-1], 0.0, 1.0) * 255.0 + 0.5) / 255.0
    np.testing.assert_allclose(pixels, expected, atol=1e-6)


def test_project_baseline():
    """The committed Testing/Data/Baseline/TestHybridImageRegression.png, via ctest's environment."""
    if not os.environ.get("HYBRIDVR_BASELINE_DIR"):
        pytest.skip("HYBRIDVR_BASELINE_DIR not set (run through ctest)")
    image = testing.image_from_array(gradient())
    print(testing.compare_to_baseline(image, "TestHybridImageRegression", 0.0))
