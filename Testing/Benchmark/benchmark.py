#!/usr/bin/python3
"""hybridvr benchmark: frame time and error with the camera moving, over the benchmark scenes.

For every scene and image size it runs, side by side and round by round,
  - build/bin/hybridvr-benchmark (one process, one window): the hybrid mapper over a sweep of
    sample distances and knobs, and Debian VTK 9.1's vtkGPUVolumeRayCastMapper and
    vtkFixedPointVolumeRayCastMapper; it also renders (or finds in the cache) the reference
    integrator's image of every probe pose and exports the scene for the peer;
  - peer_vtk.py in the virtual environment of PyPI's vtk 9.7.2 (a process of its own):
    vtk 9.7.2's two mappers on exactly the same frames. No venv: those peers are skipped, and the
    log and summary.md say so.
Round r of every configuration of both processes runs before round r+1 of any (the processes
alternate which goes first). The camera path, probes, error and robust comparisons are those of
hybridvrBenchmarkPath.h and bench_report.py (its docstring defines the error and the choice of the
fastest hybrid configuration at equal or lower error).

Writes to --out (default <build>/benchmark/, quick: <build>/benchmark-quick/):
  rows/<scene>-<size>.jsonl, .peer.jsonl   the processes' rows (scored), .config.json, .peer.json
  results.json, results.csv, results.md    every configuration, rounds combined
  summary.md                               headline table (for the README), goals, per-scene tables
  plot.png (first size), plot-<size>.png   Pareto fronts of the five mappers, one panel per scene
and, for a full run, copies summary.md, results.md, results.csv, results.json and the plots to
Testing/Benchmark/results (a --quick run only with --copy-to-readme-dir). References and the
peer's volumes are cached in --cache (default <build>/benchmark-cache) across runs (quick and full
runs share the references of their common scenes and poses).

  benchmark.py --build BUILD [--quick] [--scenes a,b] [--scene FILE ...] [--sizes 256,512]
               [--configs CONFIGS.json]
               [--out DIR] [--cache DIR] [--frames K] [--warmup W] [--rounds R] [--probes P]
               [--path auto|orbit|fly|static] [--peer-python PY | --no-peer] [--keep-probes]
               [--images] [--copy-to-readme-dir DIR | --no-copy] [--report-only ROWS.jsonl ...]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

import bench_report

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENES_DIR = os.path.join(HERE, "scenes")
PEER_SCRIPT = os.path.join(HERE, "peer_vtk.py")
DEFAULT_SCENES = ["brainsmall_opaque", "brainsmall_semi", "ch2_semi", "ch2_inside",
                  "mni152_opaque", "frog_opaque", "frog_semi", "analytic_sphere"]
QUICK_SCENES = ["frog_semi", "ch2_inside"]
PEER_VTK = "9.7.2"


def log(msg):
    print("benchmark: " + msg, file=sys.stderr, flush=True)


# ----------------------------------------------------------------------------- configurations
def peer_sample_distances(quick, size):
    """VTK's mappers: 0.5, 1, 2, 4 voxels and 8 for the front (from 512x512 up without 0.5,
    their slowest setting, which is never the worst case for the hybrid mapper: see the
    summary's tables at 256x256)."""
    if quick:
        return [1.0, 2.0, 4.0]
    return [0.5, 1.0, 2.0, 4.0, 8.0] if size < 512 else [1.0, 2.0, 4.0, 8.0]


def peer_image_sample_distances(quick, size):
    """VTK's mappers with fewer rays than pixels (their ImageSampleDistance), at their coarse
    sample distances, where the hybrid mapper's image sample distance variants compete: 2 at
    256x256, 2 and 4 from 512x512 up."""
    if quick:
        return []
    isds = [2.0] if size < 512 else [2.0, 4.0]
    return [(isd, sdf) for isd in isds for sdf in (4.0, 8.0)]


def peer_rows(mapper, quick, size):
    rows = [{"mapper": mapper, "sdf": s} for s in peer_sample_distances(quick, size)]
    return rows + [{"mapper": mapper, "isd": i, "sdf": s}
                   for i, s in peer_image_sample_distances(quick, size)]


