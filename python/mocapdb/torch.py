"""mocapdb.torch: a PyTorch map-style dataset of fixed-length windows of stored motions
(spec/python.md, "Training windows").

    import torch.utils.data
    from mocapdb.torch import WindowDataset, collate

    dataset = WindowDataset("library.mocap", window=64, stride=16,
                            fields=("rotations", "root"), query="Dribble=ForwardD")
    loader = torch.utils.data.DataLoader(dataset, batch_size=32, shuffle=True,
                                         num_workers=2, collate_fn=collate)

A window is W consecutive frames of one motion; the windows of a motion (or of each hit of the
query) start every S frames, the last one ending at or before the motion's (hit's) end. The
dataset names its source by the string `mocapdb.open` accepts and opens it on first use in each
process: pickled for a worker process it carries the source and its parameters only.

It reads the source through the Python Database interface only: `mocapdb.open(source)`,
`Database.keys()`, `Database[key]`, `Database.query(expr, as_array=True)` and
`Database.features(key)`; of a Motion, `frame_count`, `joint_count`, `rotations`,
`rotations_is_view`, `get(frames, out=)`, `root`, `get_root(frames)` and `positions(frames)`."""

import collections
import operator
import os
from typing import Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import torch
import torch.utils.data

import mocapdb
from mocapdb._tensors import batch_tensor, stack, tensor_of, whole_batch
from mocapdb._window_index import WindowIndex, build_window_index

FIELDS = ("rotations", "root", "positions", "features")

# Per process, the motions last read: their Motion objects and their views as tensors.
_READER_CACHE_MOTIONS = 4096
# Per process: a motion's features are read whole (Database.features), so the last few motions'
# are kept for the next windows of the same motion.
_FEATURE_CACHE_MOTIONS = 16

# Counts the forks of this process in the child: a handle opened before a fork is not reused
# after it (reading the count costs less per window than a getpid system call).
_forks = 0


def _count_fork() -> None:
    global _forks
    _forks += 1


os.register_at_fork(after_in_child=_count_fork)


class _MotionReader:
    """One motion's windows: its Motion, and its rotations and root as tensors over all its
    frames where they view the map (slicing a tensor costs less than converting each window's
    array). Deciding whether the root is a view reads Motion.root once: a copy of every frame's
    root (12 bytes a frame) where it is not."""

    __slots__ = ("motion", "rotations", "root")

    def __init__(self, motion):
        self.motion = motion
        self.rotations = tensor_of(motion.rotations) if motion.rotations_is_view else None
        root = motion.root
        self.root = tensor_of(root) if root.base is not None else None

    def views(self, field: str) -> bool:
        """Whether this motion's windows of `field` view the map."""
        return (field == "rotations" and self.rotations is not None) or \
            (field == "root" and self.root is not None)


