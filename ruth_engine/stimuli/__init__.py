"""``ruth stimuli``: stimulus sets for perception experiments (docs/corpus-scale.md)."""
