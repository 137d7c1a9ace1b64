"""The exceptions precon raises (re-exported by the package).

The C++ library names three kinds of error (docs/cli.md, "Exit codes"); each
becomes one exception class here, so that an error never crashes the
interpreter and always says where the input is wrong.
"""

from typing import Optional

__all__ = ["InputError", "PreconSystemError", "InternalError"]


class InputError(ValueError):
    """Bad input or a bad request: a file, a step, an argument.

    ``str(error)`` is the message the ``precon`` program prints,
    ``FILE:LINE:COL: what was expected``. The location is also given apart:

    Attributes:
        message: what is wrong, without the location.
        file: the file (or ``"<dataframe>"``, ``"STEPS"``, ...), or None.
        line: 1-based line (for a DataFrame: the row's position + 1), or None.
        column: 1-based column, or None.

    A subclass of ValueError, so ``except ValueError`` catches it too.
    """

    def __init__(self, text: str, message: Optional[str] = None,
                 file: Optional[str] = None, line: Optional[int] = None,
                 column: Optional[int] = None) -> None:
        super().__init__(text)
        self.message = text if message is None else message
        self.file = file
        self.line = line
        self.column = column

    def __reduce__(self):  # picklable, so that Dask can ship it back
        return (type(self), (str(self), self.message, self.file, self.line, self.column))


class PreconSystemError(OSError):
    """The system refused: a file cannot be opened or written, a disk is full.

    An OSError with the system's ``errno`` and the ``filename`` it was about;
    ``str(error)`` is the message the ``precon`` program prints
    (``PATH: cannot open file: No such file or directory``). Catch it as
    OSError, or by errno (``FileNotFoundError`` is not raised: the class is
    the same whatever the errno).
    """

    def __init__(self, errno: int, text: str, filename: Optional[str] = None) -> None:
        super().__init__(errno, text, filename)
        self._text = text

    def __str__(self) -> str:
        return self._text

    def __reduce__(self):
        return (type(self), (self.errno, self._text, self.filename))


class InternalError(RuntimeError):
    """An invariant of precon broke: a bug in precon, never caused by input."""
