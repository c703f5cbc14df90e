"""A small double integrator with two specs, as text to edit."""

from __future__ import annotations

import pytest

TEXT = """\
{a_max_decl}
system vehicle {{
  state x in [-10, 10];
  state v in [-4, 4];
  input u in [-a_max, a_max];
  x' = v;
  v' = u;
}}
prop p = x in [-5, 5];  // a comment
prop q = v in [-1, 1];
spec safe = G p;
spec reach = p U q;
horizon 2;
backend hj {{ grid = [21, 21]; accuracy = {accuracy}; time_samples = 5; }}
backend hz {{ dt = 0.5; }}
"""


def spec_text(a_max_decl: str = "param a_max = 1.0;", accuracy: str = "weno5") -> str:
    return TEXT.format(a_max_decl=a_max_decl, accuracy=accuracy)


@pytest.fixture
def text() -> str:
    return spec_text()
