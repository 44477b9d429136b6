"""Arrays that view the map keep the committed state they read (issue 14): a reader that
refreshes many times while another process replaces and compacts the file keeps every old
array right, and the old file's mapping goes once no array, Motion or database state holds it."""

import gc
import os
import subprocess

import numpy as np

import mocapdb
from bvh_text import chain_bvh


def mappings_of(path):
    """The lines of /proc/self/maps that map `path` (or the file a compaction renamed over it)."""
    name = str(path)
    return [line for line in open("/proc/self/maps").read().splitlines()
            if line.endswith(name) or line.endswith(name + " (deleted)")]


def test_view_stays_right_while_the_database_refreshes_many_times(tmp_path, chain_file):
    path = tmp_path / "refreshed.mocap"
    with mocapdb.open(path, writable=True) as writer:
        mocapdb.import_bvh(writer, [chain_file], layout="full")
    reader = mocapdb.open(path)
    motion = reader["chain"]
    assert motion.rotations_is_view
    rotations = motion.rotations
    joint = motion.joint_rotations(3)
    expected = motion.get()
    assert expected.shape == (500, 8, 4)
    del motion

    replacement = tmp_path / "chain.bvh"
    for round_ in range(6):
        # Another chain under the same key, then a compaction: a new file renamed over the path.
        replacement.write_text(chain_bvh(8, 300 + 10 * round_))
        with mocapdb.open(path, writable=True) as writer:
            mocapdb.import_bvh(writer, [replacement], layout="full", replace=True)
        subprocess.run([os.environ["MOCAPDB_BIN"], "compact", str(path)], check=True,
                       capture_output=True)
        for _ in range(500):
            reader.refresh()
        assert len(reader["chain"]) == 300 + 10 * round_
        np.testing.assert_array_equal(rotations, expected)
        np.testing.assert_array_equal(joint, expected[:, 3, :])
        # The first file (held by the arrays) and the current one; never one per compaction.
        assert len(mappings_of(path)) <= 2, mappings_of(path)

    del rotations, joint
    gc.collect()
    reader.refresh()
    assert len(mappings_of(path)) == 1, mappings_of(path)
    assert not any(line.endswith("(deleted)") for line in mappings_of(path))
    reader.close()
