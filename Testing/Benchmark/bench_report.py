"""Scoring, aggregation and reports of the hybridvr benchmark (used by benchmark.py and its tests).

Rows come from hybridvr-benchmark (the hybrid mapper and Debian VTK's two mappers, in one process)
and from peer_vtk.py (PyPI VTK's two mappers, in a process of its own): one row per configuration
and round, with the frame times of the round and, in the last round, the probe images.

The error of a configuration (probe_error, the one function that scores every process's images):
each probe image p, the frame rendered at probe pose p of the camera path (float RGBA as read back
from the window), against the reference integrator's image of that pose, over all pixels and the
four channels R, G, B, A:
    rmse_p    = sqrt(mean over pixels and channels of (image - reference)^2)
    rmse      = sqrt(mean over probes p of rmse_p^2)      pooled: every probe pixel weighs the same
    rmse_max  = max over probes of rmse_p                  the worst probe
    max_abs   = max over probes, pixels, channels of |image - reference|
    rmse_8bit = rmse against the references rounded to 8 bits (what an exact mapper shows in an
                8-bit framebuffer)

The time of a configuration: the median over its timed frames in each round (a round renders the
whole path once with a new mapper), then the median of those round medians (median_ms), with the
smallest and largest round median as its spread (min_round_ms, max_round_ms).

The fastest hybrid configuration at equal or lower error than a peer configuration
(best_hybrid_for): among the hybrid configurations whose rmse AND rmse_max are both <= the peer's,
the one with the smallest median of round medians. Its ratio is peer median_ms / hybrid median_ms;
the conservative ratio is the peer's smallest round median over the hybrid's largest (> 1: faster
in every round).
"""
import csv
import datetime
import json
import math
import os
import platform

EIGHT_BIT_FLOOR = 1.0 / (255.0 * math.sqrt(12.0))  # RMSE of 8-bit rounding on a smooth image
STAGES = ["ray_determination", "upload", "slab", "hole_prediction", "hole_filling", "composite"]
COUNTERS = ["rays", "hole_candidates", "hole_rays", "predicted_saturated", "gpu_samples",
            "slab_samples", "hole_samples", "skipped_samples", "tiles_drawn", "slab_steps",
            "slab_steps_used", "packets"]
SD_KEYS = ("mapper", "label", "sd", "sdf", "sample_distance", "sample_distance_factor")


# ----------------------------------------------------------------------------- helpers
def finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def median(values):
    v = sorted(x for x in values if finite(x))
    n = len(v)
    if not n:
        return None
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def percentile(values, q):
    v = sorted(x for x in values if finite(x))
    if not v:
        return None
    pos = q * (len(v) - 1)
    lo, hi = int(math.floor(pos)), int(math.ceil(pos))
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def fmt(v, spec="%.3g"):
    return "-" if not finite(v) else spec % v


def fmt_ms(v):
    return "-" if not finite(v) else ("%.0f" % v if v >= 100 else "%.1f" % v)


def fmt_count(v):
    if not finite(v):
        return "-"
    return "%.3gM" % (v / 1e6) if v >= 1e5 else "%d" % v


def size_of(r):
    return "%dx%d" % (r["width"], r["height"])


def family_of(r):
    return "hybrid" if r["mapper"] == "hybrid" else "%s %s" % (r["mapper"], r.get("vtk_version", "?"))


def family_name(family):
    if family == "hybrid":
        return "hybrid"
    mapper, version = family.split(" ", 1)
    return "VTK %s %s" % (version, "GPU" if mapper == "vtk-gpu" else "fixed-point")


def family_order(family):
    """hybrid first, then VTK's mappers by version, GPU before fixed-point."""
    if family == "hybrid":
        return (0, "", "")
    mapper, version = family.split(" ", 1)
    return (1, tuple(int(x) if x.isdigit() else 0 for x in version.split(".")), mapper != "vtk-gpu")


# ----------------------------------------------------------------------------- scoring
def read_raw(path, width, height):
    import numpy as np
    a = np.fromfile(path, dtype="<f4")
    if a.size != width * height * 4:
        raise ValueError("%s: %d floats, expected %d (%dx%d RGBA)" % (path, a.size, width * height * 4,
                                                                      width, height))
    return a.astype(np.float64)


def probe_error(probes, width, height):
    """The error of one configuration over its probe images (see the module's docstring)."""
    import numpy as np
    if not probes:
        return None
    sse, sse8, n, worst, max_abs, per_probe = 0.0, 0.0, 0, 0.0, 0.0, []
    for p in probes:
        image = read_raw(p["image"], width, height)
        reference = read_raw(p["reference"], width, height)
        d = image - reference
        e = float(np.dot(d, d))
        d8 = image - np.round(np.clip(reference, 0.0, 1.0) * 255.0) / 255.0
        sse += e
        sse8 += float(np.dot(d8, d8))
        n += d.size
        rmse_p = math.sqrt(e / d.size)
        per_probe.append(rmse_p)
        worst = max(worst, rmse_p)
        max_abs = max(max_abs, float(np.max(np.abs(d))))
    return {"rmse": math.sqrt(sse / n), "rmse_max": worst, "rmse_probes": per_probe,
            "max_abs": max_abs, "rmse_8bit": math.sqrt(sse8 / n), "probes": len(probes),
            "probe_frames": [p["frame"] for p in probes]}


