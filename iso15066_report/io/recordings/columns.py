"""Growing column arrays: where the streaming readers put decoded values, batch by batch.

:class:`BatchSink` is the common part of the readers' topic sinks: it keeps messages until
:data:`BATCH` of them have arrived, hands them to the subclass's ``_decode`` and keeps any
problem for :meth:`BatchSink.result`. A :class:`GrowingColumn` is one preallocated 1-D numpy array (capacity from the file's
summary statistics when it has them, so usually exact) that doubles in place
(``ndarray.resize``, a ``realloc``) when more values arrive than expected and is cut to its
length at the end. Peak memory is the final array (plus at most the doubling when the file
lied or had no statistics), never a Python object per value.

>>> column = GrowingColumn(np.float64, capacity=2)
>>> column.extend(np.array([1.0, 2.0, 3.0]))
>>> column.finish()
array([1., 2., 3.])
"""

from __future__ import annotations

import numpy as np

from ...errors import LogFormatError
from .mcap_io import ChannelInfo, TopicSink, describe_error

BATCH = 1024
"""[messages] the streaming readers decode at a time: large enough for vectorised decoding
(on a 20 s trial 1024 decodes as fast as 8192), small enough that the undecoded messages held
stay a few hundred kB."""

DEFAULT_CAPACITY = 4096
"""[values] first allocation when the file says nothing about its message count."""


class GrowingColumn:
    """A 1-D array of one dtype that values are appended to in batches."""

    def __init__(self, dtype: np.dtype | type, capacity: int = 0) -> None:  # noqa: D107
        self._array = np.empty(int(capacity) if capacity > 0 else DEFAULT_CAPACITY, dtype=dtype)
        self._size = 0

    @property
    def dtype(self) -> np.dtype:
        """The column's dtype."""
        return self._array.dtype

    def __len__(self) -> int:
        return self._size

    def extend(self, values: np.ndarray) -> None:
        """Append ``values`` (cast to the column's dtype)."""
        count = values.shape[0]
        end = self._size + count
        if end > self._array.shape[0]:
            self._array.resize(max(end, 2 * self._array.shape[0]), refcheck=False)
        self._array[self._size : end] = values
        self._size = end

    def astype(self, dtype: np.dtype | type) -> None:
        """Convert the values held so far (e.g. integer times that turn out to be floats)."""
        self._array = self._array[: self._size].astype(dtype)

    def finish(self) -> np.ndarray:
        """The values appended, as an array of exactly their number (the column is spent)."""
        array = self._array
        self._array = np.empty(0, dtype=array.dtype)
        if array.shape[0] != self._size:
            array.resize(self._size, refcheck=False)
        return array


class BatchSink(TopicSink):
    """A topic sink that decodes its messages :data:`BATCH` at a time (``_decode``).

    A decoding problem is kept as ``error`` (later messages are only counted) and raised by
    :meth:`result` after the scan, so the reader can also say whether the file was truncated.
    """

    def __init__(self, info: ChannelInfo, expected: int | None, *, path: str,
                 keep_log_times: bool) -> None:  # noqa: D107
        super().__init__(info, expected)
        self.path = path
        self.error: LogFormatError | None = None
        self._capacity = expected or 0
        self._log_times = GrowingColumn(np.int64, self._capacity) if keep_log_times else None
        self._pending: list[bytes] = []
        self._pending_times: list[int] = []
        self._decoded = 0
        """Messages handed to ``_decode`` so far (the index of the next batch's first)."""

    def add(self, log_time: int, data: bytes) -> None:  # noqa: D102
        self.count += 1
        if self.error is not None:
            return
        self._pending.append(data)
        if self._log_times is not None:
            self._pending_times.append(log_time)
        if len(self._pending) >= BATCH:
            self._flush()

    def close(self) -> None:  # noqa: D102
        self._flush()

    def _flush(self) -> None:
        if not self._pending or self.error is not None:
            return
        batch, self._pending = self._pending, []
        times, self._pending_times = self._pending_times, []
        try:
            self._decode(batch)
            if self._log_times is not None:
                self._log_times.extend(np.asarray(times, dtype=np.int64))
        except LogFormatError as error:
            self.error = error
        except Exception as error:  # noqa: BLE001 - corrupt input: our error, never a traceback
            self.error = LogFormatError(
                f"{self.path}: topic '{self.topic}' messages {self._decoded}-"
                f"{self._decoded + len(batch) - 1}: cannot decode ({describe_error(error)})"
            )
        self._decoded += len(batch)

    def _decode(self, batch: list[bytes]) -> None:
        raise NotImplementedError

    def result(self) -> "BatchSink":
        """This sink, after the scan; raises the problem it kept, if any."""
        if self.error is not None:
            raise self.error
        if self.count == 0:
            raise LogFormatError(f"{self.path}: topic '{self.topic}' has no messages")
        return self

    def log_times(self) -> np.ndarray:
        """MCAP log times [ns, int64] (only when made with ``keep_log_times``)."""
        assert self._log_times is not None, "made without keep_log_times"
        return self._log_times.finish()
