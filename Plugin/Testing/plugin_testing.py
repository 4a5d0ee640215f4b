"""Helpers of the plugin tests: an X server of the test's own, programs run under it.

VTK 9.1's and ParaView 5.11's windows on Debian are X windows (GLX): an unmodified program
needs an X display. Each test module starts one Xvfb with -displayfd (the server picks a free
display number, so parallel tests never collide) and runs its programs with DISPLAY set.
"""
import contextlib
import os
import shutil
import subprocess


@contextlib.contextmanager
def xvfb(screen="1280x1024x24"):
    """Starts Xvfb; yields the environment (a copy of os.environ) with DISPLAY set."""
    executable = shutil.which("Xvfb")
    if not executable:
        raise FileNotFoundError("Xvfb is not installed (Debian: apt-get install xvfb)")
    read_fd, write_fd = os.pipe()
    server = subprocess.Popen(
        # -noreset: an X server resets when its last client disconnects, and a program that
        # connects again meanwhile (pvbatch does) gets "bad X server connection".
        [executable, "-displayfd", str(write_fd), "-screen", "0", screen, "-nolisten", "tcp",
         "-noreset"],
        pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    try:
        with os.fdopen(read_fd) as pipe:
            number = pipe.readline().strip()
        if not number:
            raise RuntimeError("Xvfb did not report a display number")
        env = dict(os.environ)
        env["DISPLAY"] = ":" + number
        env.pop("XAUTHORITY", None)  # the server has no access control: no cookie needed
        yield env
    finally:
        server.terminate()
        server.wait(timeout=30)


def run(args, env, timeout=300):
    """Runs a program; returns the CompletedProcess (text output). Raises on timeout only."""
    return subprocess.run([str(a) for a in args], env=env, capture_output=True, text=True,
                          timeout=timeout)


def frame_log(path):
    """The JSON lines the hybrid-backed mapper wrote to $HYBRIDVR_FRAME_LOG, as dicts."""
    import json

    if not os.path.exists(path):
        return []
    with open(path) as lines:
        return [json.loads(line) for line in lines if line.strip()]
