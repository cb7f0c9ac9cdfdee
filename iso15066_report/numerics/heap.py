"""Give freed C-heap memory back to the operating system before a memory peak.

Why: glibc's malloc serves numpy arrays below its mmap threshold from the heap, and that
threshold rises to the largest array freed so far (up to 32 MB): after a 600 s trial is decoded
every control-record array (4.8 MB) comes from the heap, and glibc keeps up to twice the
threshold of freed heap memory resident (its trim threshold), in holes the next, larger arrays
cannot use. Before the clock alignment's Fourier transforms (each maps two record-sized work
buffers of its own) that was 15 MB of freed memory still counted in the process's RSS.
``malloc_trim(0)`` returns the free pages (glibc >= 2.8 also those inside the heap); it changes
no data. Elsewhere (macOS, musl) this does nothing.
"""

from __future__ import annotations

from typing import Any, Callable

_trim: Callable[[int], Any] | None | bool = False  # False: not looked up yet; None: absent


def release_free_heap() -> None:
    """``malloc_trim(0)`` when the C library has it (glibc), else nothing."""
    global _trim
    if _trim is False:
        try:
            import ctypes

            _trim = ctypes.CDLL("libc.so.6").malloc_trim
        except (OSError, AttributeError):
            _trim = None
    if _trim is not None:
        _trim(0)  # type: ignore[operator]
