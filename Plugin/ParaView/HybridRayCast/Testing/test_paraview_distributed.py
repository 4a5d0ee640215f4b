"""The HybridRayCast plugin under `mpiexec -n 2 pvbatch`: ParaView's own data distribution and
image compositing.

The same script as the serial test runs with one rank and with two, and with two ranks whose
pieces carry a layer of ghost cells. Each rank's hybrid mapper must render its own piece (the
frame logs, one file per process, name the extent each one rendered: two different pieces that
share one plane of points and together make the whole volume, also with ghost cells, which the
representation crops away), and the composited image must equal the one-rank image within a
stated RMSE, unshaded and shaded (gradients at a piece's boundary); ParaView's own Volume
representation is measured the same way, for comparison.
"""
import pytest

from paraview_testing import MPIEXEC, pvbatch, require
from plugin_testing import xvfb

from hybridvr.testing import file_metrics

# RMSE between one rank and two. Splitting changes where samples fall at the piece boundary,
# and ParaView composites 8-bit images: ParaView's own mapper differs by about 0.003 too.
TOLERANCE = 0.01


@pytest.fixture(scope="module")
def runs():
    require()
    if not MPIEXEC:
        pytest.skip("mpiexec was not found (Debian: openmpi-bin)")
    try:
        with xvfb() as env:
            yield {
                "one": pvbatch("distributed_1", env),
                "two": pvbatch("distributed_2", env, ranks=2),
                "ghosts": pvbatch("distributed_2_ghosts", env, ranks=2, extra=["--ghost-cells"]),
            }
    except FileNotFoundError as err:
        pytest.skip(str(err))


def piece_extents(logs):
    """The extent each process's hybrid mapper rendered (all its frames must agree)."""
    extents = []
    for name, frames in logs.items():
        assert frames, name
        assert all(frame["mapper"] == "hybrid" and frame["rays"] > 0 for frame in frames), frames
        seen = {tuple(frame["input_extent"]) for frame in frames}
        assert len(seen) == 1, (name, seen)
        extents.append(seen.pop())
    return sorted(extents)


def check_pieces(logs, whole):
    extents = piece_extents(logs)
    print("pieces:", extents)
    assert len(extents) == 2
    a, b = extents
    assert a != tuple(whole) and b != tuple(whole)
    split = [axis for axis in range(3) if a[2 * axis:2 * axis + 2] != b[2 * axis:2 * axis + 2]]
    assert len(split) == 1, extents
    axis = split[0]
    low, high = sorted((a, b), key=lambda e: e[2 * axis])
    assert low[2 * axis + 1] == high[2 * axis], "the pieces must share exactly one plane of points"
    assert low[2 * axis] == whole[2 * axis] and high[2 * axis + 1] == whole[2 * axis + 1]


def compare(runs, name, suffix=""):
    one, two = runs["one"][0], runs[name][0]
    label = f"2 ranks ({name}{', shaded' if suffix else ''})"
    hybrid = file_metrics(two / f"hybrid{suffix}.png", one / f"hybrid{suffix}.png")
    volume = file_metrics(two / f"volume{suffix}.png", one / f"volume{suffix}.png")
    print(f"hybrid, {label} against 1:", hybrid["summary"])
    print(f"ParaView's Volume, {label} against 1:", volume["summary"])
    assert hybrid["rmse"] < TOLERANCE
    against_volume = file_metrics(two / f"hybrid{suffix}.png", two / f"volume{suffix}.png")
    print(f"hybrid against ParaView's Volume, {label}:", against_volume["summary"])
    assert against_volume["rmse"] < 0.02


def test_each_rank_renders_its_piece(runs):
    _, result, logs = runs["two"]
    assert result["ranks"] == 2
    check_pieces(logs, result["extent"])


def test_two_ranks_equal_one(runs):
    compare(runs, "two")


def test_two_ranks_equal_one_shaded(runs):
    assert runs["two"][1]["statistics_shaded"]["mapper"] == "hybrid"
    assert "shading" in runs["two"][1]["statistics_shaded"]["shader_features"]
    compare(runs, "two", "_shaded")


def test_ghost_cells_are_not_rendered_twice(runs):
    _, result, logs = runs["ghosts"]
    assert result["ranks"] == 2
    assert "vtkGhostType" in result["cell_arrays"], result["cell_arrays"]
    check_pieces(logs, result["extent"])
    assert piece_extents(logs) == piece_extents(runs["two"][2])
    compare(runs, "ghosts")
