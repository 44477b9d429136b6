"""Type stubs for the mocapdb extension module (python/*.cc). Keep in step with the bindings."""

import builtins
import os
from typing import Any, Callable, Dict, Iterator, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, os.PathLike[str]]
_Paths = Union[_Path, Sequence[_Path]]
_Progress = Optional[Callable[[int, int, str], object]]
_Joints = Optional[Sequence[Union[int, str]]]

__version__: str  # CMake's project VERSION, as `mocapdb --version`

class Error(Exception):
    """Base class of every error reported by the mocapdb library."""

class NotFoundError(Error, KeyError):
    """No motion, section or file of that name."""

class FileNotFoundError(Error, builtins.FileNotFoundError):
    """A file named does not exist (errno ENOENT, `filename` set)."""

class CorruptionError(Error):
    """The database is damaged; the message names offset and structure."""

class InvalidArgumentError(Error, ValueError):
    """A bad argument or input text (file:line:col)."""

class IOError(Error, OSError):
    """Reading or writing a file failed."""

class NotSupportedError(Error, NotImplementedError):
    """The operation does not apply (e.g. a view of a compressed motion)."""

class ResourceExhaustedError(Error):
    """An operation passed its budget (a query's memory or time limit)."""

class BusyError(Error):
    """Another writer holds the database lock."""

class Skeleton:
    """The bind pose of a motion: joints in BVH declaration order, End Sites apart."""
    @property
    def joint_count(self) -> int: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def parents(self) -> npt.NDArray[np.int32]:
        """(joints,): the parent of each joint, -1 for a root."""
    @property
    def offsets(self) -> npt.NDArray[np.float32]:
        """(joints, 3): each joint's OFFSET in its parent's frame."""
    @property
    def channels(self) -> list[list[str]]:
        """Each joint's BVH CHANNELS in file order."""
    @property
    def translated_joints(self) -> list[int]: ...
    @property
    def end_sites(self) -> list[tuple[int, tuple[float, float, float], str]]: ...
    def index(self, name: str) -> int:
        """The index of the joint with this exact name (NotFoundError if none)."""
    def __len__(self) -> int: ...

class MotionData:
    """A motion in memory (read_bvh, Motion.read); arrays are read-only views of it."""
    @property
    def skeleton(self) -> Skeleton: ...
    @property
    def frame_count(self) -> int: ...
    @property
    def joint_count(self) -> int: ...
    @property
    def frame_time(self) -> float: ...
    @property
    def rotations(self) -> npt.NDArray[np.float32]:
        """(frames, joints, 4) w, x, y, z unit quaternions, read-only."""
    @property
    def translations(self) -> npt.NDArray[np.float32]:
        """(frames, translated joints, 3) raw position channel values, read-only."""
    @property
    def root(self) -> npt.NDArray[np.float32]:
        """(frames, 3) root positions (a copy)."""
    @property
    def warnings(self) -> list[str]: ...
    def positions(self, frames: Optional[slice] = None, joints: _Joints = None) -> npt.NDArray[np.float32]:
        """(frames, joints, 3) world joint positions (forward kinematics), skeleton units."""
    def export(
        self,
        path: _Path,
        *,
        frames: Optional[slice] = None,
        format: Optional[str] = None,
        unit: Optional[str] = None,
        scale: Optional[float] = None,
        positions: bool = False,
        csv: Optional[str] = None,
        mesh: bool = False,
        force: bool = False,
    ) -> None:
        """Writes .bvh, .gltf (+ .bin), .glb, .npz or .csv by extension or `format`."""
    def __len__(self) -> int: ...

class Motion:
    """A motion stored in a Database; keeps it alive, as do its arrays."""
    @property
    def key(self) -> str: ...
    @property
    def frame_count(self) -> int: ...
    @property
    def joint_count(self) -> int: ...
    @property
    def frame_time(self) -> float: ...
    @property
    def layout(self) -> str: ...
    @property
    def lossy(self) -> Optional[Dict[str, Any]]:
        """None when stored exactly; for a lossy motion: bound, shell, max_error, p99_error
        (skeleton units), metres_per_unit (or None), inherited."""
        ...
    @property
    def skeleton(self) -> Skeleton: ...
    @property
    def rotations(self) -> npt.NDArray[np.float32]:
        """(frames, joints, 4), read-only: a view into the map when the layout allows
        (uncompressed, one frame block, no constant joint), else a verified copy."""
    @property
    def rotations_is_view(self) -> bool: ...
    def joint_rotations(self, joint: int) -> npt.NDArray[np.float32]:
        """(frames, 4), read-only: a view for any uncompressed one-block motion."""
    @property
    def root(self) -> npt.NDArray[np.float32]:
        """(frames, 3), read-only root positions."""
    def get(
        self,
        frames: Optional[slice] = None,
        joints: _Joints = None,
        verify: bool = True,
        order: str = "frame",
        out: Optional[npt.NDArray[np.float32]] = None,
    ) -> npt.NDArray[np.float32]:
        """A writable verified copy (into `out` when given): (frames, joints, 4), or (joints, frames, 4) for order='joint'."""
    def get_root(self, frames: Optional[slice] = None, verify: bool = True) -> npt.NDArray[np.float32]: ...
    def read(self, frames: Optional[slice] = None) -> MotionData: ...
    def positions(self, frames: Optional[slice] = None, joints: _Joints = None) -> npt.NDArray[np.float32]:
        """(frames, joints, 3) world joint positions (forward kinematics), skeleton units."""
    def export(
        self,
        path: _Path,
        *,
        frames: Optional[slice] = None,
        format: Optional[str] = None,
        unit: Optional[str] = None,
        scale: Optional[float] = None,
        positions: bool = False,
        csv: Optional[str] = None,
        mesh: bool = False,
        force: bool = False,
    ) -> None:
        """Writes .bvh, .gltf (+ .bin), .glb, .npz or .csv by extension or `format`."""
    def __len__(self) -> int: ...
    def __getitem__(self, frames: slice) -> MotionSlice:
        """motion[a:b]: frames a to b-1 (step 1)."""

