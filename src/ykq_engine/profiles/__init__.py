"""Wheel and rail profiles: the paper's rolling-radius difference table (``delta_r``, eqs.
11-12), the profile files engineers have (``files``: MiniProf, SIMPACK, CSV, TOML definitions,
read safely and checked by ``checks``, definitions sampled by ``definition``), the rigid
wheel/rail contact geometry of a wheelset on its track (``contact_geometry``, with its
vectorised search in ``contact_search`` and a single profile's shape in ``shape``) and a case's
wheel/rail pair (``pair``: what the equilibrium reads from it). docs/contact-geometry.md."""
