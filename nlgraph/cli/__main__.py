import sys

from nlgraph.cli.main import main

sys.exit(main())
