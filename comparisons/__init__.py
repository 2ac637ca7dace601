"""Comparisons: compose models and analyses, compare them with each other and the paper.

:mod:`comparisons.paper` holds every number quoted by the paper (the one place they live);
:mod:`comparisons.reproduce` is the reduced-model reproduction job behind ``ujoint reproduce``.
"""