def hybrid_configs(quick, size):
    """The hybrid mapper: the default configuration over a sweep of sample distances, then knob
    variants (keys of hybridvrBenchmarkConfig.cxx's table) each at the distances given."""
    if quick:
        sweep, variants = [1.0, 2.0, 4.0, 8.0], [({"hp": False}, [2.0])]
    elif size >= 512:
        sweep = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0]
        fixed = {"adaptive": False, "n": 1048576, "tile": 4096, "hp": False}
        variants = [(fixed, [1.0, 2.0, 4.0, 8.0]), ({"pi": True}, [2.0, 4.0]),
                    ({"adaptive": False, "n": 32}, [2.0]),
                    ({"rf": "automatic"}, [3.0, 4.0, 6.0, 8.0, 12.0, 16.0]),
                    ({"isd": 2.0}, [2.0, 4.0, 8.0]),
                    ({"isd": 4.0}, [2.0, 4.0, 6.0, 8.0, 12.0]),
                    ({"isd": 6.0}, [3.0, 4.0, 6.0, 8.0, 12.0]),
                    ({"isd": 8.0}, [4.0, 6.0, 8.0, 12.0]),
                    ({"isd": 4.0, "cpu": "always"}, [4.0, 6.0, 8.0]),
                    ({"isd": 6.0, "cpu": "always"}, [4.0, 6.0, 8.0]),
                    ({"isd": 8.0, "cpu": "always"}, [4.0, 6.0, 8.0])]
    else:
        # Below the peers' finest (0.5) too, and between their coarse ones: a user can set any
        # sample distance, and the fastest hybrid setting at a peer's error lies in between.
        # 0.375: on the analytic sphere both mappers' errors at 0.5 sit on the 8-bit rounding
        # floor, the hybrid's one probe 2e-4 of itself above a peer's, and the next finer
        # setting must not cost 4x the samples (0.25).
        sweep = [0.25, 0.375, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0, 16.0]
        # One pass, one tile, no prediction, fixed (what the governor ends with on a software
        # rasterizer, without its explorations); pre-integration; the paper's split at N; the
        # reconstruction filter at the coarse distances, where it applies (from 3 voxels); a
        # ray every 2 pixels (ImageSampleDistance; from 512x512 also every 4), as the peers have
        # it too at their coarse distances (peer_image_sample_distances), and every 3 or 4
        # (512x512: 6 or 8), coarser than the peers' grids, where the hybrid mapper's error is
        # still at or below theirs; those also with the CPU compositing the rays (CPUCompositing
        # always; by default the governor decides).
        fixed = {"adaptive": False, "n": 1048576, "tile": 4096, "hp": False}
        variants = [(fixed, [1.0, 2.0, 4.0, 6.0, 8.0]), ({"pi": True}, [1.0, 2.0, 4.0, 8.0]),
                    ({"adaptive": False, "n": 32}, [1.0, 4.0]), ({"sync": True}, [2.0]),
                    ({"tile": 256}, [2.0]),
                    ({"rf": "automatic"}, [3.0, 4.0, 6.0, 8.0, 10.0, 12.0, 16.0]),
                    ({"isd": 2.0}, [1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0]),
                    ({"isd": 3.0}, [2.0, 3.0, 4.0, 6.0, 8.0]),
                    ({"isd": 4.0}, [2.0, 3.0, 4.0, 6.0, 8.0, 12.0]),
                    ({"isd": 2.0, "cpu": "always"}, [4.0, 8.0]),
                    ({"isd": 3.0, "cpu": "always"}, [3.0, 4.0, 6.0, 8.0]),
                    ({"isd": 4.0, "cpu": "always"}, [2.0, 3.0, 4.0, 6.0, 8.0])]
    rows = [{"mapper": "hybrid", "sdf": s} for s in sweep]
    for knobs, distances in variants:
        for sdf in distances:
            c = {"mapper": "hybrid"}
            c.update(knobs)
            c["sdf"] = sdf
            rows.append(c)
    return rows


