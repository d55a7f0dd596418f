"""Whether a trace file belongs to the spec and target being animated, and where a replay diverges.

A trace file records the spec it was found in, that spec's digest and the target (fsmlang.trace/1);
`animate --trace` refuses a trace of another target, and says when the spec has changed since, so a
replay that stops or ends elsewhere is explained, not silent.
"""

from __future__ import annotations

from pathlib import Path

from ..analysis.animator import Animator
from ..model.lts import ERROR, LTS
from ..report.tracefile import Trace, text_digest


def refuse_foreign(trace: Trace, trace_path: str, target: str, lts: LTS) -> None:
    """UsageError when `trace` is another target's, or names actions `lts` does not have."""
    from ..diagnostics import UsageError

    whose = f"{trace.target}" + (f" (in {trace.file})" if trace.file else "")
    if trace.target and trace.target != target:
        raise UsageError(f"--trace {trace_path}: a {trace.check} trace of {whose}, not of {target}; "
                         f"animate {trace.file or 'its spec'} -t {trace.target}")
    alphabet = set(lts.actions)
    foreign = [a for a in dict.fromkeys((*trace.actions, *trace.cycle)) if a not in alphabet]
    if foreign:
        shown = ", ".join(foreign[:5]) + (f" and {len(foreign) - 5} more" if len(foreign) > 5 else "")
        raise UsageError(f"--trace {trace_path}: the trace's actions {shown} are not in {target}'s "
                         f"alphabet: it is not a trace of this {target}")


def changed_since(trace: Trace, spec: Path) -> str | None:
    """Why the spec may not be the trace's (another file, or its text changed), else None."""
    from ..syntax.source import read_source

    other = trace.file is not None and Path(trace.file).name != spec.name
    if trace.spec_sha256:
        try:
            same = text_digest(read_source(spec)) == trace.spec_sha256
        except Exception:  # noqa: BLE001 - the spec loaded a moment ago; an unreadable copy says nothing
            return None
        if same:
            return None
        return (f"the trace was written for {trace.file}, whose text differs from {spec}" if other
                else f"{spec} has changed since the trace was written")
    return f"the trace was written for {trace.file}" if other else None


def end_divergence(trace: Trace, anim: Animator, loop_start: int) -> str | None:
    """How the state the replay ends in is not the one the check reported, else None.

    `loop_start` is the state after the trace's prefix, which a cycle must lead back to."""
    here = anim.lts.state_name(anim.state)
    if trace.check == "deadlock":
        n = len(anim.enabled())
        if n or anim.state == ERROR or anim.state in anim.lts.end_states:
            found = f" (state {trace.final_state})" if trace.final_state else ""
            now = f"{n} action{'s' if n != 1 else ''} enabled" if n else "no deadlock"
            return f"the trace ended in a deadlock{found}; here, in state {here}, {now}"
    elif trace.check == "property" and anim.state != ERROR:
        return f"the trace reached ERROR (a property violation); here it ends in state {here}"
    elif trace.cycle and anim.state != loop_start:
        return (f"the trace's cycle led back to where it began; here it ends in state {here}, "
                f"not {anim.lts.state_name(loop_start)}")
    return None
