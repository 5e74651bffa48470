"""Build-time modelling of the RUTH head (run once by ``tools/bake_head.py``).

Needs scikit-image and pymeshlab, which the run-time engine does not: the engine only
loads the baked ``ruth_engine/face/data/head.npz``.
"""
