"""mocapdb.torch: a PyTorch map-style dataset of fixed-length windows of stored motions
(spec/python.md, "Training windows").

    import torch.utils.data
    from mocapdb.torch import WindowDataset, collate

    dataset = WindowDataset("library.mocap", window=64, stride=16,
                            fields=("rotations", "root"), query="gait = walk")
    loader = torch.utils.data.DataLoader(dataset, batch_size=32, shuffle=True,
                                         num_workers=2, collate_fn=collate)

A window is W consecutive frames of one motion; the windows of a motion (or of each hit of the
query) start every S frames, the last one ending at or before the motion's (hit's) end. The
dataset names its source by the string `mocapdb.open` accepts and opens it on first use in each
process: pickled for a worker process it carries the source and its parameters only.

It reads the source through the Python Database interface only: `mocapdb.open(source)`,
`Database.keys()`, `Database[key]`, `Database.query(expr, as_array=True)` and
`Database.features(key)`; of a Motion, `frame_count`, `rotations`, `rotations_is_view`,
`get(frames=)`, `root`, `get_root(frames=)` and `positions(frames=)`."""

import collections
import math
import operator
import os
from typing import Dict, Optional, Sequence, Tuple

import numpy as np
import torch
import torch.utils.data

import mocapdb

FIELDS = ("rotations", "root", "positions", "features")

# Per process: a motion's whole stored features are read at once (Database.features), so the
# last few motions' are kept for the next windows of the same motion.
_FEATURE_CACHE_MOTIONS = 16
# Per process: whether a motion's root is a view of the map, decided once per key.
_ROOT_VIEW_CACHE_KEYS = 65536


class _WindowIndex:
    """The windows of a source: segments (a motion, or a query hit of one) of whole windows, and
    the running count of windows that maps a window number to its segment."""

    def __init__(self, keys, motions, starts, counts, stride):
        self.keys = keys
        self.motions = np.asarray(motions, dtype=np.int64)
        self.starts = np.asarray(starts, dtype=np.int64)
        self.ends = np.cumsum(np.asarray(counts, dtype=np.int64))
        self.stride = stride

    def __len__(self) -> int:
        return int(self.ends[-1]) if len(self.ends) else 0

    def locate(self, window: int) -> Tuple[int, int]:
        """(motion number, first frame) of window number `window` (0 <= window < len)."""
        segment = int(np.searchsorted(self.ends, window, side="right"))
        first_window = int(self.ends[segment - 1]) if segment else 0
        return (int(self.motions[segment]),
                int(self.starts[segment]) + (window - first_window) * self.stride)


def _windows_in(frames: int, window: int, stride: int) -> int:
    return (frames - window) // stride + 1 if frames >= window else 0


