"""`python -m mazelab` runs the CLI."""

import sys

from mazelab.cli.main import main

sys.exit(main())
