"""`python -m nlgraph`: the same as the `nlgraph` command."""

import sys

from nlgraph.cli import main

sys.exit(main())
