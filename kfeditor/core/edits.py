"""The result of an edit: applied, or refused with a reason a person can read."""
from __future__ import annotations

import re
from dataclasses import dataclass

# "<what> refused: " and "cannot <do something>: " (an operation built on
# another says what it tried), as many as lead the reason
_REFUSED_PREFIX = re.compile(r"^(?:(?:[a-z]+ refused|cannot [^:]*?): )+")


@dataclass(frozen=True)
class EditResult:
    """``ok`` says whether the edit was applied.  ``reason`` explains a refusal
    (or notes what happened, e.g. "stopped at the last valid position").
    ``index`` is the control point the edit created or moved, when any.
    ``removed_pins`` counts the pins the edit removed with what they tied."""

    ok: bool
    reason: str = ""
    index: int | None = None
    removed_pins: int = 0

    def __bool__(self) -> bool:
        return self.ok

    @property
    def why(self) -> str:
        """``reason`` without the leading "<what> refused: " and "cannot
        <what>: " parts (for a message whose own prefix already says what was
        refused): the why, said once."""
        return _REFUSED_PREFIX.sub("", self.reason, count=1)

    @staticmethod
    def refused(reason: str) -> "EditResult":
        return EditResult(False, reason, None)
