"""Entry script of the standalone build (PyInstaller): the same as the `ykq` command."""

import sys

from ykq_gui.app import main

if __name__ == "__main__":
    sys.exit(main())
