"""Matching of frame pairs (paper Section 3): registration, projection, mapping, displacement."""
