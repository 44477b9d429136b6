"""The PEP 517 build backend of `pip install --no-build-isolation .`: builds the module with the
project's own CMake build and packs it, with its stub and its pure-Python submodules
(python/mocapdb/*.py, as mocapdb/ beside it), into a wheel. No build requirement beyond what
scripts/install-deps installs (CMake, a compiler, pybind11-dev, python3-dev), so it works offline
with Debian's packages.

MOCAPDB_BUILD_DIR picks the CMake build tree (default: build/pip under the source); it is
configured when it has no CMakeCache.txt, and only the mocapdb_python target is built. The
version is the one of CMakeLists.txt's project(), as `mocapdb --version`."""

import base64
import hashlib
import os
import pathlib
import re
import subprocess
import sys
import sysconfig
import zipfile

SOURCE = pathlib.Path(__file__).resolve().parents[2]
NAME = "mocapdb"


def _version() -> str:
    text = (SOURCE / "CMakeLists.txt").read_text()
    match = re.search(r"project\(mocapdb VERSION ([0-9.]+)", text)
    if not match:
        raise RuntimeError("CMakeLists.txt: no project(mocapdb VERSION ...) line")
    return match.group(1)


def _tag() -> str:
    python = f"cp{sys.version_info.major}{sys.version_info.minor}"
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{python}-{python}-{platform}"


def _build_module() -> list:
    build = pathlib.Path(os.environ.get("MOCAPDB_BUILD_DIR") or SOURCE / "build" / "pip")
    if not (build / "CMakeCache.txt").exists():
        subprocess.run(["cmake", "-S", str(SOURCE), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                        "-DMOCAPDB_BUILD_BENCH=OFF", f"-DPython_EXECUTABLE={sys.executable}"],
                       check=True, stdout=sys.stderr)
    subprocess.run(["cmake", "--build", str(build), "--target", "mocapdb_python",
                    "-j", str(os.cpu_count() or 1)], check=True, stdout=sys.stderr)
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    module = build / "python" / f"{NAME}{suffix}"
    if not module.exists():
        raise RuntimeError(f"{module}: not built (was the tree configured for another python?)")
    return [module, build / "python" / f"{NAME}.pyi"]


def _submodules() -> dict:
    """The pure-Python submodules (mocapdb.torch), from the source: {name in the wheel: path}."""
    return {f"{NAME}/{path.name}": path for path in sorted((SOURCE / "python" / NAME).glob("*.py"))}


def _record_line(name: str, data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def _metadata(version: str) -> str:
    return (f"Metadata-Version: 2.1\nName: {NAME}\nVersion: {version}\n"
            "Summary: A memory-mapped motion-capture database (PhaseQuery, DTW selection)\n"
            "Requires-Python: >=3.9\nRequires-Dist: numpy\n")


def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    info = pathlib.Path(metadata_directory) / f"{NAME}-{_version()}.dist-info"
    info.mkdir(parents=True, exist_ok=True)
    (info / "METADATA").write_text(_metadata(_version()))
    return info.name


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    version, tag = _version(), _tag()
    files = {path.name: path.read_bytes() for path in _build_module()}
    files.update({name: path.read_bytes() for name, path in _submodules().items()})
    info = f"{NAME}-{version}.dist-info"
    files[f"{info}/METADATA"] = _metadata(version).encode()
    files[f"{info}/WHEEL"] = (f"Wheel-Version: 1.0\nGenerator: mocapdb_build\n"
                              f"Root-Is-Purelib: false\nTag: {tag}\n").encode()
    record = [_record_line(name, data) for name, data in files.items()] + [f"{info}/RECORD,,"]
    files[f"{info}/RECORD"] = ("\n".join(record) + "\n").encode()
    wheel = f"{NAME}-{version}-{tag}.whl"
    with zipfile.ZipFile(pathlib.Path(wheel_directory) / wheel, "w", zipfile.ZIP_DEFLATED) as out:
        for name, data in files.items():
            out.writestr(name, data)
    return wheel