def score_rows(rows):
    """Adds "error_metrics" to every row that has probe images and no score yet."""
    for r in rows:
        if r.get("probes") and not r.get("error_metrics") and r.get("status") == "ok":
            try:
                r["error_metrics"] = probe_error(r["probes"], r["width"], r["height"])
            except (OSError, ValueError) as e:
                r["status"], r["error"] = "failed", "scoring: %s" % e
    return rows


# ----------------------------------------------------------------------------- aggregation
def is_default_hybrid(c):
    return c["mapper"] == "hybrid" and all(k in SD_KEYS for k in c.get("config", {}))


def knob_variant(c):
    """What a hybrid configuration sets besides the sample distance ("default": nothing)."""
    given = c.get("config") or {}
    parts = ["%s=%s" % (k, (1 if v else 0) if isinstance(v, bool) else v)
             for k, v in given.items() if k not in SD_KEYS]
    return " ".join(parts) or "default"


def keys_of(dicts):
    keys = []
    for d in dicts:
        for k in (d or {}):
            if k not in keys:
                keys.append(k)
    return keys


def stage_summary(frames):
    """Medians over a configuration's timed frames of the hybrid mapper's statistics: every key
    of stages_ms and gpu_timer_ms, the top-level times and COUNTERS, and, where the mapper
    reports its per-stage decisions ("stages": {name: {ran, cost_ms, gain_ms, ...}}), how many
    frames ran each stage and its median cost and gain."""
    if not frames:
        return None
    out = {"frames": len(frames)}
    for k in ("frame_ms", "gpu_frame_ms", "synchronize_ms"):
        out[k] = median(f.get(k) for f in frames)
    for group in ("stages_ms", "gpu_timer_ms"):
        out[group] = {k: median((f.get(group) or {}).get(k) for f in frames)
                      for k in keys_of(f.get(group) for f in frames)}
    for k in COUNTERS:
        out[k] = median(f.get(k) for f in frames)
    decisions = [f.get("stages") for f in frames if isinstance(f.get("stages"), dict)]
    out["decisions"] = {}
    for name in keys_of(decisions):
        ds = [d[name] for d in decisions if isinstance(d.get(name), dict)]
        out["decisions"][name] = {"ran": sum(1 for d in ds if d.get("ran")), "of": len(ds),
                                  "cost_ms": median(d.get("cost_ms") for d in ds),
                                  "gain_ms": median(d.get("gain_ms") for d in ds)}
    skipped = sorted({f.get("hole_prediction_skipped") or "" for f in frames})
    out["hole_prediction_skipped"] = [s for s in skipped if s] or []
    out["passes"] = frames[-1].get("passes")
    return out


def aggregate(rows):
    """One record per configuration (scene, size, process, index), its rounds combined."""
    groups = {}
    for r in rows:
        key = (r["scene"], size_of(r), r.get("process", "?"), r["index"])
        groups.setdefault(key, []).append(r)
    out = []
    for (scene, size, process, index), rs in groups.items():
        rs.sort(key=lambda r: r.get("round", 0))
        first = rs[0]
        failed = [r for r in rs if r.get("status") != "ok"]
        round_medians = [median(r.get("times_ms") or []) for r in rs if r.get("times_ms")]
        round_medians = [m for m in round_medians if finite(m)]
        times = [t for r in rs for t in (r.get("times_ms") or [])]
        scored = [r["error_metrics"] for r in rs if r.get("error_metrics")]
        em = scored[-1] if scored else {}
        frames = [f for r in rs for f in (r.get("frame_stats") or [])]
        c = {"scene": scene, "size": size, "width": first["width"], "height": first["height"],
             "process": process, "index": index, "label": first["label"],
             "mapper": first["mapper"], "vtk_version": first.get("vtk_version"),
             "family": family_of(first), "sample_distance": first["sample_distance"],
             "sample_distance_factor": first["sample_distance_factor"],
             "config": first.get("config") or {}, "knobs": first.get("knobs"),
             "status": "failed" if failed or not em else "ok",
             "error": (failed[0].get("error") if failed else "" if em else "no probe images"),
             "rounds": len(rs), "frames_per_round": first.get("frames"),
             "warmup_frames": first.get("warmup_frames"), "path": first.get("path"),
             "median_ms": median(round_medians), "round_medians_ms": round_medians,
             "min_round_ms": min(round_medians) if round_medians else None,
             "max_round_ms": max(round_medians) if round_medians else None,
             "p25_ms": percentile(times, 0.25), "p75_ms": percentile(times, 0.75),
             "min_ms": min(times) if times else None, "frames_timed": len(times),
             "first_frame_ms": median((r.get("warmup_ms") or [None])[0] for r in rs),
             "rmse": em.get("rmse"), "rmse_max": em.get("rmse_max"),
             "rmse_probes": em.get("rmse_probes"), "max_abs": em.get("max_abs"),
             "rmse_8bit": em.get("rmse_8bit"), "probe_frames": em.get("probe_frames"),
             "gl_renderer": first.get("gl_renderer"), "window": first.get("window"),
             "machine": first.get("machine"),
             "load_average_1min": median(r.get("load_average_1min") for r in rs),
             "stages": stage_summary(frames)}
        c["default"] = is_default_hybrid(c)
        c["variant"] = knob_variant(c) if c["mapper"] == "hybrid" else ""
        out.append(c)
    out.sort(key=lambda c: (c["scene"], c["width"], family_order(c["family"]), c["variant"],
                            c["sample_distance"]))
    return out


