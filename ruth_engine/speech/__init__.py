"""Speech: markup to a timed utterance and a waveform, through Festival."""
