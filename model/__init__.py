"""Exact model of the paper: geometry, views, symmetry, costs, classes, algorithms.

Pure functions over immutable values; nothing here prints, reads files or
uses floating point.
"""
