"""Segmentation of a tracked sequence by the C++ core (paper Section 4)."""
