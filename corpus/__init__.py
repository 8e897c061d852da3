"""The thesis missions (package data)."""
