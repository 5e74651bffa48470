"""Rendering of the RUTH head with moderngl (the only engine package that imports OpenGL)."""
