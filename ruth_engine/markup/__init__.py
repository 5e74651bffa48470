"""RUTH markup: the s-expression of the paper's Figure 6, read, checked and written."""
