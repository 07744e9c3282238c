"""Many curves in one array, as the core takes and gives them: curve ``i`` is
``coords[offsets[i]:offsets[i + 1]]``.

A ``Ragged`` is a sequence of its curves (views, no copies), so code that reads curves one by one
takes it as it takes a list; code that hands curves to the core takes its arrays whole, with no
concatenation.

>>> import numpy as np
>>> r = Ragged.of([np.zeros((3, 2)), np.ones((2, 2))])
>>> len(r), r.offsets.tolist(), r[1].tolist()
(2, [0, 3, 5], [[1.0, 1.0], [1.0, 1.0]])
>>> r[1:].offsets.tolist()
[0, 2]
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import overload

import numpy as np
from numpy.typing import NDArray

Points = NDArray[np.float64]


class Ragged(Sequence[Points]):
    """Curves end to end in ``coords`` (float64, C-contiguous, shape ``(n, 2)``), cut by ``offsets``
    (int64, one more than the curves, starting at 0)."""

    __slots__ = ("coords", "offsets")

    def __init__(self, coords: Points, offsets: NDArray[np.int64]):
        coords = np.require(coords, np.float64, ["C", "A"])
        if coords.size and (coords.ndim != 2 or coords.shape[1] != 2):
            raise ValueError(f"a Ragged holds points of 2 coordinates, got an array of shape {coords.shape}")
        self.coords = coords.reshape(-1, 2)
        self.offsets = np.asarray(offsets, dtype=np.int64)

    @classmethod
    def of(cls, curves: Sequence[Points]) -> Ragged:
        """``curves`` as one array: itself when it is one already; one copy otherwise (none for a lone
        curve)."""
        if isinstance(curves, Ragged):
            return curves
        lengths = np.fromiter((len(c) for c in curves), dtype=np.int64, count=len(curves))
        offsets = np.zeros(len(curves) + 1, dtype=np.int64)
        np.cumsum(lengths, out=offsets[1:])
        if len(curves) == 1:
            return cls(curves[0], offsets)
        if not len(curves):
            return cls(np.zeros((0, 2)), offsets)
        try:
            coords = np.concatenate(curves)  # the usual case, arrays of shape (k, 2): no call per curve
        except ValueError:  # some empty curve of another shape, (0,) say
            coords = np.concatenate([np.asarray(c, dtype=np.float64).reshape(-1, 2) for c in curves])
        return cls(coords, offsets)

    @classmethod
    def joined(cls, parts: Sequence[Ragged]) -> Ragged:
        """The curves of ``parts``, one after another, in one copy (none for a lone part)."""
        if len(parts) == 1:
            return parts[0]
        offsets = [np.zeros(1, dtype=np.int64)]
        for part in parts:
            offsets.append(part.offsets[1:] - part.offsets[0] + offsets[-1][-1])
        coords = [part.coords[part.offsets[0] : part.offsets[-1]] for part in parts]
        return cls(np.concatenate(coords) if coords else np.zeros((0, 2)), np.concatenate(offsets))

    def __len__(self) -> int:
        return len(self.offsets) - 1

    @overload
    def __getitem__(self, index: int) -> Points: ...

    @overload
    def __getitem__(self, index: slice) -> Ragged: ...

    def __getitem__(self, index: int | slice) -> Points | Ragged:
        if isinstance(index, slice):
            start, stop, step = index.indices(len(self))
            if step != 1:
                raise ValueError("a Ragged is sliced in steps of 1")
            stop = max(start, stop)
            lo, hi = self.offsets[start], self.offsets[stop]
            return Ragged(self.coords[lo:hi], self.offsets[start : stop + 1] - lo)
        k = range(len(self))[index]
        return self.coords[self.offsets[k] : self.offsets[k + 1]]

    def __iter__(self) -> Iterator[Points]:
        coords, cuts = self.coords, self.offsets.tolist()
        return (coords[cuts[k] : cuts[k + 1]] for k in range(len(cuts) - 1))

    @property
    def lengths(self) -> NDArray[np.int64]:
        """Each curve's number of points."""
        return np.diff(self.offsets)