def cxx_configs(quick, size, override=None):
    """hybridvr-benchmark's list: the hybrid mapper, then Debian VTK's two mappers."""
    if override is not None:
        return override["cxx"]
    rows = hybrid_configs(quick, size)
    for mapper in ("vtk-gpu", "vtk-cpu"):
        rows += peer_rows(mapper, quick, size)
    return rows


def schedule_for(size, args):
    """Frames of one round: 2 warm-up (moving) and 6 timed at 256x256, 4 timed from 512x512 up
    (the same for every configuration of a scene and size, so that all see the same poses);
    3 rounds (quick: 2). --warmup, --frames and --rounds set them for every size."""
    return {"warmup": 2 if args.warmup is None else args.warmup,
            "frames": args.frames or (6 if size < 512 else 4),
            "rounds": args.rounds or (2 if args.quick else 3)}


def peer_configs(quick, size, override=None):
    if override is not None:
        return override["peer"]
    return [c for m in ("vtk-gpu", "vtk-cpu") for c in peer_rows(m, quick, size)]


# ----------------------------------------------------------------------------- the peer's venv
def default_peer_python(build):
    return os.path.join(build, "bench-venv", "bin", "python")


def check_peer(python):
    """'' when `python` runs PyPI's vtk PEER_VTK, else why not."""
    if not python or not os.path.exists(python):
        return ("no virtual environment at %s (bash Utilities/run.sh bench, or "
                "bash Utilities/setup_bench.sh BUILD, makes it)" % python)
    try:
        p = subprocess.run([python, "-c", "import vtkmodules.vtkCommonCore as c; "
                            "print(c.vtkVersion.GetVTKVersion())"],
                           capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as e:
        return "%s does not run: %s" % (python, e)
    version = p.stdout.strip()
    if p.returncode != 0 or version != PEER_VTK:
        return "%s has vtk %r, not %s: %s" % (python, version, PEER_VTK, p.stderr.strip()[-200:])
    return ""


# ----------------------------------------------------------------------------- processes
class Died(RuntimeError):
    pass


class Stepped:
    """A benchmark process driven round by round over its stdin/stdout (--interleave)."""

    def __init__(self, name, cmd, env=None):
        self.name = name
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                                     bufsize=1, env=env)
        self.alive = True

    def wait_for(self, word):
        while True:
            line = self.proc.stdout.readline()
            if not line:
                self.alive = False
                raise Died("%s ended (exit %s) before saying %r" % (self.name, self.proc.wait(), word))
            if line.split() and line.split()[0] == word:
                return

    def round(self):
        try:
            self.proc.stdin.write("round\n")
            self.proc.stdin.flush()
        except BrokenPipeError:
            self.alive = False
            raise Died("%s ended (exit %s)" % (self.name, self.proc.wait()))
        self.wait_for("done")

    def finish(self):
        try:
            self.proc.stdin.close()
        except BrokenPipeError:
            pass
        return self.proc.wait()


def read_rows(path):
    """The rows of a finished process, or of one that died (its .part file)."""
    for p in (path, path + ".part"):
        if os.path.exists(p):
            with open(p) as f:
                return [json.loads(line) for line in f if line.strip()]
    return []


def write_rows(path, rows):
    with open(path + ".tmp", "w") as f:
        for r in rows:
            f.write(json.dumps(r) + "\n")
    os.replace(path + ".tmp", path)


