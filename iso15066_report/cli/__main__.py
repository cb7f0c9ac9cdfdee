"""``python -m iso15066_report.cli``: the console script."""

from . import run

if __name__ == "__main__":  # pragma: no cover
    run()
