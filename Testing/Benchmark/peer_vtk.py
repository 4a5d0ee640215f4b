"""A peer of hybridvr-benchmark: VTK's own mappers of another VTK (PyPI's vtk wheel) in a process
of their own, rendering exactly the frames that hybridvr-benchmark renders.

  VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow VENV/bin/python peer_vtk.py PEER.json \
      --config CONFIG.json --output ROWS.jsonl --probe-dir DIR [--interleave]

PEER.json is what `hybridvr-benchmark --export PEER.json` wrote (hybridvrBenchmarkScene.h): the
volume as .vti, volume matrix, transfer-function nodes, unit distance, interpolation, shading,
blend mode, background, size, the schedule (warm-up frames, timed frames, rounds), the camera pose
of every frame and the probe frames with their reference images. This script needs nothing of the
project: only the `vtk` it runs with (and no numpy).

CONFIG.json: {"configs": [{"mapper": "vtk-gpu" | "vtk-cpu", "sdf": F | "sd": WORLD,
"isd": PIXELS, "label": TEXT}, ...]}; any other key is an error. Both mappers are set up as
hybridvr-benchmark sets up VTK 9.1's in its own process: automatic sample distances off, sample
distance not locked to the input spacing, image sample distance "isd" (default 1; the
fixed-point mapper's minimum and maximum too),
the fixed-point mapper's interactive sample distance = its sample distance; the window: the
exported size, no multisampling, alpha bit planes, background alpha 0.

Protocol, rows and probe images are those of hybridvr-benchmark: per round and configuration a
new mapper, frames 0 .. warmup+frames-1 at the exported poses, each timed as Render() +
WaitForCompletion(); in the last round the probe frames are read back (float RGBA, outside the
time) and written as raw float32 (row 0 = bottom) to --probe-dir; one JSON row per configuration
and round. With --interleave: "ready" on stdout, then one round per line read from stdin,
answered by "done R" (EOF or "quit" ends). Exit status: 0, 1 when a configuration failed, 2 for a
bad command line or configuration, 3 when no window could be made.
"""
import argparse
import json
import os
import platform
import socket
import sys
import time

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

from vtkmodules.util.misc import calldata_type  # noqa: E402
from vtkmodules.vtkCommonCore import (VTK_STRING, vtkCommand, vtkFloatArray,  # noqa: E402
                                      vtkOutputWindow, vtkVersion)
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkCommonMath import vtkMatrix4x4  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLImageDataReader  # noqa: E402
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer,  # noqa: E402
                                         vtkRenderWindow, vtkVolume, vtkVolumeProperty)
