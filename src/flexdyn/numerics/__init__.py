"""Numerical building blocks with no physics in them (lowest layer)."""
