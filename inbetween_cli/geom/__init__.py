"""Spatial and temporal spline math: numpy only, no I/O, no pydantic.

Every evaluation here is a linear map of control vertices (CVs): functions return
basis rows (a matrix with one row per parameter) so that ``B @ cvs`` evaluates a
curve and ``W @ keys`` interpolates CVs over time. The constraint checker builds on
those matrices.
"""
