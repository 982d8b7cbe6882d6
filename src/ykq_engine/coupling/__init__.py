"""The buffing and draw gear of the neighbouring wagons: the coupling cases' forces and yaw
moment (``loads``: eq. (19), the ERRI B36 RP 32 screw presets, the coupling ends) and the
buffer and screw-coupling forces from the coupling geometry at any radius (``geometry``,
docs/coupling-geometry.md)."""
