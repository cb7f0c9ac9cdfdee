"""iso15066-report: ISO/TS 15066 assessment of collision tests with torque-sensorless observers.

Import the layers you need: ``from iso15066_report import metrics, observers, iso``.
"""

from __future__ import annotations

__version__ = "0.1.0"
