"""The command line: `main` parses and dispatches; one module per command; `common` holds what
they share. Imports flow main → commands → common → the library."""

from nlgraph.cli.main import main

__all__ = ["main"]