from vtkmodules.vtkRenderingVolume import (vtkFixedPointVolumeRayCastMapper,  # noqa: E402
                                           vtkGPUVolumeRayCastMapper)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401  (the OpenGL window and its factories)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: E402,F401  (the GPU mapper's implementation)

VERSION = vtkVersion.GetVTKVersion()
AVERAGE_BLEND = 3  # vtkVolumeMapper::AVERAGE_INTENSITY_BLEND: the fixed-point mapper has none


class UsageError(Exception):
    pass


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def median(v):
    s = sorted(v)
    n = len(s)
    if not n:
        return None
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def machine():
    cpu = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return "%s, %s, %d hardware threads" % (socket.gethostname(), cpu, os.cpu_count() or 0)


def load_average():
    try:
        return os.getloadavg()[0]
    except OSError:
        return None


# ----------------------------------------------------------------------------- configurations
def parse_configs(path):
    with open(path) as f:
        doc = json.load(f)
    if not isinstance(doc, dict) or not isinstance(doc.get("configs"), list):
        raise UsageError(path + ': expected an object with a "configs" array')
    for key in doc:
        if key not in ("configs", "comment"):
            raise UsageError('%s: unknown key "%s"' % (path, key))
    configs = []
    for c in doc["configs"]:
        if not isinstance(c, dict):
            raise UsageError("a configuration must be a JSON object, got %r" % (c,))
        for key in c:
            if key not in ("mapper", "sd", "sample_distance", "sdf", "sample_distance_factor", "label",
                           "isd", "image_sample_distance"):
                raise UsageError('unknown configuration key "%s"' % key)
        if c.get("mapper") not in ("vtk-gpu", "vtk-cpu"):
            raise UsageError("unknown mapper %r; the peer renders vtk-gpu or vtk-cpu" % c.get("mapper"))
        configs.append(c)
    return configs


def sample_distance(c, scene):
    for key in ("sd", "sample_distance"):
        if key in c:
            return float(c[key])
    for key in ("sdf", "sample_distance_factor"):
        if key in c:
            return float(c[key]) * scene["min_spacing"]
    return scene["scene_sample_distance"]


def image_sample_distance(c):
    """Pixels between rays (the configuration's "isd", 1 to 32; default 1)."""
    isd = float(c.get("isd", c.get("image_sample_distance", 1.0)))
    if not 1.0 <= isd <= 32.0:
        raise UsageError("image_sample_distance must lie in [1, 32], got %r" % isd)
    return isd


def label_of(c, sd, scene):
    if "label" in c:
        return str(c["label"])
    isd = image_sample_distance(c)
    extra = " isd=%g" % isd if isd != 1.0 else ""
    if "sdf" in c or "sample_distance_factor" in c:
        return "%s %s%s sd=%gvox" % (c["mapper"], VERSION, extra, round(sd / scene["min_spacing"], 4))
    return "%s %s%s sd=%g" % (c["mapper"], VERSION, extra, sd)


# ----------------------------------------------------------------------------- the scene
def piecewise(nodes):
    f = vtkPiecewiseFunction()
    for n in nodes:
        f.AddPoint(*n)
    return f


def make_property(scene):
    p = vtkVolumeProperty()
    if scene.get("gray") is not None:
        p.SetColor(0, piecewise(scene["gray"]))
    else:
        color = vtkColorTransferFunction()
        color.SetColorSpace(scene.get("color_space", 1))
        color.SetClamping(1 if scene.get("color_clamping", True) else 0)
        for n in scene["color"]:
            color.AddRGBPoint(*n)
        p.SetColor(0, color)
    opacity = piecewise(scene["opacity"])
    opacity.SetClamping(1 if scene.get("opacity_clamping", True) else 0)
    p.SetScalarOpacity(0, opacity)
    if scene.get("gradient_opacity") is not None:
        p.SetGradientOpacity(0, piecewise(scene["gradient_opacity"]))
    p.SetScalarOpacityUnitDistance(0, scene["unit_distance"])
    if scene["interpolation"] == "nearest":
        p.SetInterpolationTypeToNearest()
    else:
        p.SetInterpolationTypeToLinear()
    p.SetShade(0, 1 if scene["shade"] else 0)
    p.SetAmbient(0, scene["ambient"])
    p.SetDiffuse(0, scene["diffuse"])
    p.SetSpecular(0, scene["specular"])
    p.SetSpecularPower(0, scene["specular_power"])
    return p


def make_mapper(c, sd, scene, volume_data):
    if c["mapper"] == "vtk-gpu":
        m = vtkGPUVolumeRayCastMapper()
        m.SetAutoAdjustSampleDistances(0)
        m.SetLockSampleDistanceToInputSpacing(0)
        m.SetSampleDistance(sd)
        m.SetImageSampleDistance(image_sample_distance(c))
        m.SetUseJittering(1 if scene["jitter"] else 0)
    else:
        m = vtkFixedPointVolumeRayCastMapper()
        m.SetAutoAdjustSampleDistances(0)
        m.SetLockSampleDistanceToInputSpacing(0)
        m.SetSampleDistance(sd)
        m.SetInteractiveSampleDistance(sd)
        isd = image_sample_distance(c)
        m.SetImageSampleDistance(isd)
        m.SetMinimumImageSampleDistance(isd)
        m.SetMaximumImageSampleDistance(isd)
    m.SetInputData(volume_data)
    m.SetBlendMode(scene["blend_mode"])
    return m


class Errors:
    """VTK's error events of the objects watched, kept instead of printed."""

    def __init__(self):
        self.messages = []

    def watch(self, obj):
        @calldata_type(VTK_STRING)
        def on_error(caller, event, data=None):
            self.messages.append("%s: %s" % (caller.GetClassName(), str(data or "error").strip()))
        obj.AddObserver(vtkCommand.ErrorEvent, on_error)


# ----------------------------------------------------------------------------- the benchmark
class Peer:
    def __init__(self, scene, configs, args):
        self.scene, self.configs, self.args = scene, configs, args
        self.w, self.h = scene["width"], scene["height"]
        self.errors = Errors()
        reader = vtkXMLImageDataReader()
        reader.SetFileName(scene["volume_file"])
        reader.Update()
        self.volume_data = reader.GetOutput()
        if self.volume_data.GetNumberOfPoints() == 0:
            raise RuntimeError("cannot read the volume " + scene["volume_file"])
        self.window = vtkRenderWindow()
        self.window.SetOffScreenRendering(1)
        self.window.SetSize(self.w, self.h)
        self.window.SetAlphaBitPlanes(1)
        self.window.SetMultiSamples(0)
        self.renderer = vtkRenderer()
        self.renderer.SetBackground(*scene["background"])
        self.renderer.SetBackgroundAlpha(0.0)
        self.window.AddRenderer(self.renderer)
        self.errors.watch(self.window)
        camera = self.renderer.GetActiveCamera()
        camera.SetViewAngle(scene["view_angle"])
        camera.SetParallelProjection(1 if scene["parallel_projection"] else 0)
        camera.SetParallelScale(scene["parallel_scale"])
        self.set_pose(0)
        self.window.Render()  # the context, so that its renderer string can be read
        caps = self.window.ReportCapabilities() or ""
        self.gl_renderer = next((line.split(":", 1)[1].strip() for line in caps.splitlines()
                                 if line.startswith("OpenGL renderer string")), "")
        if not self.window.IsCurrent() and not self.gl_renderer:
            raise OSError("no OpenGL context: " + "; ".join(self.errors.messages))
        self.errors.messages.clear()
        self.machine = machine()
        self.probes = {p["frame"]: p["reference"] for p in scene["probes"]}
        os.makedirs(args.probe_dir, exist_ok=True)

    def set_pose(self, k):
        pose = self.scene["poses"][k]
        camera = self.renderer.GetActiveCamera()
        camera.SetPosition(*pose["position"])
        camera.SetFocalPoint(*pose["focal_point"])
        camera.SetViewUp(*pose["view_up"])
        camera.SetClippingRange(*pose["clipping_range"])

    def make_volume(self, mapper):
        volume = vtkVolume()
        volume.SetMapper(mapper)
        volume.SetProperty(make_property(self.scene))
        if self.scene.get("volume_matrix"):
            m = vtkMatrix4x4()
            m.DeepCopy(self.scene["volume_matrix"])
            volume.SetUserMatrix(m)
        return volume

    def capture_probe(self, index, frame):
        name = "%s-%dx%d-vtk%s-c%02d-f%03d.f32" % (self.scene["scene"], self.w, self.h, VERSION,
                                                   index, frame)
        path = os.path.join(self.args.probe_dir, name)
        pixels = vtkFloatArray()
        self.window.GetRGBAPixelData(0, 0, self.w - 1, self.h - 1, 1, pixels)
        if pixels.GetNumberOfTuples() != self.w * self.h:
            raise RuntimeError("read back %d pixels, expected %d" % (pixels.GetNumberOfTuples(),
                                                                    self.w * self.h))
        with open(path + ".part", "wb") as f:
            f.write(bytes(memoryview(pixels)))
        os.replace(path + ".part", path)
        return {"frame": frame, "image": path, "reference": self.probes[frame]}

    def run_config(self, index, round_):
        c = self.configs[index]
        scene = self.scene
        sd = sample_distance(c, scene)
        row = {"scene": scene["scene"], "width": self.w, "height": self.h, "process": "peer_vtk.py",
               "index": index, "label": label_of(c, sd, scene), "mapper": c["mapper"],
               "vtk_version": VERSION, "sample_distance": sd,
               "sample_distance_factor": sd / scene["min_spacing"], "config": c, "round": round_,
               "rounds": scene["rounds"], "path": scene["path"], "warmup_frames": scene["warmup"],
               "frames": scene["frames"], "knobs": None}
        warmup_ms, times_ms, probes, error = [], [], [], ""
        mapper = make_mapper(c, sd, scene, self.volume_data)
        self.errors.watch(mapper)
        volume = self.make_volume(mapper)
        self.renderer.AddVolume(volume)
        self.errors.messages.clear()
        if c["mapper"] == "vtk-cpu" and scene["blend_mode"] == AVERAGE_BLEND:
            error = "blend mode %s not supported" % scene["blend_mode_name"]
        probe_round = round_ + 1 == scene["rounds"]
        for k in range(len(scene["poses"])):
            if error or self.errors.messages:
                break
            self.set_pose(k)
            t = time.perf_counter()
            self.window.Render()
            self.window.WaitForCompletion()
            ms = (time.perf_counter() - t) * 1000.0
            (warmup_ms if k < scene["warmup"] else times_ms).append(ms)
            if probe_round and k in self.probes and not self.errors.messages:
                try:
                    probes.append(self.capture_probe(index, k))
                except (OSError, RuntimeError) as e:
                    error = "capture failed: %s" % e
        error = error or (self.errors.messages[0] if self.errors.messages else "")
        self.renderer.RemoveVolume(volume)
        mapper.ReleaseGraphicsResources(self.window)
        row.update({"warmup_ms": warmup_ms, "times_ms": times_ms, "median_ms": median(times_ms),
                    "probes": probes, "gl_renderer": self.gl_renderer,
                    "window": self.window.GetClassName(), "machine": self.machine,
                    "python": platform.python_version(), "scene_file": scene["scene_file"],
                    "load_average_1min": load_average(), "status": "failed" if error else "ok",
                    "error": error})
        return row

    def run_round(self, round_, out):
        failed = 0
        for index in range(len(self.configs)):
            row = self.run_config(index, round_)
            out.write(json.dumps(row) + "\n")
            out.flush()
            failed += row["status"] != "ok"
            log("[%s %dx%d peer %s round %d/%d, %d/%d] %s: %s" % (
                self.scene["scene"], self.w, self.h, VERSION, round_ + 1, self.scene["rounds"],
                index + 1, len(self.configs), row["label"],
                "%d ms median" % round(row["median_ms"]) if row["status"] == "ok"
                else "FAILED: " + row["error"]))
        return failed


def main(argv):
    p = argparse.ArgumentParser(description="VTK's mappers as a peer of hybridvr-benchmark")
    p.add_argument("scene", help="the PEER.json that hybridvr-benchmark --export wrote")
    p.add_argument("--config", required=True)
    p.add_argument("--output", required=True)
    p.add_argument("--probe-dir", required=True)
    p.add_argument("--interleave", action="store_true")
    args = p.parse_args(argv)
    try:
        with open(args.scene) as f:
            scene = json.load(f)
        configs = parse_configs(args.config)
    except (OSError, ValueError, UsageError) as e:
        log("peer_vtk.py: error: %s" % e)
        return 2
    sink = vtkOutputWindow()  # keep VTK's own printing off stderr: errors come as events
    sink.SetDisplayModeToNever()
    vtkOutputWindow.SetInstance(sink)
    try:
        peer = Peer(scene, configs, args)
    except OSError as e:
        log("peer_vtk.py: error: %s" % e)
        return 3
    except RuntimeError as e:
        log("peer_vtk.py: error: %s" % e)
        return 4
    log("[%s %dx%d peer] VTK %s, %s, %d configurations" % (scene["scene"], peer.w, peer.h, VERSION,
                                                           peer.gl_renderer, len(configs)))
    failed = 0
    with open(args.output + ".part", "w") as out:
        if args.interleave:
            print("ready", flush=True)
        for r in range(scene["rounds"]):
            if args.interleave:
                line = sys.stdin.readline()
                if not line or line.strip() == "quit":
                    break
            failed += peer.run_round(r, out)
            if args.interleave:
                print("done %d" % r, flush=True)
    os.replace(args.output + ".part", args.output)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
