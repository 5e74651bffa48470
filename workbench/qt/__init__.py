"""The Qt layer: views constructed with the document, subscribing to its signals."""

from workbench.qt.pgshim import install as _import_pyqtgraph_lazily

_import_pyqtgraph_lazily()  # before any view imports pyqtgraph (workbench.qt.pgshim)
