"""``python -m ykq_gui [CASE.toml]``."""

import sys

from .app import main

sys.exit(main())
