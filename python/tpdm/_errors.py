"""The exceptions of tpdm: the library's one-line messages, by kind."""


class Error(Exception):
    """Any error of tpdm (its message names the file and line where one applies)."""


class UsageError(Error, ValueError):
    """An option or value out of its range, an unknown metric, a wrong combination."""


class InputError(Error, ValueError):
    """A mesh or table that cannot be read or used: a file, or arrays of the wrong shape, dtype or values."""


class OutputError(Error, OSError):
    """An output that cannot be written."""


class InsufficientMemoryError(Error, MemoryError):
    """An input that needs more memory than the machine has."""