def ok(configs):
    return [c for c in configs if c["status"] == "ok" and finite(c["median_ms"]) and finite(c["rmse"])]


def by_scene_size(configs):
    groups = {}
    for c in configs:
        groups.setdefault((c["scene"], c["size"]), []).append(c)
    return groups


def scene_order(keys, scenes_in_order):
    order = {s: i for i, s in enumerate(scenes_in_order)}
    return sorted(keys, key=lambda k: (order.get(k[0], len(order)), k[0],
                                       int(k[1].split("x")[0])))


# ----------------------------------------------------------------------------- analysis
def pareto(configs):
    """The configurations no other beats in both time and error, by time."""
    front, best = [], float("inf")
    for c in sorted(configs, key=lambda c: (c["median_ms"], c["rmse"])):
        if c["rmse"] < best:
            front.append(c)
            best = c["rmse"]
    return front


def no_worse(h, p):
    return h["rmse"] <= p["rmse"] and h["rmse_max"] <= p["rmse_max"]


def best_hybrid_for(peer, hybrids):
    """The fastest hybrid configuration at equal or lower error (module docstring), or None."""
    cands = [h for h in hybrids if no_worse(h, peer)]
    if not cands:
        return None
    return min(cands, key=lambda h: (h["median_ms"], h["max_round_ms"] or h["median_ms"]))


def ratios(peer, h):
    if not h:
        return None, None
    ratio = peer["median_ms"] / h["median_ms"]
    conservative = (peer["min_round_ms"] / h["max_round_ms"]
                    if finite(peer.get("min_round_ms")) and finite(h.get("max_round_ms")) else None)
    return ratio, conservative


def same_sd(a, b):
    return abs(a["sample_distance_factor"] - b["sample_distance_factor"]) < 1e-6 * max(
        1.0, a["sample_distance_factor"])


ISD_KEYS = ("isd", "image_sample_distance")


def image_sd(c):
    """A configuration's image sample distance (pixels between rays; 1 unless given)."""
    given = c.get("config") or {}
    return float(next((given[k] for k in ISD_KEYS if k in given), 1.0))


def is_matched_hybrid(c):
    """A hybrid configuration that sets nothing but sample distances (image too)."""
    return c["mapper"] == "hybrid" and all(k in SD_KEYS or k in ISD_KEYS
                                           for k in c.get("config", {}))


def analyse(group):
    """The comparisons of one scene and size."""
    good = ok(group)
    hybrids = [c for c in good if c["mapper"] == "hybrid"]
    defaults = sorted((c for c in hybrids if c["default"]), key=lambda c: c["sample_distance"])
    peers = [c for c in good if c["mapper"] != "hybrid"]
    matches = []
    for p in sorted(peers, key=lambda c: (family_order(c["family"]), image_sd(c),
                                          c["sample_distance"])):
        h = best_hybrid_for(p, hybrids)
        ratio, conservative = ratios(p, h)
        # Matched: the hybrid mapper at the peer's sample distances (image one too), no knob.
        d = next((x for x in hybrids if is_matched_hybrid(x) and same_sd(x, p)
                  and image_sd(x) == image_sd(p)), None)
        matched, matched_cons = ratios(p, d)
        matches.append({"peer": p, "hybrid": h, "ratio": ratio, "conservative": conservative,
                        "matched": d, "matched_ratio": matched, "matched_conservative": matched_cons})
    def worst_of(ms):
        worst = None
        for m in ms:
            key = -1.0 if m["ratio"] is None else m["ratio"]
            if worst is None or key < (-1.0 if worst["ratio"] is None else worst["ratio"]):
                worst = m
        return worst
    # The peer configurations (a ray per pixel, VTK's default), apart from those with
    # fewer rays than pixels (isd), which a user can choose too.
    ray_per_pixel = [m for m in matches if image_sd(m["peer"]) == 1.0]
    follows = None
    d1 = next((x for x in defaults if abs(x["sample_distance_factor"] - 1) < 1e-6), None)
    d4 = next((x for x in defaults if abs(x["sample_distance_factor"] - 4) < 1e-6), None)
    if d1 and d4:
        follows = d4["median_ms"] / d1["median_ms"]
    return {"matches": matches, "worst": worst_of(matches),
            "ray_per_pixel_matches": ray_per_pixel, "worst_ray_per_pixel": worst_of(ray_per_pixel),
            "defaults": defaults, "hybrids": hybrids,
            "peers": peers, "follows_4_over_1": follows, "prediction": prediction_pairs(hybrids)}


