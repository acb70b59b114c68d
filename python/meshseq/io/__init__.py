"""Reading mesh sequences: frame discovery and frame sources."""
