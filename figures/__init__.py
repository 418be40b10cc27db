"""Static figures (matplotlib): the paper's Figs. 3-8 regenerated with the reference overlaid."""
