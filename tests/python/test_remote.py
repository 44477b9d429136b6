"""mocapdb.open of a URL (spec/remote.md): the file served by `mocapdb serve` (GET /db/NAME with
ranges) reads as the local file does."""

import os
import subprocess

import numpy as np
import pytest

import mocapdb


@pytest.fixture()
def served(db_path):
    """`mocapdb serve DB --port 0` and the URL of the database file it serves."""
    server = subprocess.Popen([os.environ["MOCAPDB_BIN"], "serve", str(db_path), "--port", "0"],
                              stdout=subprocess.PIPE, text=True)
    try:
        line = server.stdout.readline()  # serving DB at http://127.0.0.1:P/
        base = line[line.index("http://"):].strip().rstrip("/")
        yield f"{base}/db/{db_path.name}"
    finally:
        server.terminate()
        server.wait()


def test_a_url_reads_the_same_motions_as_the_file(db_path, served):
    local = mocapdb.open(str(db_path))
    remote = mocapdb.open(served)
    assert remote.keys() == local.keys()
    for key in local.keys():
        a, b = local[key], remote[key]
        assert (b.frame_count, b.joint_count, b.frame_time) == (a.frame_count, a.joint_count,
                                                                a.frame_time)
        assert np.array_equal(np.asarray(b.joint_rotations(0)), np.asarray(a.joint_rotations(0)))


def test_a_url_cannot_be_opened_for_writing(served):
    with pytest.raises(mocapdb.Error) as error:
        mocapdb.open(served, writable=True)
    assert served in str(error.value) and "read-only" in str(error.value)