def prediction_pairs(hybrids):
    """Each hybrid configuration with hole prediction on and its twin with it off."""
    pairs = []
    for off in hybrids:
        if (off.get("knobs") or {}).get("hole_prediction") is not False:
            continue
        for on in hybrids:
            k_on, k_off = dict(on.get("knobs") or {}), dict(off.get("knobs") or {})
            if k_on.get("hole_prediction") is not True or not same_sd(on, off):
                continue
            k_on.pop("hole_prediction", None)
            k_off.pop("hole_prediction", None)
            if k_on == k_off:
                slower = on["min_round_ms"] > off["max_round_ms"]  # in every round: beyond noise
                pairs.append({"on": on, "off": off, "ratio": on["median_ms"] / off["median_ms"],
                              "slower_beyond_noise": slower})
    return pairs


# ----------------------------------------------------------------------------- meta
def source_revision():
    """The project's revision the rows were measured with (git describe, '+' when modified)."""
    import subprocess
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        out = subprocess.run(["git", "-C", here, "describe", "--always", "--dirty=+"],
                             capture_output=True, text=True, timeout=10)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def meta_of(rows, mode, notes):
    cxx = next((r for r in rows if r.get("process") == "hybridvr-benchmark"), rows[0] if rows else {})
    peer = next((r for r in rows if r.get("process") == "peer_vtk.py"), None)
    loads = [r["load_average_1min"] for r in rows if finite(r.get("load_average_1min"))]
    first = rows[0] if rows else {}
    by_size = {}
    for r in rows:
        by_size.setdefault(size_of(r), r)
    return {
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "source": source_revision(),
        "machine": cxx.get("machine", platform.node()),
        "gl_renderer": cxx.get("gl_renderer", ""),
        "window": cxx.get("window", ""),
        "vtk_versions": sorted({r.get("vtk_version", "?") for r in rows}),
        "peer_window": peer.get("window") if peer else None,
        "peer_gl_renderer": peer.get("gl_renderer") if peer else None,
        "mode": mode,
        "sizes": sorted({size_of(r) for r in rows}, key=lambda s: int(s.split("x")[0])),
        "schedule": "; ".join(
            "%s: %s rounds x (%s warm-up + %s timed frames)" % (size, r.get("rounds"),
                                                               r.get("warmup_frames"), r.get("frames"))
            for size, r in sorted(by_size.items(), key=lambda kv: int(kv[0].split("x")[0]))) +
            " per configuration, interleaved: round r of every configuration of every process "
            "before round r+1 of any",
        "paths": sorted({"%s (step %s, swing %s deg)" % ((r.get("path") or {}).get("kind"),
                                                          (r.get("path") or {}).get("step"),
                                                          (r.get("path") or {}).get("swing_degrees"))
                         for r in rows}),
        "load_average": ("1-min load average during the run %.1f to %.1f (median %.1f)" % (
            min(loads), max(loads), median(loads)) if loads else "load average unknown"),
        "notes": list(notes),
    }


def meta_lines(meta):
    lines = ["- Machine: %s; source revision %s" % (meta["machine"], meta.get("source", "unknown")),
             "- GL_RENDERER: %s (%s)%s" % (
                 meta["gl_renderer"], meta["window"],
                 "; peer: %s (%s)" % (meta["peer_gl_renderer"], meta["peer_window"])
                 if meta.get("peer_window") else ""),
             "- VTK %s; %s run, %s images, %s" % (", ".join(meta["vtk_versions"]), meta["mode"],
                                                  " and ".join(meta["sizes"]), meta["date"]),
             "- Camera paths: %s; %s" % ("; ".join(meta["paths"]), meta["schedule"]),
             "- %s; timings on a shared 2-core machine carry tens of percent of noise, and with "
             "llvmpipe the \"GPU\" runs on the same cores, so the hybrid mapper's CPU/GPU overlap "
             "cannot happen here." % meta["load_average"]]
    lines += ["- Note: %s" % n for n in meta["notes"]]
    return lines


