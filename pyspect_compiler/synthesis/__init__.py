"""From the set to a controller (docs/semantics.md): policy, closed-loop simulation, check.

    policy = realize_policy(compile_spec("specs/double_integrator.spec", "hj"), "safe")
    u, mode = policy(0.0, [10.0, 2.0])
    sim = simulate(policy, sample_inside(policy, 1000), disturbance="worst")

Layering: above backends/ (it reads backends/policy.py's protocol and the
generated module's runtime), below the compiler API and commands.
"""

from .modes import Mode, ModeMachine, build_machine
from .policy import Policy, realize_policy
from .simulate import DISTURBANCES, Simulation, sample_inside, simulate

__all__ = ["DISTURBANCES", "Mode", "ModeMachine", "Policy", "Simulation", "build_machine",
           "realize_policy", "sample_inside", "simulate"]
