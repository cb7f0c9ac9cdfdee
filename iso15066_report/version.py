"""The package's version, one place: metrics.json, the fleet's cache keys and ``--version`` read
it from here (the root package re-exports it as ``iso15066_report.__version__``). Keep it equal
to pyproject.toml's ``version``."""

__version__ = "0.1.0"
