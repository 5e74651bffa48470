"""RUTH Workbench: the Qt application around the engine (waveform, pitch, tiers, viewport).

Qt-free modules: ``events``, ``document``, ``loader``, ``sources``, ``clock``, ``sampled``, ``tiers``. Everything
under ``qt/`` imports PySide6; the engine (``ruth_engine``) never imports this package.
"""
