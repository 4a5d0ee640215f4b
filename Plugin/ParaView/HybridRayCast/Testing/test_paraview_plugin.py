"""The HybridRayCast ParaView plugin under pvbatch (one process).

hybrid_ray_cast.py loads the plugin, opens brainsmall.vti with ParaView's reader, shows it as
"Hybrid Ray Cast" with a transfer function and saves a screenshot, changes the plugin's
settings and saves another, then shows the same data on the same view as ParaView's own
"Volume". The hybrid image must match its baseline, ParaView's image within a stated RMSE, and
the other settings' image; the frame statistics must be readable from Python and show the
settings; every hybrid frame must come from the hybrid mapper.
"""
import pytest

from paraview_testing import BASELINES, pvbatch, require
from plugin_testing import xvfb

import hybridvr
from hybridvr.testing import compare_to_baseline, file_metrics


@pytest.fixture(scope="module")
def serial():
    require()
    try:
        with xvfb() as env:
            yield pvbatch("serial", env)
    except FileNotFoundError as err:
        pytest.skip(str(err))


def read_png(path):
    reader = hybridvr.vtkOIIOImageReader()
    reader.SetFileName(str(path))
    reader.Update()
    return reader.GetOutput()


def test_statistics_reach_python(serial):
    _, result, _ = serial
    stats = result["statistics"]
    print(stats)
    assert result["ranks"] == 1
    assert stats["mapper"] == "hybrid", stats
    assert stats["rays"] > 0 and stats["gpu_samples"] > 0
    assert "slab" in stats["passes"]
    assert stats["settings"] == {"slab_steps": 32, "tile_size": 64, "auto_balance": False,
                                 "hole_prediction": True, "sample_distance": 1,
                                 "image_sample_distance": 1,
                                 "reconstruction_filter": "off",
                                 "reconstruction_filter_weight": 0.25,
                                 "cpu_compositing": "automatic"}
    assert stats["input_extent"] == result["extent"]


def test_settings_reach_the_mapper(serial):
    out, result, _ = serial
    stats = result["statistics_settings"]
    assert stats["mapper"] == "hybrid", stats
    assert stats["settings"]["slab_steps"] == 7
    assert stats["settings"]["tile_size"] == 32
    assert stats["settings"]["hole_prediction"] is False
    assert "hole_prediction" not in stats["passes"]
    metrics = file_metrics(out / "hybrid_settings.png", out / "hybrid.png")
    print("other settings against the defaults:", metrics["summary"])
    assert metrics["rmse"] < 0.003


def test_reconstruction_filter_reaches_the_mapper(serial):
    _, result, _ = serial
    stats = result["statistics_filter"]
    assert stats["mapper"] == "hybrid", stats
    assert stats["settings"]["reconstruction_filter"] == "fixed"
    assert abs(stats["reconstruction_filter_weight"] - 0.2) < 1e-9
    assert "reconstruction_filter" in stats["shader_features"]
    # The default frames before it: no filter.
    assert result["statistics"]["settings"]["reconstruction_filter"] == "off"
    assert result["statistics"]["reconstruction_filter_weight"] == 0


def test_cpu_compositing_reaches_the_mapper(serial):
    _, result, _ = serial
    stats = result["statistics_cpu"]
    assert stats["mapper"] == "hybrid", stats
    assert stats["settings"]["cpu_compositing"] == "always"
    # A ray per pixel (a still render): the slab pass drew all the same.
    assert "slab" in stats["passes"] and "cpu_compositing" not in stats["passes"]


def test_interactive_renders_fit_the_allotted_time(serial):
    _, result, _ = serial
    frames = result["statistics_interactive"]
    for stats in frames:
        print({k: stats.get(k) for k in ("frame_id", "image_sample_distance", "allocated_ms",
                                          "gpu_frame_ms", "measured_frame")})
    assert all(s["mapper"] == "hybrid" for s in frames)
    # ParaView allots an interactive frame less than a second; a still one much more.
    assert all(0 < s["allocated_ms"] < 1000 for s in frames)
    assert result["statistics"]["allocated_ms"] >= 1000
    last = frames[-1]
    if last["image_sample_distance"] == 1:
        # Every interactive frame fitted with a ray per pixel (a fast machine): nothing to thin.
        measured = [s["gpu_frame_ms"] for s in frames[2:] if s["gpu_frame_ms"] > 0]
        assert measured and max(measured) <= last["allocated_ms"], frames
    else:
        assert last["image_sample_distance"] > 1 and last["ray_width"] < 1024
    still = result["statistics_still_after"]
    assert still["image_sample_distance"] == 1 and still["ray_width"] == 1024


def test_only_the_hybrid_mapper_drew_hybrid_frames(serial):
    _, _, logs = serial
    assert len(logs) == 1, logs.keys()
    frames = next(iter(logs.values()))
    assert len(frames) >= 2
    assert all(frame["mapper"] == "hybrid" for frame in frames), frames


def test_image_against_baseline_and_paraview_volume(serial):
    out, _, _ = serial
    print(compare_to_baseline(read_png(out / "hybrid.png"), "ParaViewHybridRayCast_brainsmall",
                              0.01, baseline_dir=BASELINES))
    for suffix in ("", "_shaded"):
        metrics = file_metrics(out / f"hybrid{suffix}.png", out / f"volume{suffix}.png")
        print(f"against ParaView's Volume representation{suffix}:", metrics["summary"])
        assert metrics["rmse"] < 0.02
        assert metrics["rmse"] > 0.0  # a different mapper drew it
