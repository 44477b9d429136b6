"""`cmake --install` puts the module where python3 finds it: the install directory rule of
python/CMakeLists.txt, checked by importing from a temporary prefix in a fresh interpreter."""

import os
import pathlib
import subprocess
import sys

import pytest


def test_installed_module_imports(tmp_path, chain_file):
    build = os.environ.get("MOCAPDB_BUILD_DIR")
    relative = os.environ.get("MOCAPDB_PYTHON_INSTALL_DIR")
    if not build or not relative:
        pytest.fail("MOCAPDB_BUILD_DIR / MOCAPDB_PYTHON_INSTALL_DIR unset: run through ctest")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], check=True,
                   capture_output=True)
    site = prefix / relative
    assert (site / "mocapdb.pyi").is_file()
    environment = dict(os.environ, PYTHONPATH=str(site))
    program = ("import mocapdb; print(mocapdb.__file__); "
               f"print(mocapdb.read_bvh({str(chain_file)!r}).frame_count); "
               "import importlib.util; print(importlib.util.find_spec('mocapdb.torch').origin)")
    out = subprocess.run([sys.executable, "-c", program], env=environment, check=True,
                         capture_output=True, text=True, cwd=tmp_path).stdout.split()
    assert pathlib.Path(out[0]).parent == site and out[1] == "500"
    assert out[2] == str(site / "mocapdb" / "torch.py"), "the submodule installed beside it"
