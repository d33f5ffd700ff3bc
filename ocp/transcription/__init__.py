"""Transcription: collocation schemes as data, and the direct collocation NLP with its layout."""
