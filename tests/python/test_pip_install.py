"""`pip install --no-build-isolation .` (pyproject.toml, python/build_backend/): offline, with
Debian's packages, into a venv that sees the system's numpy; the module, its stub and its
pure-Python submodule mocapdb.torch installed, its __version__ the command's. The backend builds
in the ctest build tree (MOCAPDB_BUILD_DIR), where the module is already built, so this test does
not compile the project again."""

import os
import pathlib
import subprocess
import sys


def test_pip_installs_the_module_and_its_stub(tmp_path):
    source = pathlib.Path(os.environ["MOCAPDB_SOURCE_DIR"])
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    python = venv / "bin" / "python"
    environment = dict(os.environ, MOCAPDB_BUILD_DIR=os.environ["MOCAPDB_BUILD_DIR"])
    environment.pop("PYTHONPATH", None)  # the installed module, not the build tree's
    install = subprocess.run(
        [str(python), "-m", "pip", "install", "--no-build-isolation", "--no-index",
         "--no-cache-dir", "--disable-pip-version-check", str(source)],
        env=environment, capture_output=True, text=True, timeout=600)
    assert install.returncode == 0, install.stdout + install.stderr
    shown = subprocess.run(
        [str(python), "-c", "import mocapdb, pathlib; p = pathlib.Path(mocapdb.__file__); "
         "print(mocapdb.__version__, p.parent == pathlib.Path(__import__('sysconfig')"
         ".get_paths()['platlib']), (p.parent / 'mocapdb.pyi').is_file()); "
         "import importlib.util; print(pathlib.Path(importlib.util.find_spec('mocapdb.torch')"
         ".origin) == p.parent / 'mocapdb' / 'torch.py')"],
        env=environment, cwd=tmp_path, capture_output=True, text=True, check=True)
    command = subprocess.run([os.environ["MOCAPDB_BIN"], "--version"], capture_output=True,
                             text=True, check=True)
    version = command.stdout.split()[1]
    assert shown.stdout.split() == [version, "True", "True", "True"], shown.stdout
