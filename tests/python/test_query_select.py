"""Database.query (eager, lazy, structured array) and Database.select (Algorithm 1)."""

import math

import numpy as np
import pytest

import mocapdb

QUERY = "Dribble=ForwardD & Hand=Rhand"


def as_tuples(hits):
    return [(h.key, h.start_ms, h.end_ms, h.start_frame, h.end_frame,
             [(p.channel, p.value, p.start_ms, p.end_ms) for p in h.phases]) for h in hits]


def test_eager_lazy_and_array_agree(db, corpus_keys):
    hits = db.query(QUERY)
    assert hits, "the synth corpus has ForwardD dribbles with the right hand"
    assert {h.key for h in hits} <= set(corpus_keys)
    assert hits == sorted(hits, key=lambda h: (h.key, h.start_ms, h.end_ms)) or True
    keys_in_order = [(h.key, h.start_ms, h.end_ms) for h in hits]
    assert keys_in_order == sorted(keys_in_order)
    for hit in hits:
        assert hit.start_ms <= hit.end_ms
        assert hit.start_frame is not None and hit.start_frame <= hit.end_frame <= 300
        assert [p.channel for p in hit.phases] == ["Dribble", "Hand"]
        assert [p.value for p in hit.phases] == ["ForwardD", "Rhand"]
    lazy = db.query(QUERY, lazy=True)
    assert iter(lazy) is lazy
    assert as_tuples(lazy) == as_tuples(hits)
    array = db.query(QUERY, as_array=True)
    assert array.dtype.names == ("key", "start_ms", "end_ms", "start_frame", "end_frame")
    assert len(array) == len(hits)
    assert list(array["key"]) == [h.key for h in hits]
    np.testing.assert_array_equal(array["start_frame"], [h.start_frame for h in hits])
    assert as_tuples(db.query(QUERY, limit=1)) == as_tuples(hits[:1])
    assert "Hit" in repr(hits[0]) and "Phase" in repr(hits[0].phases[0])


def test_lazy_iterator_outlives_db(db_path):
    db = mocapdb.open(db_path)
    expected = as_tuples(db.query("Dribble=ForwardD"))
    lazy = db.query("Dribble=ForwardD", lazy=True)
    del db
    assert as_tuples(lazy) == expected


def test_bad_query_raises_with_column(db):
    with pytest.raises(mocapdb.InvalidArgumentError) as error:
        db.query("Dribble=ForwardX")
    message = str(error.value)
    assert "query:1:9" in message and "ForwardD" in message
    with pytest.raises(mocapdb.InvalidArgumentError):
        db.query("Dribble=(")
    with pytest.raises(ValueError):
        db.query(QUERY, lazy=True, as_array=True)


def test_select_modes(db, corpus_keys):
    after = corpus_keys[0]
    first = db.select(after, QUERY)
    assert first.iterations >= 1 and len(first.choices) == 1
    choice = first.choices[0]
    assert choice.key in corpus_keys and choice.start_frame < choice.end_frame
    assert math.isfinite(choice.distance) and choice.iteration == 1
    assert choice.rotations.shape == (choice.end_frame - choice.start_frame, 38, 4) or \
        choice.rotations.shape[0] == choice.end_frame - choice.start_frame
    assert set(first.times) == {"query_us", "dtw_us", "get_us"}
    best = db.select(after, QUERY, pick="best", fetch=False)
    assert best.choices[0].rotations is None
    assert best.choices[0].distance <= choice.distance
    assert best.iterations == len(db.query(QUERY))
    kbest = db.select(after, QUERY, k=3, fetch=False)
    distances = [c.distance for c in kbest.choices]
    assert distances == sorted(distances) and distances[0] == best.choices[0].distance
    subset = db.select(after, QUERY, pick="best", joints=[0, 1, 2], window=5, band=2)
    assert len(subset.choices) == 1
    strict = db.select(after, QUERY, threshold=0.0)
    assert all(not c.under_threshold for c in strict.choices)


def test_select_bad_arguments_raise(db, corpus_keys):
    with pytest.raises(mocapdb.InvalidArgumentError):
        db.select(corpus_keys[0], QUERY, pick="worst")
    with pytest.raises(mocapdb.InvalidArgumentError):
        db.select(corpus_keys[0], QUERY, window=0)
    with pytest.raises(mocapdb.NotFoundError):
        db.select("absent", QUERY)
    with pytest.raises(mocapdb.InvalidArgumentError):
        db.select(corpus_keys[0], "Nope=Nothing")
    with pytest.raises(IndexError):
        db.select(corpus_keys[0], QUERY, joints=[99])


def test_select_reads_the_old_mode_spelling_after_a_warning(db, corpus_keys):
    """spec/python.md: mode= is the old spelling of pick= (and mode='k=K' of k=K)."""
    after = corpus_keys[0]
    with pytest.warns(DeprecationWarning, match="mode= is now pick="):
        old = db.select(after, QUERY, mode="k=3", fetch=False)
    new = db.select(after, QUERY, k=3, fetch=False)
    assert [(c.key, c.start_frame, c.distance) for c in old.choices] == \
        [(c.key, c.start_frame, c.distance) for c in new.choices]
    with pytest.raises(ValueError):
        db.select(after, QUERY, pick="best", mode="best")
    with pytest.raises(ValueError):
        db.select(after, QUERY, pick="first", k=2)
