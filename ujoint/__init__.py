"""ujoint: stability of a shaft driven through a universal joint (Mazzei, Argento, Scott 1999).

Shared pieces live here: cases and their derived groups (:mod:`ujoint.cases`), errors, the
sweep interface every parameter sweep goes through (:mod:`ujoint.sweep`, with its cache,
settings and progress bars) and the ``ujoint`` command line. The paper's reduced models are in :mod:`reduced_models`.
"""

__version__ = "0.1.0"