class WindowDataset(torch.utils.data.Dataset):
    """Windows of `window` frames every `stride` frames over every motion of `source`, or only
    inside the hits of the PhaseQuery `query`. Item i is a dict: the `fields` chosen, as tensors,

      rotations (W, joints, 4) float32, w x y z unit quaternions;
      root      (W, 3) float32, the root's position channels (zeros without them);
      positions (W, joints, 3) float32, world joint positions (forward kinematics);
      features  (W, dimensions) float32, the stored pose features (NaN rows where incomplete);

    and, as ints, `motion` (the index into `keys`) and `start` (the first frame).

    An item's tensors are the caller's: writable copies of the window. With `views=True`,
    rotations and root view the map instead where the motion's layout allows
    (Motion.rotations_is_view; a root with one uncompressed frame block): no copy at all, but
    such tensors share the database's read-only mapping and MUST NOT be written (torch has no
    read-only tensors; writing one faults). A DataLoader's batch (`__getitems__`, `collate`)
    is one new writable tensor per field either way, each window copied into it once.

    Raises ValueError naming the source for a window or stride below 1, an unknown field, a
    window longer than every motion (or hit), or a query with no hits; the module's
    InvalidArgumentError (a ValueError) naming the source for a query that does not parse."""

    def __init__(self, source: Union[str, os.PathLike], window: int, stride: int = 1,
                 fields: Union[str, Sequence[str]] = ("rotations",), query: Optional[str] = None,
                 views: bool = False):
        self.source = os.fspath(source)
        self.views = bool(views)
        self.window = _positive(self.source, "window", window)
        self.stride = _positive(self.source, "stride", stride)
        self.fields = (fields,) if isinstance(fields, str) else tuple(fields)
        if not self.fields or any(field not in FIELDS for field in self.fields):
            raise ValueError(f"{self.source}: fields {list(self.fields)!r}: choose one or more "
                             f"of {', '.join(FIELDS)}")
        self.query = query
        self._reset_process_state()
        self._length = None
        self._length = len(self._windows())

    def __getstate__(self) -> dict:
        return {"source": self.source, "window": self.window, "stride": self.stride,
                "fields": self.fields, "query": self.query, "views": self.views,
                "length": self._length}

    def __setstate__(self, state: dict) -> None:
        self.source, self.window, self.stride = state["source"], state["window"], state["stride"]
        self.fields, self.query, self._length = state["fields"], state["query"], state["length"]
        self.views = state["views"]
        self._reset_process_state()

    def __len__(self) -> int:
        return self._length

    @property
    def database(self) -> "mocapdb.Database":
        """This process's handle on the source, opened on first use (and again after a fork)."""
        if self._database is None or self._opened_after_forks != _forks:
            self._reset_process_state()
            self._database = mocapdb.open(self.source)
            self._opened_in, self._opened_after_forks = os.getpid(), _forks
        return self._database

    @property
    def keys(self) -> list:
        """The source's keys; an item's `motion` indexes this list."""
        return self._windows().keys

    def location(self, index: int) -> Tuple[str, int]:
        """(key, first frame) of window `index`."""
        windows = self._windows()
        motion, start = windows.locate(self._checked(index))
        return windows.keys[motion], start

    def __getitem__(self, index: int) -> Dict[str, Union[torch.Tensor, int]]:
        windows = self._windows()
        index = self._checked(index)
        motion_number, start = windows.locate(index)
        key = windows.keys[motion_number]
        frames = slice(start, start + self.window)
        try:
            reader = self._reader(key)
            item = {field: self._read(field, key, reader, frames) for field in self.fields}
            if not self.views:
                item = {field: tensor.clone() if reader.views(field) else tensor
                        for field, tensor in item.items()}
        except mocapdb.Error as error:
            raise type(error)(f"{self.source}: window {index} ({key} frames {start} to "
                              f"{start + self.window - 1}): {error}") from error
        item["motion"] = motion_number
        item["start"] = start
        return item

    def __getitems__(self, indices: Sequence[int]) -> List[Dict[str, Union[torch.Tensor, int]]]:
        """[self[i] for i in indices], each field's windows read straight into the rows of one
        batch tensor (a DataLoader's batch fetch): a window that is a copy is copied once, into
        the batch (`Motion.get(frames, out=row)`), and `collate` hands the rows on as the batch.
        Windows of different shapes are read one by one, for `collate` to name them."""
        windows = self._windows()
        located = [(index, *windows.locate(index)) for index in map(self._checked, indices)]
        try:
            readers = [self._reader(windows.keys[motion]) for _, motion, _ in located]
        except mocapdb.Error as error:
            raise type(error)(f"{self.source}: {error}") from error
        # Features have one schema in a database: their batch is made by stacking, below.
        shapes = {field: {self._shape(field, reader) for reader in readers}
                  for field in self.fields if field != "features"}
        if any(len(field_shapes) > 1 for field_shapes in shapes.values()):
            return [self[index] for index, _, _ in located]
        rows = {field: batch_tensor((len(located), *shape.pop()), torch.float32)
                for field, shape in shapes.items()}
        # A copied window is read into its row; the others are stacked into theirs at once (one
        # torch call per field costs less than one per window).
        stacked = {field: [] for field in self.fields}
        for row, ((index, motion, start), reader) in enumerate(zip(located, readers)):
            key = windows.keys[motion]
            frames = slice(start, start + self.window)
            try:
                for field in self.fields:
                    if field == "rotations" and reader.rotations is None:
                        reader.motion.get(frames, out=rows[field][row].numpy())
                    else:
                        stacked[field].append((row, self._read(field, key, reader, frames)))
            except mocapdb.Error as error:
                raise type(error)(f"{self.source}: window {index} ({key} frames {start} to "
                                  f"{start + self.window - 1}): {error}") from error
        for field, parts in stacked.items():
            if field not in rows:
                rows[field] = stack([part for _, part in parts])
            elif len(parts) == len(located):
                stack([part for _, part in parts], out=rows[field])
            else:
                for row, part in parts:
                    stack([part], out=rows[field][row].unsqueeze(0))
        views = {field: rows[field].unbind(0) for field in self.fields}
        return [dict({field: views[field][row] for field in self.fields}, motion=motion,
                     start=start) for row, (_, motion, start) in enumerate(located)]

    def _shape(self, field: str, reader: _MotionReader) -> Tuple[int, ...]:
        if field == "rotations":
            return (self.window, reader.motion.joint_count, 4)
        if field == "positions":
            return (self.window, reader.motion.joint_count, 3)
        return (self.window, 3)

    def _read(self, field: str, key: str, reader: _MotionReader, frames: slice) -> torch.Tensor:
        if field == "rotations":
            if reader.rotations is not None:
                return reader.rotations[frames]
            return torch.from_numpy(reader.motion.get(frames))
        if field == "root":
            if reader.root is not None:
                return reader.root[frames]
            return torch.from_numpy(reader.motion.get_root(frames))
        if field == "positions":
            return torch.from_numpy(reader.motion.positions(frames))
        features = self._features.get(key)
        if features is None:
            features = self._features[key] = self.database.features(key)
            if len(self._features) > _FEATURE_CACHE_MOTIONS:
                self._features.popitem(last=False)
        else:
            self._features.move_to_end(key)
        return torch.from_numpy(features[frames])

    def _reader(self, key: str) -> _MotionReader:
        reader = self._readers.get(key)
        if reader is None:
            reader = self._readers[key] = _MotionReader(self.database[key])
            if len(self._readers) > _READER_CACHE_MOTIONS:
                self._readers.popitem(last=False)
        else:
            self._readers.move_to_end(key)
        return reader

    def _checked(self, index) -> int:
        index = operator.index(index)
        if index < 0:
            index += self._length
        if not 0 <= index < self._length:
            raise IndexError(f"{self.source}: window {index} of {self._length}")
        return index

    def _reset_process_state(self) -> None:
        self._database = None
        self._opened_in = self._opened_after_forks = None
        self._index = None
        self._readers = collections.OrderedDict()
        self._features = collections.OrderedDict()

    def _windows(self) -> WindowIndex:
        database = self.database
        if self._index is None:
            index = build_window_index(database, self.source, self.window, self.stride,
                                       self.query)
            if self._length is not None and len(index) != self._length:
                raise RuntimeError(f"{self.source}: changed since the dataset was made: "
                                   f"{self._length} windows then, {len(index)} now")
            self._index = index
        return self._index


