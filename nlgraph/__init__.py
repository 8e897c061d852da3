"""nlgraph: program a rover in plain English (after Kakusa's thesis)."""

__version__ = "0.1.0"
