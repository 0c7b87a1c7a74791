"""Constraints: expansion into primitive parts, the association-criteria checker, detection."""
