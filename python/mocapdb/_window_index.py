"""Which windows a source has, for mocapdb.torch.WindowDataset: the segments (each motion, or
each frame range a PhaseQuery found) and the windows of W frames every S frames inside them.

Reads the source through `Database.keys()`, `Database[key].frame_count` and
`Database.query(expr, as_array=True)`; the errors name the source."""

import bisect
import itertools
from typing import List, Optional, Tuple

import mocapdb


class WindowIndex:
    """Window number -> (motion number, first frame). A segment holds `counts[i]` windows, the
    first at `starts[i]` in motion `motions[i]`; `ends` is the running count of windows."""

    def __init__(self, keys: List[str], motions: List[int], starts: List[int],
                 counts: List[int], stride: int):
        self.keys = keys
        self.motions = motions
        self.starts = starts
        self.ends = list(itertools.accumulate(counts))
        self.stride = stride

    def __len__(self) -> int:
        return self.ends[-1] if self.ends else 0

    def locate(self, window: int) -> Tuple[int, int]:
        """(motion number, first frame) of window number `window`, 0 <= window < len."""
        segment = bisect.bisect_right(self.ends, window)
        first_window = self.ends[segment - 1] if segment else 0
        return self.motions[segment], self.starts[segment] + (window - first_window) * self.stride


def build_window_index(database, source: str, window: int, stride: int,
                       query: Optional[str]) -> WindowIndex:
    """The windows of `database` (opened from `source`), or of its hits of `query`. Raises
    ValueError when there is none (no motion or hit as long as a window, no hits), and the
    module's error with the source named when the query does not parse."""
    keys = database.keys()
    if query is None:
        segments = [(number, 0, database[key].frame_count) for number, key in enumerate(keys)]
        what = f"motion of {len(keys)}"
    else:
        segments = _hit_segments(database, source, keys, query)
        what = f"hit of the {len(segments)} of query {query!r}"
    counts = [(end - start - window) // stride + 1 if end - start >= window else 0
              for _, start, end in segments]
    if not any(counts):
        if not segments:
            raise ValueError(f"{source}: no windows: " +
                             ("no motions" if query is None else f"query {query!r} has no hits"))
        longest = max(end - start for _, start, end in segments)
        raise ValueError(f"{source}: window of {window} frames is longer than every {what} "
                         f"(the longest has {longest} frames)")
    return WindowIndex(keys, [motion for motion, _, _ in segments],
                       [start for _, start, _ in segments], counts, stride)


def _hit_segments(database, source: str, keys: List[str], query: str):
    try:
        hits = database.query(query, as_array=True)
    except mocapdb.Error as error:
        raise type(error)(f"{source}: query {query!r}: {error}") from error
    number_of = {key: number for number, key in enumerate(keys)}
    # start_frame is -1 for a hit in a motion without raw data: it has no frames to window.
    return [(number_of[str(hit["key"])], int(hit["start_frame"]), int(hit["end_frame"]))
            for hit in hits if hit["start_frame"] >= 0]
