"""Image regression helpers for hybridvr's Python tests.

Thin wrappers over wrapped C++ classes: every metric is computed by vtkOIIOImageCompare
(HybridVR::IOOIIO) and every baseline rule is vtkHybridImageRegression's (HybridVR::TestingRendering,
the test-only module), so C++ and Python tests judge images the same way. Importing the hybridvr
package does not load the test-only module; importing hybridvr.testing does.

    from hybridvr.testing import compare_to_baseline
    compare_to_baseline(image, "TestHybridMip", rmse_tolerance=0.01)  # AssertionError on failure

Rules (see vtkHybridImageRegression): the image is written to
$HYBRIDVR_TEMP_DIR/<name>.png and compared, as 8-bit PNG, with
$HYBRIDVR_BASELINE_DIR/<name>.png; a blank image (all pixels of one colour) fails unless
blank_expected; a missing baseline fails unless HYBRIDVR_UPDATE_BASELINES=1 (then it is
written and the check passes, saying so).
"""

from . import hybridvrIOOIIO as _io
from . import hybridvrTestingRendering as _testing

__all__ = [
    "ImageMismatch",
    "compare_to_baseline",
    "check_baseline",
    "image_metrics",
    "file_metrics",
    "is_blank",
    "image_from_array",
]


class ImageMismatch(AssertionError):
    """Raised by compare_to_baseline(); the message is the regression report."""

    def __init__(self, report, regression=None):
        super().__init__(report)
        self.report = report
        self.regression = regression


def check_baseline(image, baseline_name, rmse_tolerance, blank_expected=False,
                   baseline_dir=None, temp_dir=None, update=None):
    """Runs the regression check; returns (passed: bool, report: str, regression object).

    baseline_dir, temp_dir and update override $HYBRIDVR_BASELINE_DIR, $HYBRIDVR_TEMP_DIR and
    $HYBRIDVR_UPDATE_BASELINES for this call.
    """
    regression = _testing.vtkHybridImageRegression()
    if baseline_dir is not None:
        regression.SetBaselineDirectory(str(baseline_dir))
    if temp_dir is not None:
        regression.SetTemporaryDirectory(str(temp_dir))
    if update is not None:
        regression.SetUpdateBaselines(bool(update))
    passed = bool(regression.Run(image, str(baseline_name), float(rmse_tolerance),
                                 bool(blank_expected)))
    return passed, regression.GetReport(), regression


def compare_to_baseline(image, baseline_name, rmse_tolerance, blank_expected=False, **kwargs):
    """Asserts that image matches its baseline; returns the report (raises ImageMismatch)."""
    passed, report, regression = check_baseline(
        image, baseline_name, rmse_tolerance, blank_expected, **kwargs)
    if not passed:
        raise ImageMismatch(report, regression)
    return report


def _metrics(compare):
    channels = compare.GetNumberOfChannels()
    return {
        "rmse": compare.GetRMSE(),
        "max_abs_error": compare.GetMaxAbsError(),
        "psnr": compare.GetPSNR(),
        "channel_rmse": [compare.GetChannelRMSE(c) for c in range(channels)],
        "channel_max_abs_error": [compare.GetChannelMaxAbsError(c) for c in range(channels)],
        "pixels_above_threshold": compare.GetNumberOfPixelsAboveThreshold(),
        "pixels": compare.GetNumberOfPixels(),
        "threshold": compare.GetThreshold(),
        "summary": compare.GetSummary(),
    }


def _quiet_compare():
    compare = _io.vtkOIIOImageCompare()
    # The error becomes a ValueError; do not print it as well.
    compare.AddObserver("ErrorEvent", lambda *args: None)
    return compare


def image_metrics(image, reference, threshold=None):
    """Metrics of two vtkImageData as a dict (ValueError when they cannot be compared)."""
    compare = _quiet_compare()
    if threshold is not None:
        compare.SetThreshold(float(threshold))
    if not compare.CompareImages(image, reference):
        raise ValueError(compare.GetErrorMessage())
    return _metrics(compare)


def file_metrics(image_file, reference_file, threshold=None):
    """Metrics of two image files as a dict (ValueError when they cannot be compared)."""
    compare = _quiet_compare()
    if threshold is not None:
        compare.SetThreshold(float(threshold))
    if not compare.CompareFiles(str(image_file), str(reference_file)):
        raise ValueError(compare.GetErrorMessage())
    return _metrics(compare)


def is_blank(image):
    """True when every pixel of image has the same colour (alpha ignored)."""
    return bool(_io.vtkOIIOImageCompare.IsBlank(image))


def image_from_array(pixels, name="Pixels"):
    """A vtkImageData from an (H, W, C) numpy array whose row 0 is VTK's row 0 (the bottom)."""
    import numpy as np
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData

    h, w, c = pixels.shape
    image = vtkImageData()
    image.SetDimensions(w, h, 1)
    array = numpy_support.numpy_to_vtk(np.ascontiguousarray(pixels).reshape(-1, c), deep=1)
    array.SetName(name)
    image.GetPointData().SetScalars(array)
    return image
