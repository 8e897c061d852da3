"""Grammar, lexicon and macro data files (package data)."""