class MotionSlice:
    """Frames [start_frame, end_frame) of a Motion; arrays are views of the motion's where the
    layout allows."""
    @property
    def key(self) -> str: ...
    @property
    def start_frame(self) -> int: ...
    @property
    def end_frame(self) -> int: ...
    @property
    def frame_count(self) -> int: ...
    @property
    def joint_count(self) -> int: ...
    @property
    def frame_time(self) -> float: ...
    @property
    def skeleton(self) -> Skeleton: ...
    @property
    def rotations(self) -> npt.NDArray[np.float32]: ...
    def joint_rotations(self, joint: int) -> npt.NDArray[np.float32]: ...
    @property
    def root(self) -> npt.NDArray[np.float32]: ...
    def read(self) -> MotionData: ...
    def __len__(self) -> int: ...

class Phase:
    """One phase that contributed to a hit."""
    channel: str
    value: str
    start_ms: float
    end_ms: float

class Hit:
    """A segment of one motion where the query holds."""
    key: str
    start_ms: float
    end_ms: float
    start_frame: Optional[int]
    end_frame: Optional[int]
    phases: list[Phase]

class HitIterator(Iterator[Hit]):
    """The hits of a lazy query; each step does the work for one hit only."""
    def __iter__(self) -> HitIterator: ...
    def __next__(self) -> Hit: ...

class Choice:
    """A selected candidate segment."""
    key: str
    start_frame: int
    end_frame: int
    distance: float
    under_threshold: bool
    iteration: int
    rotations: Optional[npt.NDArray[np.float32]]

class SelectionReport:
    """What Database.select found and how long it took."""
    choices: list[Choice]
    iterations: int
    abandoned: int
    skipped: int
    budget_exhausted: bool
    times: dict[str, float]

class Sampler:
    """Samples one stored motion many times (Database.sampler); options fixed when made."""
    key: str
    @property
    def joints(self) -> list[int]:
        """The joint indices sampled, in output order."""
    @property
    def frame_count(self) -> int: ...
    @property
    def frame_time(self) -> float: ...
    @property
    def nominal_frame_time(self) -> float:
        """The time axis's seconds per frame (spec/sampling.md 1.1)."""
    def sample(
        self,
        t: float,
        out: Optional[npt.NDArray[np.float32]] = None,
        root_out: Optional[npt.NDArray[np.float32]] = None,
    ) -> npt.NDArray[np.float32]:
        """(joints, 4) rotations at t seconds; out / root_out (3,) are filled in place."""
    def sample_many(
        self,
        times: npt.ArrayLike,
        out: Optional[npt.NDArray[np.float32]] = None,
        root_out: Optional[npt.NDArray[np.float32]] = None,
    ) -> npt.NDArray[np.float32]:
        """(len(times), joints, 4) rotations; root_out (n, 3). Releases the GIL."""

class Match:
    """One frame found by Database.match."""
    key: str
    frame: int
    cost: float
    segment: Optional[tuple[int, int, int]]  # (hit index, start frame, end frame) with query=
    cost_parts: list[tuple[str, float]]  # (feature, cost): with continuation_bias, sum to cost
    continuation_bias: float  # -bias for the frame continuing after=, else 0

class MatchResult:
    """Database.match's matches (ascending cost) and counts; iterable, len, indexable."""
    matches: list[Match]
    budget_exhausted: bool
    candidate_frames: int
    evaluated_frames: int
    def __len__(self) -> int: ...
    def __getitem__(self, index: int) -> Match: ...
    def __iter__(self) -> Iterator[Match]: ...

