from typing import Any, List, Optional

class Diagnostic:
    file: str
    line: int
    severity: str
    element: str
    message: str
    hint: str
    column: int
    def __init__(self, file: str, line: int, severity: str, element: str, message: str,
                 hint: str, column: int = ...) -> None: ...
    @property
    def is_error(self) -> bool: ...

class GesimError(Exception): ...

class ModelError(GesimError):
    diagnostics: List[Diagnostic]
    file: str
    line: int
    element: str
    def __init__(self, message: str, diagnostics: Optional[List[Diagnostic]] = ...) -> None: ...

class SolveError(GesimError):
    group: str
    time: float
    step: int
    residual: float
    kind: str
    result: Any
    def __init__(self, message: str, group: str = ..., time: float = ..., step: int = ...,
                 residual: float = ..., kind: str = ..., result: Any = ...) -> None: ...

class ArgumentError(GesimError, ValueError):
    reason: str
    argument: str
    quantity: str
    def __init__(self, message: str, reason: str = ..., argument: str = ...,
                 quantity: str = ...) -> None: ...

class InputError(GesimError, OSError): ...
