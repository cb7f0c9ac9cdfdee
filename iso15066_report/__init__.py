"""iso15066-report: ISO/TS 15066 assessment of collision tests with torque-sensorless observers.

Import the layers you need: ``from iso15066_report import metrics, observers, iso``
(``metrics`` is :mod:`iso15066_report.analysis.metrics`, ``iso`` is
:mod:`iso15066_report.standard.iso`, ``observers`` the :mod:`iso15066_report.observers`
package), and ``iso15066_report.analyze(folder)`` runs a campaign.

The layers, lowest first (each folder's docstring says what it may import; a test,
``tests/test_import_layers.py``, walks the import graph):

- :mod:`.standard`: ISO/TS 15066 body regions, limits data file, energy model;
- :mod:`.actuator`: the Wolfrom actuator model;
- :mod:`.observers`: the disturbance observers (simple DOB, HOSM DOB);
- :mod:`.record`: the ``Analysis`` record and its JSON (``metrics.json``, its schema);
- :mod:`.logs`: trial logs, pressure maps and ``campaign.toml`` (read, validate, write);
- :mod:`.docs`: documentation generated from the code (the ``campaign.toml`` reference);
- :mod:`.twin`: the virtual twin that simulates campaigns;
- :mod:`.analysis`: metrics, regression, compliance rules, planner, tuner, campaign runner;
- :mod:`.report`: views, figures, HTML/PDF/CSV outputs, the subcommands' printing;
- :mod:`.fleet`: many campaigns on Dask, with a fleet summary;
- :mod:`.cli`: the ``iso15066-report`` command line.

:mod:`.errors`, :mod:`.exit_codes` and :mod:`.defaults` (every analysis default, once) are
shared by every layer.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

#: ``from iso15066_report import NAME`` for the modules a notebook uses (imported on first use).
_SHORTCUTS = {"metrics": ".analysis.metrics", "iso": ".standard.iso"}


def __getattr__(name: str) -> object:
    """``iso15066_report.analyze`` (the campaign runner) and the :data:`_SHORTCUTS` modules,
    imported on first use (a light ``import iso15066_report``)."""
    if name == "analyze":
        from .analysis.pipeline import analyze

        return analyze
    if name in _SHORTCUTS:
        return importlib.import_module(_SHORTCUTS[name], __name__)
    raise AttributeError(f"module 'iso15066_report' has no attribute {name!r}")
