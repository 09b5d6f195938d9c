"""W3C InkML (Recommendation of 20 September 2011) read and write.

Implemented in issue 2.
"""
