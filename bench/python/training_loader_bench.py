"""Training windows per second through a torch DataLoader (issue 30, "Feed training jobs"):
mocapdb.torch.WindowDataset against the usual loader of the field, one .npy per motion.

  PYTHONPATH=build/python /usr/bin/python3 bench/python/training_loader_bench.py \
      [--data ../shared/data] [--dir DIR --url-base URL]

Workload: windows of 64 frames every 8 frames, fields rotations (64, joints, 4) and root (64, 3),
batches of 64 in a shuffled order (an epoch: `--windows` windows drawn without replacement, the
same for every loader in a round), with 0 and 2 worker processes (persistent, started and warmed
by one epoch before timing; that first epoch, which starts the workers, opens the files and
fills the caches, is reported apart). Sources:

  cmu06: CMU subject 6 (shared data, 100-joint skeleton) imported `--copies` times under key
         prefixes: constant joints, so a window's rotations are a verified copy (Motion.get);
  chain: generated 38-joint motions in which every joint moves: a window is a view of the map.

Loaders, on the same motions and windows (the .npy files hold the database's own arrays):

  mocapdb           WindowDataset on the database file (or on `--url-base`/NAME.mocap);
  npy mmap, once    np.load(mmap_mode='c') of each motion once per process, then sliced;
  npy mmap, each    np.load(mmap_mode='c') for every window, then sliced;
  npy load, each    np.load for every window (reads the whole motion), then sliced.

Every loader's windows become tensors without a copy and are stacked by mocapdb.torch.collate,
so the batch is the one copy (WindowDataset's batched read, __getitems__, writes the windows
into the batch's rows itself, a verified Motion.get for a copied window). An epoch is timed
with time.perf_counter (wall clock: the workers' CPU is not this process's) and with
time.process_time (this process's CPU: with 0 workers all the work, with 2 the receiving of
batches); each round runs every loader once, in turn, so the loaders share the machine's load,
and the report gives medians over rounds, the ratio being each round's windows/s over
`npy mmap, once` with as many workers in the same round. `--dir` keeps the databases there
(serve that folder to give `--url-base`, e.g. with nginx, and put bench/python/delaying_proxy.py
in front of it for added latency); without URL support in mocapdb.open the URL rows say why
they were skipped."""

import argparse
import os
import pathlib
import statistics
import sys
import tempfile
import time

import numpy as np
import torch
from torch.utils.data import DataLoader, Dataset, RandomSampler

import mocapdb
from mocapdb.torch import WindowDataset, collate

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "tests" / "python"))
from bvh_text import chain_bvh  # noqa: E402

WINDOW, STRIDE, BATCH = 64, 8, 64
FIELDS = ("rotations", "root")


class NpyWindows(Dataset):
    """The same windows as a WindowDataset, read from one .npy per motion and field."""

    def __init__(self, directory, keys, locations, how):
        self.directory, self.locations, self.how = directory, locations, how
        self.number_of = {key: number for number, key in enumerate(keys)}
        self.opened = {}

    def __len__(self):
        return len(self.locations)

    def _array(self, key, field):
        path = self.directory / f"{key.replace('/', '__')}.{field}.npy"
        if self.how == "load":
            return np.load(path)
        if self.how == "mmap-each":
            return np.load(path, mmap_mode="c")
        array = self.opened.get(path)
        if array is None:
            array = self.opened[path] = np.load(path, mmap_mode="c")
        return array

    def __getitem__(self, index):
        key, start = self.locations[index]
        item = {field: torch.from_numpy(self._array(key, field)[start:start + WINDOW])
                for field in FIELDS}
        item["motion"] = torch.tensor(self.number_of[key])
        item["start"] = torch.tensor(start)
        return item


def write_npy(database_path, directory):
    directory.mkdir(parents=True, exist_ok=True)
    with mocapdb.open(database_path) as db:
        for key in db.keys():
            name = key.replace("/", "__")
            np.save(directory / f"{name}.rotations.npy", db[key].get())
            np.save(directory / f"{name}.root.npy", db[key].get_root())


def cmu_database(directory, data, copies):
    subject = data / "bvh" / "cmu-iclone" / "006"
    if not any(subject.glob("*.bvh")):
        return None
    path = directory / "cmu06.mocap"
    if not path.exists():
        with mocapdb.open(path, writable=True) as db:
            for copy in range(copies):
                mocapdb.import_bvh(db, subject, features=False, key_prefix=f"c{copy}/")
    return path


def chain_database(directory, motions=24, frames=1200):
    path = directory / "chain.mocap"
    if not path.exists():
        files = []
        for number in range(motions):
            file = directory / f"chain_{number:02d}.bvh"
            file.write_text(chain_bvh(38, frames, seed=number))
            files.append(file)
        with mocapdb.open(path, writable=True) as db:
            mocapdb.import_bvh(db, files, features=False)
    return path


def loader(dataset, workers, generator, samples):
    sampler = RandomSampler(dataset, num_samples=min(samples, len(dataset)), generator=generator)
    return DataLoader(dataset, batch_size=BATCH, sampler=sampler, num_workers=workers,
                      persistent_workers=workers > 0, collate_fn=collate,
                      multiprocessing_context="fork" if workers else None)


