"""Controller synthesis, as MTSA does it: from an environment model and a goal to a controller.

    synthesise(environment, goal, engine="explicit" | "symbolic")  -> SynthesisResult
    Goal(name, controllable, safety, assumptions, liveness, fluents, marking, nonblocking)

The environment's actions outside `controllable` cannot be disabled; the controller returned is an
ordinary LTS (compose it with the environment to get the closed-loop system), memoryful for GR(1)
goals; an unrealisable goal comes with the environment's counter-strategy instead.
"""

from .goal import Goal, Proposition
from .solve import CounterStrategy, SynthesisResult, synthesise

__all__ = ["CounterStrategy", "Goal", "Proposition", "SynthesisResult", "synthesise"]
