"""Icons and other resources shared by the app and the builds (the package ykq_gui.resources)."""
