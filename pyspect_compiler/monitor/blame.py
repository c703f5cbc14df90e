"""The first failing time and subformula of a trace that does not satisfy a formula.

`blame(node, n, k)` is called where node is false on trace n at sample k (all
three are arrays over the failing traces) and answers, per trace, the sample
and the subformula that make it false there, by the operator in force:

- a predicate, `true`, `false`: itself, at k;
- `a & b`: the child that fails first (the left one on a tie);
- `a | b`: both fail; the disjunction is lost when the later one fails, so
  that one, at its time; on a tie the disjunction itself (also `->`, `<->`);
- `G a`: a at the first k' >= k where a fails;
- `a W b`: a at the first k' >= k where a fails (b had not come);
- `a R b`: b at the first k' >= k where b fails (a & b had not released it);
- `a U b`, `F b`: if a fails at some k' >= k before b came, a there (for `F`,
  whose a is the box, the `F` itself at the first sample out of the box);
  otherwise b never came: the `U`/`F` itself at the last sample (the horizon);
- `X a`: the `X` itself at k if k is the last sample or outside the box, else a
  at k + 1; the weak next of `!X a` likewise, but it cannot fail at the end.

A node the tree reader introduced (no label) passes the blame to its parent.
"""

from __future__ import annotations

import numpy as np

from .evaluate import Evaluation
from .temporal import first_from
from .tree import Node

Blame = tuple[np.ndarray, np.ndarray]  # (sample index (M,), Label or None per trace (M,))


def blame(ev: Evaluation, node: Node, n: np.ndarray, k: np.ndarray) -> Blame:
    when, who = RULES.get(node.op, blame_self)(ev, node, n, k)
    if node.label is not None:
        who = np.where(who == None, node.label, who)  # noqa: E711 (elementwise on objects)
    return when, who


def labels(size: int, label=None) -> np.ndarray:
    out = np.empty(size, dtype=object)
    out[:] = [label] * size
    return out


def blame_self(ev: Evaluation, node: Node, n: np.ndarray, k: np.ndarray) -> Blame:
    return k.copy(), labels(k.size)


def blame_and(ev: Evaluation, node: Node, n: np.ndarray, k: np.ndarray) -> Blame:
    when, who = np.full(k.size, np.iinfo(np.int64).max), labels(k.size)
    for child in node.children:
        fails = np.flatnonzero(~ev(child)[n, k])
        t, w = blame(ev, child, n[fails], k[fails])
        earlier = t < when[fails]  # strict: the left child keeps a tie
        when[fails[earlier]], who[fails[earlier]] = t[earlier], w[earlier]
    return when, who


def blame_or(ev: Evaluation, node: Node, n: np.ndarray, k: np.ndarray) -> Blame:
    (ta, wa), (tb, wb) = (blame(ev, child, n, k) for child in node.children)
    who = np.where(ta > tb, wa, wb)
    who[ta == tb] = None  # lost at once: the disjunction itself
    return np.maximum(ta, tb), who


def at_first_failure(ev: Evaluation, child: Node, n: np.ndarray, k: np.ndarray) -> Blame:
    fail = first_from(~ev(child))[n, k]
    return blame(ev, child, n, fail)


def blame_always(ev: Evaluation, node: Node, n: np.ndarray, k: np.ndarray) -> Blame:
    return at_first_failure(ev, node.children[0], n, k)


def blame_release(ev: Evaluation, node: Node, n: np.ndarray, k: np.ndarray) -> Blame:
    return at_first_failure(ev, node.children[1], n, k)


def blame_until(ev: Evaluation, node: Node, n: np.ndarray, k: np.ndarray) -> Blame:
    hold = node.children[0]
    last = ev.box.shape[1] - 1
    fail = first_from(~ev(hold))[n, k]
    when, who = np.full(k.size, last), labels(k.size)  # the target never came
    broke = fail <= last
    when[broke], who[broke] = blame(ev, hold, n[broke], fail[broke])
    return when, who


def blame_next(ev: Evaluation, node: Node, n: np.ndarray, k: np.ndarray) -> Blame:
    last = ev.box.shape[1] - 1
    when, who = k.copy(), labels(k.size)  # no next step, or outside the box now
    onward = (k < last) & ev.box[n, k]
    when[onward], who[onward] = blame(ev, node.children[0], n[onward], k[onward] + 1)
    return when, who


RULES = {"and": blame_and, "or": blame_or, "G": blame_always, "W": blame_always,
         "R": blame_release, "U": blame_until, "X": blame_next, "WX": blame_next}
