"""Propelling through an S-curve: three wagons on a reverse curve under a compressive force,
the buffers' end forces, the map over stations and forces and Z_max (``s_curve``), and the
smallest radius that holds a force (``smallest_radius``). docs/method.md, "Propelling through
an S-curve"."""
