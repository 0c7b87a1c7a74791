"""Swept surfaces (thesis §3.3): a curve's keys are cross-sections, time is the sweep.

:mod:`.velocity` gives the exact time derivative of the trajectory weights,
:mod:`.sweep` samples ``S(u, t)`` with its partial derivatives and normals on a grid
and splits it into triangles, :mod:`.mesh` writes OBJ, glTF binary and STL, and
:mod:`.preview` draws a Lambert-shaded picture of the mesh.
"""
