"""CMU subject 6 (the shared data) through the binding: import, annotate, query, select, read.
Skipped with a message when ../shared/data is absent."""

import numpy as np
import pytest

import mocapdb
from conftest import shared_data

SUBJECT = shared_data() / "bvh" / "cmu-iclone" / "006"
ANNOTATIONS = shared_data() / "annotations" / "cmu06" / "eaf"


@pytest.fixture(scope="module")
def cmu_db(tmp_path_factory):
    if not SUBJECT.is_dir() or not ANNOTATIONS.is_dir():
        pytest.skip(f"shared data absent ({SUBJECT}, {ANNOTATIONS})")
    path = tmp_path_factory.mktemp("cmu") / "cmu06.mocap"
    with mocapdb.open(path, writable=True) as db:
        mocapdb.import_bvh(db, SUBJECT)
        mocapdb.annotate(db, ANNOTATIONS)
    return path


def test_subject_6_reads_back_as_parsed(cmu_db):
    files = sorted(SUBJECT.glob("*.bvh"))
    with mocapdb.open(cmu_db) as db:
        assert db.keys() == [f.stem for f in files]
        parsed = mocapdb.read_bvh(files[1])
        motion = db[files[1].stem]
        assert motion.frame_count == parsed.frame_count
        assert motion.skeleton.names == parsed.skeleton.names
        np.testing.assert_array_equal(motion.rotations, parsed.rotations)
        np.testing.assert_array_equal(motion.root, parsed.root)
        for joint in (0, motion.joint_count - 1):
            np.testing.assert_array_equal(motion.joint_rotations(joint), parsed.rotations[:, joint])


def test_subject_6_query_and_select(cmu_db):
    with mocapdb.open(cmu_db) as db:
        hits = db.query("Dribble=ForwardD & Hand=Rhand")
        assert hits and all(h.key.startswith("006_") and h.start_frame is not None for h in hits)
        report = db.select("006_01", "Dribble=ForwardD & Hand=Rhand", pick="best", fetch=False)
        assert report.choices and report.iterations == len(hits)
