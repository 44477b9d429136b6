"""mocapdb.torch.WindowDataset across processes: what a pickle carries, DataLoader worker
processes started by 'fork' and by 'spawn' (each opens its own handle), DistributedSampler ranks
partitioning the windows, and a source changed under a dataset. Skipped without torch."""

import os
import pickle
import shutil

import numpy as np
import pytest

torch = pytest.importorskip("torch")
from torch.utils.data import DataLoader, DistributedSampler  # noqa: E402
from torch.utils.data import get_worker_info  # noqa: E402

import mocapdb  # noqa: E402
from mocapdb.torch import WindowDataset, collate  # noqa: E402

FIELDS = ("rotations", "root", "positions")


@pytest.fixture(scope="module")
def corpus_db(tmp_path_factory, corpus) -> str:
    path = tmp_path_factory.mktemp("loading") / "corpus.mocap"
    with mocapdb.open(path, writable=True) as db:
        mocapdb.import_bvh(db, corpus, features=False)
    return str(path)


def collate_in_worker(windows):
    """collate, and which process opened the dataset's handle and which one collated (at module
    level, so that a 'spawn' worker can unpickle it)."""
    dataset = get_worker_info().dataset
    return collate(windows), dataset._opened_in, os.getpid()


def test_a_pickle_carries_the_source_and_parameters_only(corpus_db):
    dataset = WindowDataset(corpus_db, window=20, stride=9, fields=FIELDS, query=None)
    assert dataset.__getstate__() == {"source": corpus_db, "window": 20, "stride": 9,
                                      "fields": FIELDS, "query": None, "views": False,
                                      "length": len(dataset)}
    copy = pickle.loads(pickle.dumps(dataset))
    assert copy._database is None and copy._index is None, "opened on first use"
    assert len(copy) == len(dataset)
    for index in (0, len(dataset) // 2, len(dataset) - 1):
        for field in FIELDS:
            np.testing.assert_array_equal(copy[index][field].numpy(), dataset[index][field].numpy())
    assert copy.database is not dataset.database


@pytest.mark.parametrize("start_method", ["fork", "spawn"])
def test_worker_processes_open_their_own_handle_and_give_every_window(corpus_db, start_method):
    dataset = WindowDataset(corpus_db, window=32, stride=13, fields=FIELDS)
    loader = DataLoader(dataset, batch_size=7, num_workers=2, collate_fn=collate_in_worker,
                        multiprocessing_context=start_method)
    collated_by = set()
    seen = 0
    for batch, opened_in, collated_in in loader:
        assert opened_in == collated_in != os.getpid()
        collated_by.add(collated_in)
        expected = collate([dataset[i] for i in range(seen, seen + len(batch["start"]))])
        for field in expected:
            np.testing.assert_array_equal(batch[field].numpy(), expected[field].numpy())
        seen += len(batch["start"])
    assert seen == len(dataset)
    assert len(collated_by) == 2, "both workers made batches"


def test_distributed_sampler_ranks_partition_the_windows(corpus_db):
    dataset = WindowDataset(corpus_db, window=16, stride=7, fields="root")
    ranks = 3
    assert len(dataset) % ranks != 0, "uneven, so drop_last matters"
    windows_of = []
    for rank in range(ranks):
        sampler = DistributedSampler(dataset, num_replicas=ranks, rank=rank, shuffle=True,
                                     seed=11, drop_last=True)
        sampler.set_epoch(2)
        loader = DataLoader(dataset, batch_size=5, sampler=sampler, collate_fn=collate)
        windows = [(int(m), int(s)) for batch in loader
                   for m, s in zip(batch["motion"], batch["start"])]
        assert len(windows) == len(dataset) // ranks
        windows_of.append(set(windows))
    everything = {(dataset.keys.index(key), start)
                  for key, start in map(dataset.location, range(len(dataset)))}
    union = set().union(*windows_of)
    assert sum(map(len, windows_of)) == len(union), "no window on two ranks"
    assert union <= everything and len(everything - union) == len(dataset) % ranks
    padded = [set(DistributedSampler(dataset, num_replicas=ranks, rank=rank, shuffle=True,
                                     seed=11)) for rank in range(ranks)]
    assert set().union(*padded) == set(range(len(dataset))), "without drop_last: every window"


def test_a_worker_on_a_changed_source_says_so(tmp_path, corpus_db, chain_file):
    path = tmp_path / "changing.mocap"
    shutil.copy(corpus_db, path)
    dataset = WindowDataset(path, window=32, stride=32)
    with mocapdb.open(path, writable=True) as db:
        mocapdb.import_bvh(db, chain_file, features=False)
    copy = pickle.loads(pickle.dumps(dataset))
    with pytest.raises(RuntimeError, match=f"{path}: changed since the dataset was made: "
                       f"{len(dataset)} windows then, {len(dataset) + 15} now"):
        copy[0]
