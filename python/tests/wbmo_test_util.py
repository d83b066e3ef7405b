"""Shared by the Python tests: where the source tree and the CLI are, and running the CLI.

ctest passes WBMO_SOURCE_DIR, WBMO_BINARY (the `wbmo` CLI of the same build) and PYTHONPATH
(build/<preset>/python); see python/CMakeLists.txt.
"""
import json
import os
import subprocess
import tempfile

SOURCE_DIR = os.environ.get(
    "WBMO_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BINARY = os.environ.get("WBMO_BINARY", os.path.join(SOURCE_DIR, "build", "release", "wbmo"))
CONFIG = os.path.join(SOURCE_DIR, "configs", "lift_box.yaml")
ROBOT = os.path.join(SOURCE_DIR, "models", "icub")
CMU115 = os.path.join(SOURCE_DIR, "data", "cmu", "115")
BAD_INPUTS = os.path.join(SOURCE_DIR, "tests", "data", "bad_inputs")


def source(*parts):
    return os.path.join(SOURCE_DIR, *parts)


def run_cli(*args):
    """Runs the CLI from the source tree; returns (exit status, stdout, stderr)."""
    p = subprocess.run([BINARY, *args], cwd=SOURCE_DIR, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def cli_json(*args):
    """The JSON the CLI prints with --json (the run must succeed)."""
    rc, out, err = run_cli(*args, "--json")
    if rc != 0:
        raise AssertionError(f"wbmo {' '.join(args)} failed ({rc}): {err}")
    return json.loads(out)


def cli_error(*args):
    """The message of a failing CLI run: its stderr after 'wbmo: error: ' (may span lines)."""
    rc, _, err = run_cli(*args)
    if rc != 1:
        raise AssertionError(f"wbmo {' '.join(args)} exited {rc}, expected 1: {err}")
    start = err.find("wbmo: error: ")
    if start < 0 or err.find("wbmo: error: ", start + 1) >= 0:
        raise AssertionError(f"expected one error, got: {err!r}")
    return err[start + len("wbmo: error: "):].rstrip("\n")


class TempDir:
    """A temporary folder removed at exit (with-statement)."""

    def __enter__(self):
        self._dir = tempfile.TemporaryDirectory(prefix="wbmo_python_test_")
        return self._dir.name

    def __exit__(self, *exc):
        self._dir.cleanup()
