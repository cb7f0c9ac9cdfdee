"""``python3 -m iso15066_report.assessment.record``: regenerate ``iso15066_report/metrics.schema.json``."""

from .analysis import write_json_schema

print(write_json_schema())
