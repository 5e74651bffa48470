"""Importers: other tools' files -> RUTH's values (markup, measured face tracks).

Each refuses what RUTH cannot represent, naming the element or row and its line
(docs/interchange.md). numpy and defusedxml only: no OpenGL, no Qt.
"""