def _positive(source: str, name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{source}: {name} {value!r}: expected a whole number of frames >= 1")
    return int(value)


def collate(windows: Sequence[Dict[str, Union[torch.Tensor, int]]]) -> Dict[str, torch.Tensor]:
    """Stacks windows (WindowDataset items) into a batch: each field one new writable tensor
    (B, ...), `motion` and `start` int64 (B,). Windows that are the rows of one batch, in order
    (as WindowDataset.__getitems__, and so a DataLoader, reads them), are handed on as that batch
    without a copy; other windows are stacked, one copy. In a DataLoader worker the batch is in
    shared memory, so it reaches the main process without another copy (as torch's
    default_collate does). Windows of different shapes (motions of different skeletons) are a
    ValueError naming two of them."""
    if not windows:
        raise ValueError("collate: no windows")
    batch = {}
    for name, first in windows[0].items():
        parts = [window[name] for window in windows]
        if not isinstance(first, torch.Tensor):
            batch[name] = torch.tensor(parts, dtype=torch.int64)
            continue
        for number, part in enumerate(parts):
            if part.shape != first.shape:
                raise ValueError(
                    f"collate: {name} of window {number} (motion {windows[number]['motion']}) "
                    f"has shape {tuple(part.shape)}, of window 0 (motion "
                    f"{windows[0]['motion']}) {tuple(first.shape)}")
        whole = whole_batch(parts)
        batch[name] = whole if whole is not None else stack(parts)
    return batch
