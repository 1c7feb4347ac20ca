"""Generators of demonstration libraries, above the core: each writes a case library folder.

- tabletop.py: procedural overhead renders of four tabletop skills (the bundled library).
- sheet.py: the contact sheet every generator draws of its library.
"""