class WindowDataset(torch.utils.data.Dataset):
    """Windows of `window` frames every `stride` frames over every motion of `source`, or only
    inside the hits of the PhaseQuery `query`. Item i is a dict of tensors: the `fields` chosen,

      rotations (W, joints, 4) float32, w x y z unit quaternions;
      root      (W, 3) float32, the root's position channels (zeros without them);
      positions (W, joints, 3) float32, world joint positions (forward kinematics);
      features  (W, dimensions) float32, the stored pose features (NaN rows where incomplete);

    and `motion` (the index into `keys`) and `start` (the first frame), int64 scalars.

    rotations and root view the map where the motion's layout allows (Motion.rotations_is_view;
    a root with one uncompressed frame block): such tensors share the database's read-only
    mapping and MUST NOT be written (torch has no read-only tensors; writing one faults).
    `collate` stacks windows into new, writable batch tensors.

    Raises ValueError naming the source for a window or stride below 1, an unknown field, a
    window longer than every motion (or hit), or a query with no hits; the module's
    InvalidArgumentError (a ValueError) naming the source for a query that does not parse."""

    def __init__(self, source, window: int, stride: int = 1,
                 fields: Sequence[str] = ("rotations",), query: Optional[str] = None):
        self.source = os.fspath(source)
        self.window = _positive(self.source, "window", window)
        self.stride = _positive(self.source, "stride", stride)
        if isinstance(fields, str):
            fields = (fields,)
        self.fields = tuple(fields)
        unknown = [field for field in self.fields if field not in FIELDS]
        if unknown or not self.fields:
            raise ValueError(f"{self.source}: fields {list(self.fields)!r}: choose one or more "
                             f"of {', '.join(FIELDS)}")
        self.query = query
        self._reset_process_state()
        self._length = len(self._windows())

    def __getstate__(self) -> dict:
        return {"source": self.source, "window": self.window, "stride": self.stride,
                "fields": self.fields, "query": self.query, "length": self._length}

    def __setstate__(self, state: dict) -> None:
        self.source, self.window, self.stride = state["source"], state["window"], state["stride"]
        self.fields, self.query, self._length = state["fields"], state["query"], state["length"]
        self._reset_process_state()

    def __len__(self) -> int:
        return self._length

    @property
    def database(self) -> "mocapdb.Database":
        """This process's handle on the source, opened on first use (again after a fork)."""
        if self._database is None or self._opened_in != os.getpid():
            self._reset_process_state()
            self._database = mocapdb.open(self.source)
            self._opened_in = os.getpid()
        return self._database

    @property
    def keys(self) -> list:
        """The source's keys; an item's `motion` indexes this list."""
        return self._windows().keys

    def location(self, index: int) -> Tuple[str, int]:
        """(key, first frame) of window `index`."""
        motion, start = self._windows().locate(self._checked(index))
        return self._windows().keys[motion], start

    def __getitem__(self, index: int) -> Dict[str, torch.Tensor]:
        index = self._checked(index)
        windows = self._windows()
        motion_number, start = windows.locate(index)
        key = windows.keys[motion_number]
        frames = slice(start, start + self.window)
        try:
            motion = self.database[key]
            item = {field: _tensor(self._read(field, key, motion, frames))
                    for field in self.fields}
        except mocapdb.Error as error:
            raise type(error)(f"{self.source}: window {index} ({key} frames {start} to "
                              f"{start + self.window - 1}): {error}") from error
        item["motion"] = torch.tensor(motion_number, dtype=torch.int64)
        item["start"] = torch.tensor(start, dtype=torch.int64)
        return item

    def _read(self, field: str, key: str, motion, frames: slice) -> np.ndarray:
        if field == "rotations":
            return motion.rotations[frames] if motion.rotations_is_view else motion.get(frames)
        if field == "root":
            return motion.root[frames] if self._root_is_view(key, motion) else \
                motion.get_root(frames)
        if field == "positions":
            return motion.positions(frames)
        features = self._features.get(key)
        if features is None:
            features = self.database.features(key)
            self._features[key] = features
            if len(self._features) > _FEATURE_CACHE_MOTIONS:
                self._features.popitem(last=False)
        else:
            self._features.move_to_end(key)
        return features[frames]

    def _root_is_view(self, key: str, motion) -> bool:
        # Motion.root is a view or a copy of every frame; a copy per window would cost the
        # motion's length, so Motion.root is asked once per key and get_root reads the others.
        is_view = self._root_views.get(key)
        if is_view is None:
            if len(self._root_views) >= _ROOT_VIEW_CACHE_KEYS:
                self._root_views.clear()
            is_view = self._root_views[key] = motion.root.base is not None
        return is_view

    def _checked(self, index) -> int:
        index = operator.index(index)
        if index < 0:
            index += self._length
        if not 0 <= index < self._length:
            raise IndexError(f"{self.source}: window {index} of {self._length}")
        return index

    def _reset_process_state(self) -> None:
        self._database = None
        self._opened_in = None
        self._index = None
        self._features = collections.OrderedDict()
        self._root_views = {}

    def _windows(self) -> _WindowIndex:
        database = self.database
        if self._index is None:
            index = self._build_index(database)
            if hasattr(self, "_length") and len(index) != self._length:
                raise RuntimeError(f"{self.source}: changed since the dataset was made: "
                                   f"{self._length} windows then, {len(index)} now")
            self._index = index
        return self._index

    def _build_index(self, database) -> _WindowIndex:
        keys = database.keys()
        if self.query is None:
            segments = [(number, 0, database[key].frame_count) for number, key in enumerate(keys)]
            what = f"motion of {len(keys)}"
        else:
            segments = self._hit_segments(database, keys)
            what = f"hit of the {len(segments)} of query {self.query!r}"
        counts = [_windows_in(end - start, self.window, self.stride)
                  for _, start, end in segments]
        if not any(counts):
            if not segments:
                raise ValueError(f"{self.source}: no windows: " +
                                 ("no motions" if self.query is None else
                                  f"query {self.query!r} has no hits with frames"))
            longest = max(end - start for _, start, end in segments)
            raise ValueError(f"{self.source}: window of {self.window} frames is longer than "
                             f"every {what} (the longest has {longest} frames)")
        return _WindowIndex(keys, [m for m, _, _ in segments], [s for _, s, _ in segments],
                            counts, self.stride)

    def _hit_segments(self, database, keys):
        try:
            hits = database.query(self.query, as_array=True)
        except mocapdb.Error as error:
            raise type(error)(f"{self.source}: query {self.query!r}: {error}") from error
        number_of = {key: number for number, key in enumerate(keys)}
        # start_frame is -1 for a hit in a motion without raw data: it has no frames to window.
        return [(number_of[str(hit["key"])], int(hit["start_frame"]), int(hit["end_frame"]))
                for hit in hits if hit["start_frame"] >= 0]


