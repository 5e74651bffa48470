"""The Qt layer: views constructed with the document, subscribing to its signals."""
