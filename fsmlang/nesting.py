"""The one bound on nesting: how deep brackets, and process or composite instances inside one
another, may go before a spec is refused with a positioned error. Every recursive walk of the
layers (the builder, the printers, scopes and sets, elaboration, formulas, the LSP, the studio)
fits MAX_NESTING levels within Python's default recursion limit; walks over unbracketed chains
(`a -> b -> ...`, `1 + 1 + ...`, `if .. else if ..`, `X X ... a`) are iterative."""

MAX_NESTING = 200  # [levels] deeper bracket or instance nesting is refused


def too_deep(what: str) -> str:
    """The message for `what` nested past MAX_NESTING (the same shape in every layer)."""
    return f"{what} nested more than {MAX_NESTING} levels deep"
