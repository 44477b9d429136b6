"""Tensors over the module's numpy arrays and batch tensors, for mocapdb.torch: how a read-only
view becomes a tensor without a copy, where a batch is allocated, and the copy into it."""

import math
from typing import Optional, Sequence

import numpy as np
import torch
import torch.utils.data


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


def tensor_of(array: np.ndarray) -> torch.Tensor:
    """The array as a tensor over the same memory (a read-only one too)."""
    if not array.flags.writeable:
        array = np.asarray(_ReadOnlyBytes(array))
    return torch.from_numpy(array)


def batch_tensor(shape: Sequence[int], dtype: torch.dtype) -> torch.Tensor:
    """A new tensor for a batch: in a DataLoader worker in shared memory, so that it reaches the
    main process without another copy (torch 1.13's default_collate does the same)."""
    if torch.utils.data.get_worker_info() is None:
        return torch.empty(tuple(shape), dtype=dtype)
    storage = torch.empty(0, dtype=dtype).storage()._new_shared(math.prod(shape))
    return torch.empty(0, dtype=dtype).new(storage).view(tuple(shape))


def stack(parts: Sequence[torch.Tensor], out: Optional[torch.Tensor] = None) -> torch.Tensor:
    """The parts (one shape) stacked into `out`, or into a new batch tensor."""
    if out is None:
        out = batch_tensor((len(parts), *parts[0].shape), parts[0].dtype)
    quaternions = [_as_16_byte_elements(part) for part in [*parts, out]]
    if all(part is not None for part in quaternions):
        torch.stack(quaternions[:-1], out=quaternions[-1])
    else:
        torch.stack(parts, out=out)
    return out


def whole_batch(parts: Sequence[torch.Tensor]) -> Optional[torch.Tensor]:
    """The batch tensor whose rows 0, 1, ... the parts are, in order (as
    WindowDataset.__getitems__ makes them), else None."""
    base = parts[0]._base
    if base is None or tuple(base.shape) != (len(parts), *parts[0].shape) or \
            not base.is_contiguous():
        return None
    row_bytes = parts[0].numel() * parts[0].element_size()
    for number, part in enumerate(parts):
        if part._base is not base or part.data_ptr() != base.data_ptr() + number * row_bytes:
            return None
    return base


def _as_16_byte_elements(tensor: torch.Tensor) -> Optional[torch.Tensor]:
    """The float32 tensor (..., 4) as complex128 (...), when its quadruples are contiguous and
    16-byte aligned; else None. A window viewing the map is joint-major, so copying it into a
    frame-major batch is a gather: by 4-byte floats torch's strided copy spends several times
    the CPU it does by 16-byte elements (a bit-exact move, no arithmetic)."""
    if tensor.dtype != torch.float32 or tensor.dim() == 0 or tensor.shape[-1] != 4 or \
            tensor.stride(-1) != 1 or tensor.data_ptr() % 16 or \
            any(stride % 4 for stride in tensor.stride()[:-1]):
        return None
    return tensor.view(torch.complex128).squeeze(-1)
