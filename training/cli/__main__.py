"""``python -m thermalsoar.training.cli``: the ``thermalsoar`` command."""

import sys

from thermalsoar.training.cli import main

sys.exit(main())
