"""iso15066-report: ISO/TS 15066 assessment of collision tests with torque-sensorless observers.

Import the layers you need: ``from iso15066_report import metrics, observers, iso``
(``metrics`` is :mod:`iso15066_report.assessment.impacts.metrics`, ``iso`` is
:mod:`iso15066_report.core.standard.iso`, ``observers`` the :mod:`iso15066_report.core.observers`
package), and ``iso15066_report.analyze(folder)`` runs a campaign.

The layers, lowest first (each folder's docstring says what it may import; a test,
``tests/package/test_import_layers.py``, walks the import graph):

- :mod:`.core`: ISO/TS 15066 (:mod:`.core.standard`: body regions, limits data file, energy
  model), the Wolfrom actuator model (:mod:`.core.actuator`) and the disturbance observers
  (:mod:`.core.observers`): physics and the standard, no files, no report sentences;
- :mod:`.io`: files in and out: ``campaign.toml`` (:mod:`.io.campaign`) and the recordings
  (:mod:`.io.recordings`: MCAP, rosbag2, CSV, pressure maps; read, validate, align, write);
- :mod:`.twin`: the virtual twin that simulates campaigns;
- :mod:`.assessment`: the result types (:mod:`.assessment.record`, ``metrics.json``) and the
  rules that compute them: impacts, observers' scores, fits and bounds, verdicts, the runner,
  the planner, the tuner, the calibration;
- :mod:`.report`: every sentence a reader sees: views, figures, HTML/PDF/CSV outputs, the
  generated documentation;
- :mod:`.fleet`: many campaigns on Dask, with a fleet summary;
- :mod:`.cli`: the ``iso15066-report`` command line, one module per subcommand.

:mod:`.errors`, :mod:`.exit_codes`, :mod:`.arguments`, :mod:`.input_files`, :mod:`.version`
and :mod:`.defaults` (every analysis default, once) are shared by every layer.
"""

from __future__ import annotations

import importlib

from .version import __version__

#: ``from iso15066_report import NAME`` for the modules a notebook uses (imported on first use).
_SHORTCUTS = {"metrics": ".assessment.impacts.metrics", "iso": ".core.standard.iso",
              "observers": ".core.observers"}


def __getattr__(name: str) -> object:
    """``iso15066_report.analyze`` (the campaign runner) and the :data:`_SHORTCUTS` modules,
    imported on first use (a light ``import iso15066_report``)."""
    if name == "analyze":
        from .assessment.campaign.pipeline import analyze

        return analyze
    if name in _SHORTCUTS:
        return importlib.import_module(_SHORTCUTS[name], __name__)
    raise AttributeError(f"module 'iso15066_report' has no attribute {name!r}")
