"""gesim's exceptions and the Diagnostic of a model check.

Every exception derives from :class:`GesimError`. The library's errors arrive as:

* :class:`ModelError` -- an incoherent model; ``diagnostics`` holds every finding;
* :class:`SolveError` -- a step that failed numerically (``group``, ``time``, ``step``,
  ``residual``);
* :class:`ArgumentError` (also a ``ValueError``) -- an invalid argument; ``argument`` names the
  Python argument, ``reason`` is the library's machine-readable code;
* :class:`InputError` (also an ``OSError``) -- a file or database that cannot be read or written.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional

__all__ = [
    "Diagnostic",
    "GesimError",
    "ModelError",
    "SolveError",
    "ArgumentError",
    "InputError",
]


@dataclass(frozen=True)
class Diagnostic:
    """One finding of the coherence check: where it is, what is wrong, how to fix it.

    ``line`` and ``column`` are 1-based in ``file`` (0 when unknown); ``severity`` is
    ``"error"`` or ``"warning"``; ``element`` names the element at fault ("" for the model).
    """

    file: str
    line: int
    severity: str
    element: str
    message: str
    hint: str
    column: int = 0

    @property
    def is_error(self) -> bool:
        """True for an error (a warning does not stop a run)."""
        return self.severity == "error"

    def __str__(self) -> str:
        # The compiler convention of `gesim check`: FILE:LINE: error: MESSAGE; HINT
        where = f"{self.file}:{self.line}" if self.line > 0 else self.file
        text = f"{where}: {self.severity}: "
        if self.element:
            text += f"{self.element}: "
        text += self.message
        if self.hint:
            text += f"; {self.hint}"
        return text


class GesimError(Exception):
    """Base of every gesim error."""


class ModelError(GesimError):
    """An incoherent model. ``diagnostics`` lists every finding (errors and warnings);
    ``file``, ``line`` and ``element`` locate the first error."""

    def __init__(self, message: str, diagnostics: Optional[List[Diagnostic]] = None):
        super().__init__(message)
        self.diagnostics: List[Diagnostic] = list(diagnostics or [])
        first = next((d for d in self.diagnostics if d.is_error), None)
        self.file: str = first.file if first else ""
        self.line: int = first.line if first else 0
        self.element: str = first.element if first else ""

    @classmethod
    def _from_diagnostics(cls, diagnostics: List[Diagnostic]) -> "ModelError":
        errors = [d for d in diagnostics if d.is_error]
        head = str(errors[0]) if errors else "incoherent model"
        more = f" (and {len(errors) - 1} more error{'s' if len(errors) > 2 else ''})" \
            if len(errors) > 1 else ""
        return cls(head + more, diagnostics)

    @classmethod
    def _from_library(cls, file: str, line: int, element: str, message: str) -> "ModelError":
        d = Diagnostic(file=file, line=line, severity="error", element=element,
                       message=message, hint="")
        return cls(message, [d])


class SolveError(GesimError):
    """A time step that failed numerically and stopped the run (``on_failure="stop"``).

    ``group`` is the group whose equations did not converge ("" when none is known), ``time``
    the simulated time, ``step`` the step, ``residual`` the infinity norm of the residual and
    ``kind`` the failure's kind (e.g. "singular" or "no-convergence"). ``result`` holds the
    partial Result (the rows up to the failure) when there is one.
    """

    def __init__(self, message: str, group: str = "", time: float = 0.0, step: int = 0,
                 residual: float = 0.0, kind: str = "", result=None):
        super().__init__(message)
        self.group = group
        self.time = time
        self.step = step
        self.residual = residual
        self.kind = kind
        self.result = result


class ArgumentError(GesimError, ValueError):
    """An invalid argument: ``argument`` names the Python argument ("" when the message says
    all), ``reason`` is the library's code for it ("backend-choice", "simple-threads", ...) and
    ``quantity`` the library's name of the quantity at fault where it gives one (a generator's
    option as ``gesim new`` spells it, "t-end"; else "")."""

    def __init__(self, message: str, reason: str = "", argument: str = "", quantity: str = ""):
        super().__init__(message)
        self.reason = reason
        self.argument = argument
        self.quantity = quantity


class InputError(GesimError, OSError):
    """A file or database that cannot be read or written."""


# The library's ArgumentError reasons, named as the Python arguments that carry them.
_REASON_ARGUMENT = {
    "backend-choice": "backend",
    "simple-threads": "threads",
    "unknown-mode": "mode",
    "foreign-samples": "allow_foreign",
    "no-training-samples": "mode",
    "variation": "vary",
    "limit": "limits",
}

# The reasons whose quantity is a generator's option: gesim.new() words them itself, with the
# option in Python spelling (the library gives its name as ArgumentError::argument()).
_OPTION_REASONS = ("unknown-parameter", "bad-parameter-value")


def _argument_error(message: str, reason: str, quantity: str = "") -> ArgumentError:
    if reason in _OPTION_REASONS:
        return ArgumentError(message, reason, quantity.replace("-", "_"), quantity)
    argument = _REASON_ARGUMENT.get(reason, "")
    advice = {
        "foreign-samples": " (pass allow_foreign=True to use them)",
        "no-training-samples": " (run mode=\"training\" first)",
    }.get(reason, "")
    text = f"{argument}: {message}{advice}" if argument and reason != "foreign-samples" \
        else message + advice
    return ArgumentError(text, reason, argument, quantity)
