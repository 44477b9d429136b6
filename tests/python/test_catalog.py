"""A catalog (spec/catalog.md) through the module: mocapdb.open and mocapdb.open_catalog give a
Database over 4 shards that answers every read as the whole database does: keys, motions and
their views, query, select, match, features, sample. And it refuses what a catalog refuses."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import mocapdb


def _cli(*args):
    return subprocess.run([os.environ["MOCAPDB_BIN"], *map(str, args)], check=True,
                          capture_output=True, text=True)


@pytest.fixture(scope="module")
def library(tmp_path_factory, corpus):
    """(whole database, catalog of its 4 shards by hash): the corpus with features, annotated."""
    directory = tmp_path_factory.mktemp("catalog")
    whole = directory / "whole.mocap"
    with mocapdb.open(whole, writable=True) as db:
        mocapdb.import_bvh(db, [corpus])
        mocapdb.annotate(db, corpus)
    _cli("shard", whole, "--into", "4", "--by", "hash", directory / "shards")
    return whole, directory / "shards" / "catalog.mocapdb-catalog"


def hits(db, expr):
    return [(h.key, h.start_ms, h.end_ms, h.start_frame, h.end_frame,
             [(p.channel, p.value, p.start_ms, p.end_ms) for p in h.phases])
            for h in db.query(expr)]


def report(r):
    return ([(c.key, c.start_frame, c.end_frame, c.distance, c.iteration) for c in r.choices],
            r.iterations, r.abandoned, r.skipped)


def matches(result):
    return [(m.key, m.frame, m.cost, m.segment) for m in result]


def test_open_gives_a_catalog_the_same_read_interface(library, corpus_keys):
    whole_path, catalog_path = library
    with mocapdb.open(whole_path) as whole, mocapdb.open(catalog_path) as catalog:
        assert catalog.shards == [f"shard-00{i}.mocapdb" for i in range(4)]
        assert whole.shards == []
        assert not catalog.writable
        assert catalog.keys() == whole.keys() == corpus_keys
        assert list(catalog) == list(whole) and len(catalog) == len(whole)
        assert corpus_keys[0] in catalog and "nope" not in catalog and 3 not in catalog
        assert catalog.get("nope") is None
        for key in corpus_keys:
            motion, expected = catalog[key], whole[key]
            assert (motion.frame_count, motion.layout) == (expected.frame_count, expected.layout)
            np.testing.assert_array_equal(motion.rotations, expected.rotations)
            np.testing.assert_array_equal(motion.root, expected.root)
            np.testing.assert_array_equal(motion.joint_rotations(2), expected.joint_rotations(2))
            np.testing.assert_array_equal(catalog.features(key, normalised=True),
                                          whole.features(key, normalised=True))
            np.testing.assert_array_equal(catalog.sample(key, 0.37), whole.sample(key, 0.37))
        assert catalog.stats()["motion_count"] == whole.stats()["motion_count"]
        assert catalog.check() == []
        assert catalog.channels() == whole.channels()
        assert catalog.phases(corpus_keys[1]) == whole.phases(corpus_keys[1])
        assert catalog.feature_names() == whole.feature_names()


def test_a_catalog_answers_queries_selections_and_matches_as_the_whole_database(library,
                                                                               corpus_keys):
    whole_path, catalog_path = library
    with mocapdb.open(whole_path) as whole, mocapdb.open_catalog(catalog_path) as catalog:
        for expr in ["ForwardD", "Dribble=ForwardD & Hand=Rhand", "StillD | BackwardD"]:
            assert hits(catalog, expr) == hits(whole, expr), expr
        lazy = [(h.key, h.start_ms) for h in catalog.query("ForwardD", lazy=True)]
        assert lazy == [(h.key, h.start_ms) for h in whole.query("ForwardD")]
        for pick in [{"pick": "first", "threshold": 40.0}, {"pick": "best"}, {"k": 3}]:
            assert (report(catalog.select(corpus_keys[0], "ForwardD", **pick))
                    == report(whole.select(corpus_keys[0], "ForwardD", **pick))), pick
        for query in [None, "Dribble=ForwardD"]:
            after = (corpus_keys[2], 120)
            assert (matches(catalog.match(after=after, k=8, query=query))
                    == matches(whole.match(after=after, k=8, query=query))), query


def test_open_catalog_refuses_what_a_catalog_refuses(library, tmp_path):
    whole_path, catalog_path = library
    with pytest.raises(mocapdb.Error, match="not a catalog"):
        mocapdb.open_catalog(whole_path)
    with pytest.raises(mocapdb.Error, match="a catalog opens read-only"):
        mocapdb.open(catalog_path, writable=True)
    duplicated = tmp_path / "twice.catalog"
    duplicated.write_text(f"mocapdb-catalog 1\n{whole_path}\n{catalog_path.parent}/shard-000.mocapdb\n")
    with pytest.raises(mocapdb.Error, match=r"twice.catalog: key '.*' is in both .*line 2.*line 3"):
        mocapdb.open(duplicated)
    missing = tmp_path / "missing.catalog"
    missing.write_text("mocapdb-catalog 1\nnowhere.mocapdb\n")
    with pytest.raises(mocapdb.Error, match="missing.catalog:2: "):
        mocapdb.open(missing)
    with mocapdb.open(catalog_path) as catalog:
        with pytest.raises(mocapdb.Error, match="open it again"):
            catalog.refresh()
        with pytest.raises(mocapdb.Error, match="read-only"):
            mocapdb.import_bvh(catalog, [pathlib.Path(whole_path)])


@pytest.mark.parametrize("query", [None, "Dribble=ForwardD"])
def test_training_windows_over_a_catalog_equal_the_whole_databases(library, query):
    torch = pytest.importorskip("torch")
    from mocapdb.torch import WindowDataset
    whole, catalog = library
    fields = ("rotations", "root", "positions", "features")
    over_whole = WindowDataset(str(whole), window=16, stride=8, fields=fields, query=query)
    over_shards = WindowDataset(str(catalog), window=16, stride=8, fields=fields, query=query)
    assert len(over_whole) == len(over_shards) > 0
    for index in range(len(over_whole)):
        a, b = over_whole[index], over_shards[index]
        assert over_whole.location(index) == over_shards.location(index)
        for field in fields:  # features have NaN rows where a frame is incomplete
            assert torch.equal(a[field].nan_to_num(nan=7.0), b[field].nan_to_num(nan=7.0)), \
                (index, field)
            assert torch.equal(a[field].isnan(), b[field].isnan()), (index, field)
