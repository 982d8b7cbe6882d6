"""``python -m ykq_engine.cli``: the command line (``ykq_engine.cli.main``)."""

import sys

from . import main

sys.exit(main())
