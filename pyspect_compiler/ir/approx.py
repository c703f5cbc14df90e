"""The approximation algebra of docs/semantics.md ("Type rules").

A computed set relates to the true satisfaction set as exact (=), under (⊆)
or over (⊇); `invalid` means neither can be promised. A monotone op joins its
inherent direction with its inputs' directions; an antitone op (complement)
flips under and over first.
"""

from __future__ import annotations

from enum import Enum


class Approx(Enum):
    EXACT = "exact"
    UNDER = "under"
    OVER = "over"
    INVALID = "invalid"

    def __str__(self) -> str:
        return self.value

    @property
    def certifies(self) -> bool:
        """True when the set may be used as a certificate (every state in it satisfies the spec)."""
        return self in (Approx.EXACT, Approx.UNDER)


def join(*directions: Approx) -> Approx:
    """join(exact, x) = x, join(x, x) = x, join(under, over) = invalid; invalid absorbs."""
    result = _EXACT  # module constants: an Enum class attribute costs a lookup each time
    for d in directions:
        if d is _EXACT or d is result:
            continue
        if result is _EXACT:
            result = d
        else:
            return _INVALID
    return result


_EXACT, _INVALID = Approx.EXACT, Approx.INVALID


def flip(direction: Approx) -> Approx:
    """What complementing a set does to its direction: under <-> over."""
    return {Approx.UNDER: Approx.OVER, Approx.OVER: Approx.UNDER}.get(direction, direction)