PROTOCOL = """\
Protocol: the camera moves between every frame, as a user turning a volume: an orbit about the
focal point (a few degrees of azimuth a frame and a small elevation swing) for outside views, a
fly-through (forward one voxel a frame, the heading swinging) for the camera-inside scene. Every
frame is forced to completion (Render + WaitForCompletion) and timed; warm-up frames move too.
Every round of every configuration renders the same poses from the start of the path with a new
mapper; rounds are interleaved across all configurations and both processes (this one: the hybrid
mapper and Debian VTK's mappers; a second one: PyPI VTK's mappers, fed the exported scene and
poses). Time = median over the round's timed frames, then median over rounds (spread: smallest and
largest round median). Error = RGBA RMSE against the reference integrator at 3 probe poses of the
path, pooled over the probes (sqrt of the mean squared error over all probe pixels); "worst" is
the largest single-probe RMSE. "Fastest hybrid at <= error": the hybrid configuration with the
smallest median time among those whose pooled AND worst-probe RMSE are both <= the peer
configuration's; ratio = peer ms / hybrid ms, [conservative = peer's fastest round / hybrid's
slowest round]."""


# ----------------------------------------------------------------------------- markdown
def ratio_text(r, cons=None):
    if r is None:
        return "none at <= error"
    return "%.2fx" % r + (" [%.2fx]" % cons if finite(cons) else "")


def ms_range(c):
    if not c or not finite(c.get("median_ms")):
        return "-"
    if finite(c.get("min_round_ms")) and finite(c.get("max_round_ms")) and c["rounds"] > 1:
        return "%s [%s-%s]" % (fmt_ms(c["median_ms"]), fmt_ms(c["min_round_ms"]),
                               fmt_ms(c["max_round_ms"]))
    return fmt_ms(c["median_ms"])


def short(c):
    """A configuration without scene and size, compact."""
    if c["mapper"] != "hybrid":
        isd = image_sd(c)
        return "%s %ssd=%g" % (family_name(c["family"]), "isd=%g " % isd if isd != 1.0 else "",
                              round(c["sample_distance_factor"], 4))
    v = c["variant"]
    return "hybrid %ssd=%g" % ("" if v == "default" else v + " ", round(c["sample_distance_factor"], 4))


def headline_table(groups, keys, which="worst"):
    """which: "worst" (over every peer configuration) or "worst_ray_per_pixel" (over those at
    VTK's default image sample distance, a ray per pixel)."""
    out = ["| scene | size | worst case over the peers' configurations | peer ms (RMSE) | "
           "fastest hybrid at <= error | hybrid ms (RMSE) | ratio [conservative] | ratio over "
           "all peer configurations: min / median / max | hybrid 4 vox / 1 vox |",
           "|---|---|---|---:|---|---:|---:|---|---:|"]
    for key in keys:
        a = groups[key]["analysis"]
        w = a[which]
        if not w:
            out.append("| %s | %s | no peer results | | | | | | |" % key)
            continue
        considered = a["matches"] if which == "worst" else a["ray_per_pixel_matches"]
        rs = [m["ratio"] for m in considered if m["ratio"] is not None]
        missing = sum(1 for m in considered if m["ratio"] is None)
        spread = ("%.2fx / %.2fx / %.2fx" % (min(rs), median(rs), max(rs)) if rs else "-") + (
            " (%d with no hybrid at <= error)" % missing if missing else "")
        p, h = w["peer"], w["hybrid"]
        out.append("| %s | %s | %s | %s (%s) | %s | %s %s | %s | %s | %s |" % (
            key[0], key[1], short(p), fmt_ms(p["median_ms"]), fmt(p["rmse"], "%.2e"),
            short(h) if h else "-", fmt_ms(h["median_ms"]) if h else "-",
            "(%s)" % fmt(h["rmse"], "%.2e") if h else "", ratio_text(w["ratio"], w["conservative"]),
            spread, fmt(a["follows_4_over_1"], "%.2f")))
    return out


def family_table(groups, keys):
    """Per scene and size, each peer mapper's worst ratio over its configurations."""
    fams = sorted({m["peer"]["family"] for k in keys for m in groups[k]["analysis"]["matches"]},
                  key=family_order)
    if not fams:
        return []
    out = ["| scene | size | " + " | ".join(family_name(f) for f in fams) + " |",
           "|---|---|" + "---:|" * len(fams)]
    for key in keys:
        cells = []
        for f in fams:
            ms = [m for m in groups[key]["analysis"]["matches"] if m["peer"]["family"] == f]
            if not ms:
                cells.append("-")
                continue
            w = min(ms, key=lambda m: -1.0 if m["ratio"] is None else m["ratio"])
            isd = image_sd(w["peer"])
            cells.append("%s at %ssd=%g" % (ratio_text(w["ratio"]),
                                            "isd=%g " % isd if isd != 1.0 else "",
                                            round(w["peer"]["sample_distance_factor"], 4)))
        out.append("| %s | %s | %s |" % (key[0], key[1], " | ".join(cells)))
    return out