class _ReadOnlyBytes:
    """A read-only array presented as writable to torch.from_numpy. Torch has no read-only
    tensors: given a read-only array it warns once per process, which would spend the one
    warning the caller's own code may need. The window's contract says instead that its tensors
    are not written. Holds the array, so the tensor keeps the mapping alive."""

    def __init__(self, array: np.ndarray):
        interface = dict(array.__array_interface__)
        interface["data"] = (interface["data"][0], False)
        self.__array_interface__ = interface
        self.array = array


def _tensor(array: np.ndarray) -> torch.Tensor:
    if not array.flags.writeable:
        array = np.asarray(_ReadOnlyBytes(array))
    return torch.from_numpy(array)


def _positive(source: str, name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{source}: {name} {value!r}: expected a whole number of frames >= 1")
    return int(value)


def collate(windows: Sequence[Dict[str, torch.Tensor]]) -> Dict[str, torch.Tensor]:
    """Stacks windows (WindowDataset items) into a batch: one copy per field, into new writable
    tensors (B, ...). In a DataLoader worker the batch is made in shared memory, so it reaches
    the main process without another copy (as torch's default_collate does). Windows of
    different shapes (motions of different skeletons) are a ValueError naming two of them."""
    if not windows:
        raise ValueError("collate: no windows")
    batch = {}
    for name, first in windows[0].items():
        parts = [window[name] for window in windows]
        for number, part in enumerate(parts):
            if part.shape != first.shape:
                raise ValueError(
                    f"collate: {name} of window {number} (motion {int(windows[number]['motion'])}"
                    f") has shape {tuple(part.shape)}, of window 0 (motion "
                    f"{int(windows[0]['motion'])}) {tuple(first.shape)}")
        batch[name] = torch.stack(parts, out=_batch_tensor(first, len(parts)))
    return batch


def _batch_tensor(first: torch.Tensor, count: int) -> torch.Tensor:
    shape = (count, *first.shape)
    if torch.utils.data.get_worker_info() is None:
        return torch.empty(shape, dtype=first.dtype)
    storage = first.storage()._new_shared(math.prod(shape))
    return first.new(storage).view(shape)
