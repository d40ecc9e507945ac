"""A real grainstormd for the tests: $GRAINSTORMD, else the release build's."""

import os
import subprocess
import sys
import tempfile
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))


@pytest.fixture
def daemon():
    """Starts grainstormd on a free port with its own store; yields HOST:PORT; SIGTERM at the end
    (which must exit 0)."""
    binary = os.environ.get("GRAINSTORMD", os.path.join(ROOT, "build/release/server/grainstormd"))
    with tempfile.TemporaryDirectory() as data:
        out_path = os.path.join(data, "stdout")
        with open(out_path, "w") as out, open(os.path.join(data, "stderr"), "w") as err:
            proc = subprocess.Popen([binary, "--port", "0", "--data", os.path.join(data, "store"),
                                     "--workers", "1"], stdout=out, stderr=err)
        address = None
        deadline = time.monotonic() + 60
        while address is None:
            assert proc.poll() is None, "grainstormd exited at start"
            assert time.monotonic() < deadline, "grainstormd did not start"
            with open(out_path) as out:
                for line in out:
                    if line.startswith("grainstormd listening on"):
                        address = line.split()[-1]
            time.sleep(0.02)
        yield address
        proc.terminate()
        assert proc.wait(timeout=60) == 0