class Database:
    """An open database, or a catalog of databases read as one: a mapping from key to Motion."""
    @property
    def path(self) -> str: ...
    @property
    def writable(self) -> bool: ...
    @property
    def shards(self) -> list[str]:
        """A catalog's locations, in its order; empty for a database."""
    def keys(self) -> list[str]:
        """Every key, sorted."""
    def channels(self) -> dict[str, dict[str, int]]:
        """{channel: {value: number of phases}}, as `mocapdb phases DB`."""
    def phases(self, key: str) -> list[tuple[str, str, float, float]]:
        """(channel, value, start_ms, end_ms) of each phase of `key`, by start time."""
    def __iter__(self) -> Iterator[str]: ...
    def __len__(self) -> int: ...
    def __contains__(self, key: object) -> bool: ...
    def __getitem__(self, key: str) -> Motion: ...
    def get(self, key: str, default: object = None) -> Optional[Motion]: ...
    def stats(self) -> dict[str, int]: ...
    def check(self) -> list[str]:
        """Every checksum verified; the problems found (empty when intact)."""
    def refresh(self) -> None: ...
    def close(self) -> None: ...
    def __enter__(self) -> Database: ...
    def __exit__(self, *args: object) -> None: ...
    def query(
        self, expr: str, lazy: bool = False, limit: Optional[int] = None, as_array: bool = False
    ) -> Union[list[Hit], HitIterator, npt.NDArray[np.void]]:
        """PhaseQuery: a list of Hit, a lazy HitIterator, or a structured array."""
    def select(
        self,
        after: str,
        query: str,
        *,
        end_frame: Optional[int] = None,
        pick: Optional[str] = None,
        k: Optional[int] = None,
        threshold: float = ...,
        window: int = 10,
        budget_us: Optional[int] = None,
        band: Optional[int] = None,
        joints: _Joints = None,
        fetch: bool = True,
        mode: Optional[str] = None,
    ) -> SelectionReport:
        """Algorithm 1: the candidate of `query` that best continues motion `after`."""
    def sampler(
        self, key: str, *, rounding: str = "interpolate", looping: str = "clamp", joints: _Joints = None
    ) -> Sampler:
        """A Sampler: rounding 'floor'|'nearest'|'interpolate', looping 'clamp'|'wrap'."""
    def sample(
        self,
        key: str,
        t: float,
        *,
        rounding: str = "interpolate",
        looping: str = "clamp",
        joints: _Joints = None,
        out: Optional[npt.NDArray[np.float32]] = None,
        root_out: Optional[npt.NDArray[np.float32]] = None,
    ) -> npt.NDArray[np.float32]:
        """(joints, 4) rotations of motion `key` at t seconds (one-off; a Sampler is cheaper)."""
    def match(
        self,
        *,
        after: Optional[tuple[str, int]] = None,
        features: Optional[npt.ArrayLike] = None,
        k: int = 5,
        query: Optional[str] = None,
        exclude_near: int = 10,
        exclude: Optional[Sequence[tuple[str, int, int]]] = None,
        end_margin: int = 0,
        bias: float = 0.0,
        budget_us: Optional[int] = None,
    ) -> MatchResult:
        """Motion matching: the k frames nearest to after=(key, frame) or a raw feature vector."""
    def features(self, key: str, *, normalised: bool = False) -> npt.NDArray[np.float32]:
        """(frames, dimensions) stored pose features; NaN rows for incomplete frames."""
    def feature_names(self) -> list[str]:
        """The name of each feature dimension."""

def nominal_frame_time(frame_time: float) -> float:
    """1/N for a frame time written as 1/N rounded (0.016667 -> 1/60), else frame_time."""

def open(path: _Path, writable: bool = False) -> Database:
    """Opens a database, mapped read-only; writable=True for import (created if missing).
    A catalog file opens read-only as one Database over all its shards."""

def open_catalog(path: _Path) -> Database:
    """Opens a catalog file (spec/catalog.md); refuses anything else."""

def read_bvh(path: _Path) -> MotionData:
    """Reads and parses a BVH file."""

def read(path: _Path, name: Optional[str] = None) -> MotionData:
    """Reads a motion file, the reader chosen by its extension (.bvh, .fbx, .gltf, .glb, .dae)."""

def write(
    path: _Path,
    motion: Union[MotionData, Motion],
    *,
    frames: Optional[slice] = None,
    format: Optional[str] = None,
    unit: Optional[str] = None,
    scale: Optional[float] = None,
    positions: bool = False,
    csv: Optional[str] = None,
    mesh: bool = False,
    force: bool = False,
) -> None:
    """motion.export(path, ...) for a Motion or MotionData."""

def write_bvh(path: _Path, motion: Union[MotionData, Motion], frames: Optional[slice] = None) -> None:
    """Writes a motion (or a frame slice of it) as BVH."""

def import_bvh(
    db: Database,
    paths: _Paths,
    *,
    layout: str = "full",
    compress: str = "none",
    replace: bool = False,
    features: bool = True,
    key_from: str = "auto",
    key_prefix: str = "",
    progress: _Progress = None,
) -> list[str]:
    """BVH files into a writable database, keyed as `mocapdb import` keys them; returns the keys
    stored. The reader's warnings are stored with each motion and raised as UserWarning."""

def annotate(
    db: Database,
    paths: _Paths,
    *,
    key: Optional[str] = None,
    key_from: str = "auto",
    key_prefix: str = "",
    progress: _Progress = None,
) -> int:
    """ELAN/ANVIL files into the phase index; returns the number of files."""
