"""Numerical building blocks every model layer uses, with no physics of their own:
:mod:`.dsp` (scipy.signal's Butterworth filter, ``lfilter``, ``filtfilt`` and FFT correlation,
computed bit for bit as scipy computes them, without importing scipy.signal), :mod:`.jit`
(numba on demand: a kernel runs as Python until enough samples justify compiling it),
:mod:`.chunked` (whole-record numpy operations chunk by chunk, with the whole-array bits) and
:mod:`.heap` (freed C-heap memory returned to the system before a memory peak).

May import: nothing of the package (numpy; numba when a kernel is compiled).
"""
