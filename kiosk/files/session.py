"""The session recording: JSON Lines, a versioned header first, appended as the visitor draws.

Implemented in issue 2; see the module docstring there for the line format.
"""