def peer_table(a):
    out = ["| peer configuration | peer ms [rounds] | peer RMSE (worst probe) | fastest hybrid at "
           "<= error | hybrid ms [rounds] | hybrid RMSE (worst probe) | ratio [conservative] | "
           "default hybrid, same sd: ms, RMSE, ratio |",
           "|---|---:|---:|---|---:|---:|---:|---|"]
    for m in a["matches"]:
        p, h, d = m["peer"], m["hybrid"], m["matched"]
        out.append("| %s | %s | %s (%s) | %s | %s | %s | %s | %s |" % (
            short(p), ms_range(p), fmt(p["rmse"], "%.2e"), fmt(p["rmse_max"], "%.2e"),
            short(h) if h else "none", ms_range(h) if h else "-",
            "%s (%s)" % (fmt(h["rmse"], "%.2e"), fmt(h["rmse_max"], "%.2e")) if h else "-",
            ratio_text(m["ratio"], m["conservative"]),
            "%s ms, %s, %s" % (fmt_ms(d["median_ms"]), fmt(d["rmse"], "%.2e"),
                               ratio_text(m["matched_ratio"])) if d else "-"))
    return out


def matched_table(a):
    """Peer ms / hybrid ms at the same sample distance (and image sample distance: the hybrid
    mapper's default otherwise), per peer mapper."""
    sds = sorted({(image_sd(m["peer"]), round(m["peer"]["sample_distance_factor"], 6))
                  for m in a["matches"] if m["matched"]})
    if not sds:
        return []
    fams = sorted({m["peer"]["family"] for m in a["matches"]}, key=family_order)
    out = ["| matched sample distance (voxels) | " +
           " | ".join("%g" % s if i == 1 else "%g, isd=%g" % (s, i) for i, s in sds) + " |",
           "|---|" + "---:|" * len(sds)]
    for f in fams:
        cells = []
        for i, s in sds:
            m = next((m for m in a["matches"] if m["peer"]["family"] == f and m["matched"]
                      and image_sd(m["peer"]) == i
                      and abs(m["peer"]["sample_distance_factor"] - s) < 1e-6), None)
            cells.append("%.2fx" % m["matched_ratio"] if m else "-")
        out.append("| %s ms / hybrid ms | %s |" % (family_name(f), " | ".join(cells)))
    return out


def stage_table(a):
    rows = [c for c in a["hybrids"] if c.get("stages")]
    rows.sort(key=lambda c: (not c["default"], c["variant"], c["sample_distance"]))
    if not rows:
        return []
    stages = [k for k in STAGES if any(k in c["stages"]["stages_ms"] for c in rows)]
    stages += [k for k in keys_of(c["stages"]["stages_ms"] for c in rows) if k not in stages]

    def gpu(s):
        if finite(s.get("gpu_frame_ms")):
            return fmt_ms(s["gpu_frame_ms"])
        g = s.get("gpu_timer_ms") or {}
        return "%s / %s" % (fmt_ms(g.get("slab")), fmt_ms(g.get("hole_filling"))) if g else "-"

    def decisions(s):
        d = s.get("decisions") or {}
        return ", ".join("%s %d/%d" % (k, v["ran"], v["of"]) for k, v in d.items()) or "-"

    out = ["| hybrid configuration | frame ms | mapper ms | " + " | ".join(stages) +
           " | GPU ms (timer) | rays | hole rays | predicted saturated | GPU samples | N used | "
           "stages run (frames) | prediction skipped |",
           "|---|---:|---:|" + "---:|" * len(stages) + "---:|---:|---:|---:|---:|---:|---|---|"]
    for c in rows:
        s = c["stages"]
        out.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            short(c), fmt_ms(c["median_ms"]), fmt_ms(s.get("frame_ms")),
            " | ".join(fmt_ms(s["stages_ms"].get(k)) for k in stages), gpu(s),
            fmt_count(s.get("rays")), fmt_count(s.get("hole_rays")),
            fmt_count(s.get("predicted_saturated")), fmt_count(s.get("gpu_samples")),
            fmt_count(s["slab_steps_used"] if finite(s.get("slab_steps_used")) else s.get("slab_steps")),
            decisions(s),
            ", ".join(s.get("hole_prediction_skipped") or []) or "-"))
    return out


def goal_lines(groups, keys):
    lines = []
    def goal1(w):
        return ("no peer results" if not w else
                "met (worst %s vs %s)" % (ratio_text(w["ratio"], w["conservative"]), short(w["peer"]))
                if w["ratio"] is not None and w["ratio"] >= 1 else
                "NOT met: %s vs %s" % (ratio_text(w["ratio"], w["conservative"]), short(w["peer"])))
    for key in keys:
        a = groups[key]["analysis"]
        g1 = "%s; with the peers' isd configurations too: %s" % (
            goal1(a["worst_ray_per_pixel"]), goal1(a["worst"]))
        f = a["follows_4_over_1"]
        g2 = "-" if f is None else ("met (%.2f)" % f if f <= 0.5 else "NOT met (%.2f)" % f)
        slower = [p for p in a["prediction"] if p["slower_beyond_noise"]]
        g3 = ("no hp on/off pairs" if not a["prediction"] else
              "met (%d pairs)" % len(a["prediction"]) if not slower else
              "NOT met: " + "; ".join("%s %.2fx of hp=0" % (short(p["on"]), p["ratio"]) for p in slower))
        lines.append("- %s %s: faster than every peer configuration at <= error (peers at a ray per "
                     "pixel): %s; 4 vox <= "
                     "half of 1 vox: %s; hole prediction never slower beyond noise: %s" % (
                         key[0], key[1], g1, g2, g3))
    return lines


