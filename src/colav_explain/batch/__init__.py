"""Batch evaluation: many scenarios, one summary row each, COLREG scores, resumable, on any executor."""
