"""Fixtures for the Python tests: a generated corpus (the `mocapdb generate` command) imported
through the binding, an all-varying motion for the strided view, and the shared data when
present. Run by ctest (tests/CMakeLists.txt), which sets PYTHONPATH to the build's python/
folder, MOCAPDB_BIN to the mocapdb command and MOCAPDB_SHARED_DATA to the shared data."""

import os
import pathlib
import subprocess
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).parent))

import mocapdb  # noqa: E402
from bvh_text import chain_bvh  # noqa: E402

LAYOUTS = ["full", "frame:64", "joint", "joint-frame:64", "full+zstd"]


def _cli() -> str:
    path = os.environ.get("MOCAPDB_BIN")
    if not path:
        pytest.fail("MOCAPDB_BIN is not set: run these tests through ctest")
    return path


@pytest.fixture(scope="session")
def corpus(tmp_path_factory) -> pathlib.Path:
    """Four generated motions of 300 frames (BVH + ELAN), seed 3."""
    directory = tmp_path_factory.mktemp("corpus")
    subprocess.run([_cli(), "generate", str(directory), "--motions", "4", "--frames", "300",
                    "--seed", "3"], check=True, capture_output=True)
    return directory


@pytest.fixture(scope="session")
def chain_file(tmp_path_factory) -> pathlib.Path:
    """An 8-joint, 500-frame motion in which every joint moves."""
    path = tmp_path_factory.mktemp("chain") / "chain.bvh"
    path.write_text(chain_bvh(8, 500))
    return path


def _build(directory: pathlib.Path, corpus: pathlib.Path, chain: pathlib.Path, layout: str):
    mode, _, compress = layout.partition("+")
    path = directory / f"{layout.replace(':', '_').replace('+', '_')}.mocap"
    with mocapdb.open(path, writable=True) as db:
        mocapdb.import_bvh(db, [corpus, chain], layout=mode, compress=compress or "none")
        mocapdb.annotate(db, corpus)
    return path


@pytest.fixture(scope="session", params=LAYOUTS)
def layout_db(request, tmp_path_factory, corpus, chain_file):
    """(layout, path) of the corpus plus the chain motion stored in each layout."""
    directory = tmp_path_factory.mktemp("layouts")
    return request.param, _build(directory, corpus, chain_file, request.param)


@pytest.fixture(scope="session")
def db_path(tmp_path_factory, corpus, chain_file) -> pathlib.Path:
    """The corpus and the chain motion, FullAccess, uncompressed, annotated."""
    return _build(tmp_path_factory.mktemp("full"), corpus, chain_file, "full")


@pytest.fixture()
def db(db_path):
    database = mocapdb.open(db_path)
    yield database
    database.close()


@pytest.fixture(scope="session")
def corpus_keys(corpus) -> list:
    return sorted(p.stem for p in corpus.glob("*.bvh"))


def shared_data() -> pathlib.Path:
    """MOCAPDB_DATA if set, else the build's MOCAPDB_SHARED_DATA (as the gtest suites do)."""
    return pathlib.Path(os.environ.get("MOCAPDB_DATA") or os.environ.get("MOCAPDB_SHARED_DATA") or
                        pathlib.Path(__file__).parents[3] / "shared" / "data")
