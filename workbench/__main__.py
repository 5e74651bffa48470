"""``python -m workbench [FILE]``."""

import sys

from workbench.app import main

sys.exit(main())
