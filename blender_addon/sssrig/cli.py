"""Running the `sssrig` binary: finding it, its command line, and a job that can be polled or cancelled.

This module does not import bpy, so it works (and is tested) the same in every Blender.
"""
import os
import shutil
import subprocess
import tempfile
import threading
import time

BINARY_NAME = "sssrig"


class RigError(Exception):
    """A failure to show the user as one line (the binary's own message where there is one)."""


def find_binary(configured=""):
    """The binary to run: `configured` (a file, or a folder holding `sssrig`) if given, else `sssrig` on PATH.

    Raises RigError with a hint on where to set the path when there is none.
    """
    configured = os.path.expanduser((configured or "").strip())
    if configured:
        candidate = os.path.join(configured, BINARY_NAME) if os.path.isdir(configured) else configured
        for path in (candidate, candidate + ".exe"):
            if os.path.isfile(path) and os.access(path, os.X_OK):
                return path
        raise RigError(f"sssrig binary not found at '{candidate}' (set its path in the add-on's preferences)")
    found = shutil.which(BINARY_NAME)
    if found:
        return found
    raise RigError("sssrig binary not found on PATH (set its path in the add-on's preferences)")


class Params:
    """The rig command's options, as the redo panel shows them (see `sssrig rig --help`)."""

    def __init__(self, tau=0.3, method="principal-axis", measure="convexity", min_bone_length=0.03,
                 max_influences=4, max_concavity=0.03, denoise=True):
        self.tau = tau
        self.method = method
        self.measure = measure
        self.min_bone_length = min_bone_length
        self.max_influences = max_influences
        self.max_concavity = max_concavity
        self.denoise = denoise

    def args(self):
        """The options as command-line arguments."""
        return ["--tau", _number(self.tau), "--method", self.method, "--measure", self.measure,
                "--max-concavity", _number(self.max_concavity),
                "--min-bone-length", _number(self.min_bone_length),
                "--max-influences", str(int(self.max_influences))] + ([] if self.denoise else ["--no-denoise"])


def _number(x):
    """`x` with the 7 significant digits a Blender float property holds (0.04, not 0.03999999910593033)."""
    return f"{float(x):.7g}"


def rig_command(binary, glb_in, glb_out, weights_json, params):
    """The argument list of `sssrig rig` that reads `glb_in` and writes `glb_out` and `weights_json`;
    `-v` makes it name each stage on stderr (`sssrig: weighing`), which the status bar shows."""
    return [binary, "rig", glb_in, "-o", glb_out, "--weights-json", weights_json, "-v"] + params.args()


def error_line(stderr_lines, returncode):
    """The message of a failed run: the last `sssrig: ...` line that is not a warning, else the first
    `error: ...` line (a usage error), else the last line. A run killed by a signal says so."""
    if returncode < 0:
        return f"sssrig was stopped by signal {-returncode}"
    lines = [l.strip() for l in stderr_lines if l.strip()]
    for line in reversed(lines):
        if line.startswith("sssrig:") and not line.startswith("sssrig: warning"):
            return line
    for line in lines:
        if line.lower().startswith("error"):
            return "sssrig: " + line
    if lines:
        return "sssrig: " + lines[-1]
    return f"sssrig exited with status {returncode} and no message"


def warning_lines(stderr_lines):
    """The `sssrig: warning: ...` lines of a run."""
    return [l.strip() for l in stderr_lines if l.strip().startswith("sssrig: warning")]


class Job:
    """One run of the rig command in a private temporary folder, polled without blocking.

    `input_path` is where the caller writes the mesh before `start()`; after `poll()` returns True,
    `error` is None and `weights_path` holds the weights file, or `error` holds the one-line message.
    `close()` removes the folder; `cancel()` also kills a run still going.
    """

    def __init__(self, binary, params, label="mesh"):
        self.binary = binary
        self.params = params
        self.label = label
        self.folder = tempfile.mkdtemp(prefix="sssrig-blender-")
        self.input_path = os.path.join(self.folder, "in.glb")
        self.output_path = os.path.join(self.folder, "out.glb")
        self.weights_path = os.path.join(self.folder, "weights.json")
        self.stderr_lines = []
        self.error = None
        self.started = None
        self._proc = None
        self._reader = None

    def start(self):
        """Starts the binary; a failure to start becomes `error`."""
        cmd = rig_command(self.binary, self.input_path, self.output_path, self.weights_path, self.params)
        self.started = time.monotonic()
        try:
            self._proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                          stderr=subprocess.PIPE, text=True, errors="replace")
        except OSError as e:
            self.error = f"could not run {self.binary}: {e.strerror or e}"
            return
        self._reader = threading.Thread(target=self._read_stderr, daemon=True)
        self._reader.start()

    def _read_stderr(self):
        for line in self._proc.stderr:
            self.stderr_lines.append(line.rstrip("\n"))

    def elapsed(self):
        """Seconds since `start()`."""
        return 0.0 if self.started is None else time.monotonic() - self.started

    def last_line(self):
        """The binary's latest stderr line without its `sssrig: ` (the stage it is in)."""
        line = self.stderr_lines[-1].strip() if self.stderr_lines else ""
        return line[len("sssrig: "):] if line.startswith("sssrig: ") else line

    def poll(self):
        """True once the run has ended or could not start (then `error` tells how)."""
        if self._proc is None or self._proc.returncode is not None:
            return True
        if self._proc.poll() is None:
            return False
        self._finish()
        return True

    def wait(self):
        """Blocks until the run ends."""
        if self._proc is not None and self._proc.returncode is None:
            self._proc.wait()
            self._finish()

    def _finish(self):
        if self._reader is not None:
            self._reader.join(timeout=5)
        code = self._proc.returncode
        if code != 0:
            self.error = error_line(self.stderr_lines, code)
        elif not os.path.isfile(self.weights_path):
            self.error = "sssrig exited without writing the weights file"

    def warnings(self):
        """The binary's warnings."""
        return warning_lines(self.stderr_lines)

    def cancel(self):
        """Kills the run if it is still going and removes the folder."""
        if self._proc is not None and self._proc.poll() is None:
            self._proc.kill()
            self._proc.wait()
        self.close()

    def close(self):
        """Removes the temporary folder."""
        if self._proc is not None and self._proc.stderr is not None:
            if self._reader is not None:
                self._reader.join(timeout=5)
            self._proc.stderr.close()
        shutil.rmtree(self.folder, ignore_errors=True)
