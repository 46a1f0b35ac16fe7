"""Units: the library works in mm and rad; URDF and the statics use SI (m)."""

#: Millimetres per metre.
MM_PER_M = 1000.0
