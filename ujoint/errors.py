"""Exceptions shared by every part of the project.

The CLI turns any :class:`UjointError` into one line on stderr and exit status 2, so
everything a user can get wrong (a case file, an argument) raises one of these with a
message that already names the file, field or argument.
"""


class UjointError(Exception):
    """Base class for errors that are the user's input, not a bug."""


class CaseError(UjointError, ValueError):
    """A case file or case name is invalid; the message names the file and the field."""


class InputError(UjointError, ValueError):
    """An argument to an analysis is out of range; the message names the argument."""


class SolverError(UjointError, RuntimeError):
    """A numerical solver failed; the message says which and where."""


class CaseWarning(UserWarning):
    """A case that loads but looks wrong (a stated value that disagrees with the geometry);
    the message names the source and the field. The CLI prints it as one line,
    ``ujoint: warning: ...``, before any work."""


class CacheWarning(RuntimeWarning):
    """A cache entry that is corrupt, unreadable or cannot be stored; the run goes on
    (recomputing, or without caching)."""


# warnings meant for the user, not the developer: the CLI prints them as one line each
USER_WARNINGS = (CaseWarning, CacheWarning)