def epoch(batches):
    count = 0
    for batch in batches:
        count += len(batch["start"])
    return count


def measure(name, database_path, url_base, directory, rounds, samples):
    reference = WindowDataset(database_path, WINDOW, STRIDE, FIELDS)
    keys = reference.keys
    locations = [reference.location(i) for i in range(len(reference))]
    frames = sum(reference.database[key].frame_count for key in keys)
    joints = reference.database[keys[0]].joint_count
    npy = directory / f"{name}-npy"
    write_npy(database_path, npy)
    generator = torch.Generator()
    sources = {"mocapdb": lambda: WindowDataset(database_path, WINDOW, STRIDE, FIELDS)}
    skipped = {}
    if url_base:
        url = f"{url_base.rstrip('/')}/{database_path.name}"
        try:
            WindowDataset(url, WINDOW, STRIDE, FIELDS)
            sources[f"mocapdb, {url}"] = lambda: WindowDataset(url, WINDOW, STRIDE, FIELDS)
        except Exception as error:  # whatever mocapdb.open says of a URL: the row names it
            skipped[f"mocapdb, {url}"] = f"{type(error).__name__}: {error}"
    for how, label in (("mmap-once", "npy mmap, once"), ("mmap-each", "npy mmap, each"),
                       ("load", "npy load, each")):
        sources[label] = lambda how=how: NpyWindows(npy, keys, locations, how)
    samples = min(samples, len(locations))
    loaders = {(label, workers): loader(make(), workers, generator, samples)
               for label, make in sources.items() for workers in (0, 2)}
    first = {}
    for case, batches in loaders.items():  # starts the workers, opens the files, fills caches
        generator.manual_seed(0)
        start = time.perf_counter()
        assert epoch(batches) == samples
        first[case] = samples / (time.perf_counter() - start)
    rates = {case: [] for case in loaders}
    cpu = {case: [] for case in loaders}
    for round_number in range(1, rounds + 1):
        for case, batches in loaders.items():
            generator.manual_seed(round_number)
            start, start_cpu = time.perf_counter(), time.process_time()
            epoch(batches)
            rates[case].append(samples / (time.perf_counter() - start))
            cpu[case].append((time.process_time() - start_cpu) / samples)
    window_bytes = WINDOW * (joints * 16 + 12)
    print(f"\n{name}: {len(keys)} motions, {frames:,} frames, {joints} joints; "
          f"{len(locations):,} windows of {WINDOW} frames ({window_bytes / 1e3:.1f} kB) every "
          f"{STRIDE}, {samples:,} an epoch; rotations a view of the map: "
          f"{reference.database[keys[0]].rotations_is_view}\n")
    print("| loader | workers | windows/s | MB/s | x `npy mmap, once` | main process CPU per "
          "window | first epoch, windows/s |")
    print("|---|---|---|---|---|---|---|")
    for (label, workers), values in rates.items():
        base = rates[("npy mmap, once", workers)]
        ratio = statistics.median(v / b for v, b in zip(values, base))
        median = statistics.median(values)
        print(f"| {label} | {workers} | {median:,.0f} | {median * window_bytes / 1e6:,.0f} | "
              f"{ratio:.2f} | {statistics.median(cpu[(label, workers)]) * 1e6:,.1f} us | "
              f"{first[(label, workers)]:,.0f} |")
    for label, reason in skipped.items():
        print(f"| {label} | 0, 2 | skipped: {reason.splitlines()[0]} | | | | |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=pathlib.Path, default=HERE.parents[2] / "shared" / "data")
    parser.add_argument("--dir", type=pathlib.Path, help="where the databases go (kept)")
    parser.add_argument("--url-base", help="the URL of --dir on an HTTP server")
    parser.add_argument("--copies", type=int, default=4, help="copies of CMU subject 6")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--windows", type=int, default=1024, help="windows an epoch")
    args = parser.parse_args()
    if args.url_base and not args.dir:
        parser.error("--url-base needs --dir, the folder it serves")
    torch.set_num_threads(1)
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"torch {torch.__version__}, numpy {np.__version__}, {os.cpu_count()} CPUs, "
          f"load average before: {load}; {args.rounds} rounds, batches of {BATCH}, shuffled")
    started = time.perf_counter()
    with tempfile.TemporaryDirectory(dir="/var/tmp") as scratch:
        directory = args.dir or pathlib.Path(scratch)
        directory.mkdir(parents=True, exist_ok=True)
        cmu = cmu_database(directory, args.data, args.copies)
        if cmu is None:
            print(f"\n(CMU subject 6 absent under {args.data}: cmu06 skipped)")
        else:
            measure("cmu06", cmu, args.url_base, directory, args.rounds, args.windows)
        measure("chain", chain_database(directory), args.url_base, directory, args.rounds,
                args.windows)
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"\nload average after: {load}; {time.perf_counter() - started:.0f} s")


if __name__ == "__main__":
    main()
