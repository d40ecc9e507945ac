"""The package installs with pip from the checkout, offline, and imports from outside it."""

import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_pip_installs_the_checkout_into_a_fresh_environment(tmp_path):
    source = tmp_path / "source"
    shutil.copytree(os.path.join(ROOT, "python"), source, ignore=shutil.ignore_patterns("tests"))
    env = tmp_path / "env"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(env)], check=True)
    pip = [str(env / "bin" / "python"), "-m", "pip", "install", "--no-build-isolation",
           "--no-index", "--quiet", str(source)]
    subprocess.run(pip, check=True)
    probe = "import grainstorm; print(grainstorm.__file__); print(grainstorm.Client.__name__)"
    out = subprocess.run([str(env / "bin" / "python"), "-c", probe], check=True, cwd=tmp_path,
                         capture_output=True, text=True).stdout.split()
    assert out[0].startswith(str(env)) and out[1] == "Client"
