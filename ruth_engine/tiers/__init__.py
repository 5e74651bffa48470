"""Annotation tiers: the timeline object model (:mod:`.model`), its file formats
(:mod:`.textgrid`, :mod:`.eaf`), conversions to and from schedules and markup
(:mod:`.convert`) and corpus templates (:mod:`.template`). Conventions: docs/tiers.md."""
