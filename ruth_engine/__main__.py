"""``python -m ruth_engine`` runs the ``ruth`` command line."""

import sys

from ruth_engine.cli import main

sys.exit(main())