def config_table(group):
    out = ["| mapper | configuration | sd (vox) | ms [round medians min-max] | p25-p75 ms | "
           "frames | first frame ms | RMSE pooled | worst probe | RMSE vs 8-bit ref | max abs | "
           "status |",
           "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for c in group:
        out.append("| %s | %s | %g | %s | %s-%s | %s | %s | %s | %s | %s | %s | %s |" % (
            family_name(c["family"]), c["variant"] or c["label"],
            round(c["sample_distance_factor"], 4), ms_range(c), fmt_ms(c["p25_ms"]),
            fmt_ms(c["p75_ms"]), c["frames_timed"], fmt_ms(c.get("first_frame_ms")),
            fmt(c["rmse"], "%.2e"),
            fmt(c["rmse_max"], "%.2e"), fmt(c["rmse_8bit"], "%.2e"), fmt(c["max_abs"], "%.3f"),
            c["status"] if c["status"] == "ok" else "FAILED: %s" % c["error"]))
    return out


def write_summary(path, groups, keys, meta, plots):
    out = ["# hybridvr benchmark: frame time and error with the camera moving", ""]
    out += meta_lines(meta) + ["", PROTOCOL, ""]
    out += ["Plots: " + ", ".join("[%s](%s)" % (os.path.basename(p), os.path.basename(p)) for p in plots),
            "", "## Headline (paste into the README)", ""]
    out += headline_table(groups, keys, "worst_ray_per_pixel")
    out += ["", "The same over every peer configuration, those with a ray every 2 or 4 pixels "
            "(isd) included:", ""] + headline_table(groups, keys, "worst")
    out += ["", "Worst ratio against each peer mapper (over its sample distances; > 1: the hybrid "
            "mapper is faster at equal or lower error):", ""] + family_table(groups, keys)
    out += ["", "## Goals of issue 7", ""] + goal_lines(groups, keys)
    for key in keys:
        a = groups[key]["analysis"]
        out += ["", "## %s %s" % key, "", "Each peer configuration and the fastest hybrid "
                "configuration at equal or lower error:", ""] + peer_table(a)
        mt = matched_table(a)
        if mt:
            out += ["", "Matched sample distance (default hybrid configuration):", ""] + mt
        st = stage_table(a)
        if st:
            out += ["", "Where the hybrid frame goes (medians over all timed frames; stage "
                    "times are CPU submission times except with sync=1, where every GPU pass is "
                    "waited for):", ""] + st
    failed = [c for key in keys for c in groups[key]["configs"] if c["status"] != "ok"]
    if failed:
        out += ["", "## Failed configurations", ""] + [
            "- %s %s %s: %s" % (c["scene"], c["size"], c["label"], c["error"]) for c in failed]
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
    return headline_table(groups, keys) + [""] + goal_lines(groups, keys)


def write_results_md(path, groups, keys, meta):
    out = ["# hybridvr benchmark: every configuration", ""] + meta_lines(meta)
    for key in keys:
        out += ["", "## %s %s" % key, ""] + config_table(groups[key]["configs"])
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


CSV_COLUMNS = ["scene", "size", "family", "label", "variant", "sample_distance",
               "sample_distance_factor", "status", "rounds", "frames_timed", "median_ms",
               "min_round_ms", "max_round_ms", "p25_ms", "p75_ms", "min_ms", "first_frame_ms",
               "rmse", "rmse_max",
               "rmse_8bit", "max_abs", "stage_frame_ms"] + ["stage_%s_ms" % s for s in STAGES] + [
               "gpu_timer_slab_ms", "gpu_timer_hole_filling_ms", "gpu_frame_ms", "synchronize_ms",
               "rays", "hole_rays",
               "predicted_saturated", "gpu_samples", "error"]


def write_csv(path, configs):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(CSV_COLUMNS)
        for c in configs:
            flat = dict(c)
            s = c.get("stages") or {}
            flat["stage_frame_ms"] = s.get("frame_ms")
            for k in STAGES:
                flat["stage_%s_ms" % k] = (s.get("stages_ms") or {}).get(k)
            for k in ("slab", "hole_filling"):
                flat["gpu_timer_%s_ms" % k] = (s.get("gpu_timer_ms") or {}).get(k)
            for k in ("gpu_frame_ms", "synchronize_ms", "rays", "hole_rays", "predicted_saturated",
                      "gpu_samples"):
                flat[k] = s.get(k)
            w.writerow(["" if flat.get(k) is None else flat.get(k) for k in CSV_COLUMNS])


# ----------------------------------------------------------------------------- plot
STYLE = {"hybrid": ("tab:red", "o")}
PEER_STYLES = [("tab:blue", "s"), ("tab:green", "^"), ("tab:purple", "D"), ("tab:olive", "v"),
               ("tab:brown", "P"), ("tab:cyan", "X")]


def styles(families):
    peers = sorted((f for f in families if f != "hybrid"), key=family_order)
    out = dict(STYLE)
    for f, s in zip(peers, PEER_STYLES):
        out[f] = s
    return out


def write_plot(path, groups, keys, size, meta):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = [k for k in keys if k[1] == size]
    if not keys:
        return None
    n = len(keys)
    cols = min(4, n)
    nrows = (n + cols - 1) // cols
    width = max(9.0, 4.6 * cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(width, 4.0 * nrows + 1.2), squeeze=False)
    fams = sorted({c["family"] for k in keys for c in groups[k]["configs"]}, key=family_order)
    st = styles(fams)
    for ax, key in zip(axes.flat, keys):
        good = ok(groups[key]["configs"])
        for fam in fams:
            pts = [c for c in good if c["family"] == fam]
            if not pts:
                continue
            color, marker = st[fam]
            ax.plot([c["median_ms"] for c in pts], [max(c["rmse"], 1e-7) for c in pts], marker,
                    color=color, alpha=0.25, ms=4, ls="none")
            front = pareto(pts)
            xs = [c["median_ms"] for c in front]
            ys = [max(c["rmse"], 1e-7) for c in front]
            err = [[c["median_ms"] - (c["min_round_ms"] or c["median_ms"]) for c in front],
                   [(c["max_round_ms"] or c["median_ms"]) - c["median_ms"] for c in front]]
            ax.errorbar(xs, ys, xerr=err, fmt="-" + marker, color=color, ms=5, lw=1.2,
                        elinewidth=0.8, capsize=2, label=family_name(fam))
            for c in front:
                ax.annotate("%g" % round(c["sample_distance_factor"], 3),
                            (c["median_ms"], max(c["rmse"], 1e-7)), fontsize=6, color=color,
                            xytext=(3, 3), textcoords="offset points")
        ax.axhline(EIGHT_BIT_FLOOR, color="gray", lw=0.8, ls=":")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title("%s %s" % key, fontsize=9)
        ax.set_xlabel("frame time, median over rounds (ms)", fontsize=7)
        ax.set_ylabel("RMSE vs reference, pooled over probes", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.grid(True, which="both", alpha=0.25)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    handles, labels = [], []
    for ax in axes.flat:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 5 if cols > 1 else 3),
               fontsize=8, frameon=False)
    fig.suptitle("hybridvr, camera moving (%s run, %s): Pareto front of each mapper, error against "
                 "frame time\nbars: smallest to largest round median; numbers: sample distance in "
                 "voxels; dotted: 8-bit rounding floor\n%s; %s" % (
                     meta["mode"], size, meta["gl_renderer"], meta["machine"]), fontsize=8)
    height = 4.0 * nrows + 1.2
    fig.tight_layout(rect=(0, 0.5 / height, 1, 1 - 0.75 / height))
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


