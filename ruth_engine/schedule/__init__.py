"""The animation schedule: timed visemes and facial actions derived from a timed utterance."""