def run_scene(exe, scene_file, size, args, notes):
    """One scene at one size: both processes, interleaved; returns their rows, scored."""
    name = os.path.splitext(os.path.basename(scene_file))[0]
    tag = "%s-%dx%d" % (name, size, size)
    rows_dir = os.path.join(args.out, "rows")
    probe_dir = os.path.join(args.out, "probes", tag)
    os.makedirs(rows_dir, exist_ok=True)
    os.makedirs(probe_dir, exist_ok=True)
    base = os.path.join(rows_dir, tag)
    schedule = dict(schedule_for(size, args), probes=args.probes)
    cfg = dict(comment="benchmark.py %s run" % args.mode,
               configs=cxx_configs(args.quick, size, args.configs), **schedule)
    peer_list = peer_configs(args.quick, size, args.configs) if args.peer_python is not None else []
    with open(base + ".config.json", "w") as f:
        json.dump(cfg, f, indent=1)
    cmd = [exe, scene_file, "--config", base + ".config.json", "--output", base + ".jsonl",
           "--cache", args.cache, "--probe-dir", probe_dir, "--width", str(size),
           "--height", str(size), "--export", base + ".peer.json", "--path", args.path,
           "--interleave"]
    if args.images:
        cmd += ["--images", os.path.join(args.out, "images", tag)]
    t0 = time.time()
    log("%s: %d configurations here%s; references and export first" % (
        tag, len(cfg["configs"]), "" if not peer_list else
        ", %d in the vtk %s peer" % (len(peer_list), PEER_VTK)))
    procs = [Stepped("hybridvr-benchmark", cmd)]
    try:
        procs[0].wait_for("ready")
    except Died as e:
        code = procs[0].finish()
        if code in (2, 3, 4):
            raise RuntimeError("hybridvr-benchmark failed on %s (exit %d)" % (tag, code))
        notes.append("%s: %s" % (tag, e))
        return read_rows(base + ".jsonl")
    if peer_list:
        pcfg = {"comment": "benchmark.py %s run" % args.mode, "configs": peer_list}
        with open(base + ".peer-config.json", "w") as f:
            json.dump(pcfg, f, indent=1)
        env = dict(os.environ, VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow")
        env.pop("PYTHONPATH", None)  # Debian's vtk and the project's modules stay out
        peer = Stepped("peer_vtk.py (vtk %s)" % PEER_VTK,
                       [args.peer_python, PEER_SCRIPT, base + ".peer.json", "--config",
                        base + ".peer-config.json", "--output", base + ".peer.jsonl",
                        "--probe-dir", probe_dir, "--interleave"], env=env)
        try:
            peer.wait_for("ready")
            procs.append(peer)
        except Died as e:
            peer.finish()
            notes.append("%s: the vtk %s peer did not start: %s" % (tag, PEER_VTK, e))
            log(notes[-1])
    log("%s: set up in %.0f s" % (tag, time.time() - t0))
    for r in range(schedule["rounds"]):
        for p in (procs if r % 2 == 0 else procs[::-1]):  # alternate who goes first
            if p.alive:
                try:
                    p.round()
                except Died as e:
                    notes.append("%s round %d: %s" % (tag, r + 1, e))
                    log(notes[-1])
    for p in procs:
        code = p.finish()
        if code not in (0, 1):
            notes.append("%s: %s exited with %s" % (tag, p.name, code))
    rows = []
    for path in [base + ".jsonl"] + ([base + ".peer.jsonl"] if len(procs) > 1 else []):
        part = bench_report.score_rows(read_rows(path))
        write_rows(path, part)
        rows += part
    if not args.keep_probes:
        shutil.rmtree(probe_dir, ignore_errors=True)
    log("%s: done in %.0f s" % (tag, time.time() - t0))
    return rows


# ----------------------------------------------------------------------------- synthetic data
def make_sphere(path):
    """64^3 float: 1 inside a ball of radius 24 voxels, 0 outside, a 2-voxel linear edge."""
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
    n = 64
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float64)
    c = (n - 1) / 2.0
    r = np.sqrt((x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2)
    v = np.clip((24.0 - r) / 2.0 + 0.5, 0.0, 1.0).astype(np.float32)
    img = vtkImageData()
    img.SetDimensions(n, n, n)
    arr = numpy_to_vtk(v.ravel(), deep=True)
    arr.SetName("density")
    img.GetPointData().SetScalars(arr)
    w = vtkXMLImageDataWriter()
    w.SetFileName(path + ".part.vti")
    w.SetInputData(img)
    w.SetCompressorTypeToZLib()
    if not w.Write():
        raise RuntimeError("cannot write " + path)
    os.replace(path + ".part.vti", path)


def synthetic_scene(scene_file, args):
    """The analytic sphere is made, not shipped: written into the build tree (never into the
    shared data/ folder), and the scene copied beside the rows with its volume path pointing there."""
    volume = os.path.join(args.build, "benchmark-data", "bench_sphere.vti")
    if not os.path.exists(volume):
        os.makedirs(os.path.dirname(volume), exist_ok=True)
        make_sphere(volume)
    with open(scene_file) as f:
        scene = json.load(f)
    scene["volume"]["file"] = volume
    copy = os.path.join(args.out, "scenes", os.path.basename(scene_file))
    os.makedirs(os.path.dirname(copy), exist_ok=True)
    with open(copy, "w") as f:
        json.dump(scene, f, indent=1)
    return copy, volume


def volume_of(scene_file):
    with open(scene_file) as f:
        s = json.load(f)
    return os.path.normpath(os.path.join(os.path.dirname(scene_file), s["volume"]["file"]))


def scene_files(args):
    if args.scenes is not None:
        names = [n for n in args.scenes.split(",") if n]
    else:  # the default scenes, unless only extra scene files are asked for
        names = [] if args.scene else list(QUICK_SCENES if args.quick else DEFAULT_SCENES)
    files = [os.path.join(SCENES_DIR, n + ".json") for n in names] + [os.path.abspath(s) for s in args.scene]
    out = []
    for scene_file in files:
        if not os.path.exists(scene_file):
            raise SystemExit("benchmark: no scene " + scene_file)
        volume = volume_of(scene_file)
        if not os.path.exists(volume) and os.path.basename(volume) == "bench_sphere.vti":
            scene_file, volume = synthetic_scene(scene_file, args)
        if not os.path.exists(volume):
            log("skipping %s: %s is missing (run Utilities/prepare_data.py)" % (scene_file, volume))
            continue
        out.append(scene_file)
    return out


# ----------------------------------------------------------------------------- main
def parse_args(argv):
    p = argparse.ArgumentParser(description="hybridvr benchmark: frame time and error, camera moving")
    p.add_argument("--build", default=os.path.join(ROOT, "build"), help="build directory")
    p.add_argument("--out", help="results directory (default <build>/benchmark, quick: "
                   "<build>/benchmark-quick)")
    p.add_argument("--cache", help="reference and peer-volume cache (default <build>/benchmark-cache)")
    p.add_argument("--quick", action="store_true",
                   help="a few minutes: %s at 256x256, fewer configurations, 2 rounds" % ", ".join(QUICK_SCENES))
    p.add_argument("--scenes", help="comma-separated scene names of Testing/Benchmark/scenes")
    p.add_argument("--scene", action="append", default=[],
                   help="a scene file (repeatable; without --scenes, only these)")
    p.add_argument("--configs", help='JSON {"cxx": [...], "peer": [...]}: the configurations of '
                   "hybridvr-benchmark and of the peer instead of the built-in lists")
    p.add_argument("--sizes", help="comma-separated image edges (default 256,512; quick 256)")
    p.add_argument("--frames", type=int,
                   help="timed frames per configuration and round (default 6; 4 from 512x512 up)")
    p.add_argument("--warmup", type=int, help="warm-up frames (moving) per round (default 2)")
    p.add_argument("--rounds", type=int, help="rounds (default 3, quick 2)")
    p.add_argument("--probes", type=int, default=3, help="probe poses for the error")
    p.add_argument("--path", default="auto", help="auto (fly when the camera is inside), orbit, fly, static")
    p.add_argument("--peer-python", help="python of the vtk %s venv (default <build>/bench-venv)" % PEER_VTK)
    p.add_argument("--no-peer", action="store_true", help="leave the vtk %s peers out" % PEER_VTK)
    p.add_argument("--keep-probes", action="store_true", help="keep the raw probe images")
    p.add_argument("--images", action="store_true", help="also save PNGs of probes and references")
    p.add_argument("--copy-to-readme-dir", help="copy the reports there")
    p.add_argument("--no-copy", action="store_true", help="copy nothing into the source tree")
    p.add_argument("--report-only", nargs="+", metavar="ROWS.jsonl",
                   help="make the reports from existing rows, run nothing")
    args = p.parse_args(argv)
    if args.configs:
        with open(args.configs) as f:
            args.configs = json.load(f)
        if set(args.configs) - {"cxx", "peer", "comment"} or "cxx" not in args.configs:
            p.error('--configs: expected {"cxx": [...], "peer": [...]}')
        args.configs.setdefault("peer", [])
    args.mode = "quick" if args.quick else "full"
    args.build = os.path.abspath(args.build)
    sizes = args.sizes or ("256" if args.quick else "256,512")
    args.sizes = [int(s) for s in sizes.split(",") if s]
    args.out = os.path.abspath(args.out or os.path.join(
        args.build, "benchmark-quick" if args.quick else "benchmark"))
    args.cache = os.path.abspath(args.cache or os.path.join(args.build, "benchmark-cache"))
    return args


def run_notes(row_files):
    """The mode ("full", "quick") and notes of the run that left these rows (run-notes.json
    beside them), for --report-only."""
    modes, notes = set(), []
    for d in sorted({os.path.dirname(os.path.abspath(f)) for f in row_files}):
        try:
            with open(os.path.join(d, "run-notes.json")) as f:
                doc = json.load(f)
            modes.add(doc["mode"])
            notes += [n for n in doc["notes"] if n not in notes]
        except (OSError, ValueError, KeyError):
            modes.add("rows")
    return "+".join(sorted(modes)), notes


def publish(args, meta, lines, files):
    print("\n".join(bench_report.meta_lines(meta)))
    print("\n".join(lines))
    print("results: " + args.out)
    copy_dir = None if args.no_copy else args.copy_to_readme_dir or (
        None if (args.quick or args.report_only) else os.path.join(HERE, "results"))
    if copy_dir:  # the rows themselves stay in the build tree
        os.makedirs(copy_dir, exist_ok=True)
        for name in files:
            shutil.copyfile(os.path.join(args.out, name), os.path.join(copy_dir, name))
        print("copied %s to %s" % (", ".join(files), copy_dir))


def main(argv):
    args = parse_args(argv)
    notes = []
    if args.report_only:
        rows = [r for f in args.report_only for r in read_rows(f)]
        if not rows:
            log("no rows in " + ", ".join(args.report_only))
            return 1
        mode, notes = run_notes(args.report_only)
        meta, lines, files = bench_report.report(rows, args.out, mode, notes, DEFAULT_SCENES)
        publish(args, meta, lines, files)
        return 0
    exe = os.path.join(args.build, "bin", "hybridvr-benchmark")
    if not os.path.exists(exe):
        log("no %s: build the project first (cmake --build %s)" % (exe, args.build))
        return 2
    if args.no_peer:
        args.peer_python = None
        notes.append("vtk %s peers left out (--no-peer)" % PEER_VTK)
    else:
        args.peer_python = args.peer_python or default_peer_python(args.build)
        why = check_peer(args.peer_python)
        if why:
            notes.append("vtk %s peers SKIPPED: %s" % (PEER_VTK, why))
            log(notes[-1])
            args.peer_python = None
    rows = []
    t0 = time.time()
    for size in args.sizes:
        for scene_file in scene_files(args):
            rows += run_scene(exe, scene_file, size, args, notes)
    log("all scenes in %.0f s" % (time.time() - t0))
    notes.append("wall time of the run: %.0f s" % (time.time() - t0))
    os.makedirs(os.path.join(args.out, "rows"), exist_ok=True)
    with open(os.path.join(args.out, "rows", "run-notes.json"), "w") as f:
        json.dump({"mode": args.mode, "notes": notes}, f, indent=1)
    if not rows:
        log("no results")
        return 1
    meta, lines, files = bench_report.report(rows, args.out, args.mode, notes, DEFAULT_SCENES)
    publish(args, meta, lines, files)
    return 0 if all(r.get("status") == "ok" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