# ----------------------------------------------------------------------------- all reports
def report(rows, out_dir, mode, notes=(), scenes_in_order=()):
    """Writes results.json, results.csv, results.md, summary.md and the plots; returns the
    summary's headline lines and the files written."""
    os.makedirs(out_dir, exist_ok=True)
    score_rows(rows)
    configs = aggregate(rows)
    meta = meta_of(rows, mode, notes)
    groups = {}
    for key, group in by_scene_size(configs).items():
        groups[key] = {"configs": group, "analysis": analyse(group)}
    keys = scene_order(groups.keys(), list(scenes_in_order))
    plots = []
    for i, size in enumerate(meta["sizes"]):
        name = "plot.png" if i == 0 else "plot-%s.png" % size
        if write_plot(os.path.join(out_dir, name), groups, keys, size, meta):
            plots.append(os.path.join(out_dir, name))
    with open(os.path.join(out_dir, "results.json"), "w") as f:
        json.dump({"meta": meta, "configs": configs}, f, separators=(",", ":"))
    write_csv(os.path.join(out_dir, "results.csv"), configs)
    write_results_md(os.path.join(out_dir, "results.md"), groups, keys, meta)
    lines = write_summary(os.path.join(out_dir, "summary.md"), groups, keys, meta, plots)
    files = ["summary.md", "results.md", "results.csv", "results.json"] + [os.path.basename(p) for p in plots]
    return meta, lines, files
