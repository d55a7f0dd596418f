"""The explored checks of one text in a process of their own, so that the server can kill a slow one.

    python -m fsmlang.lsp.worker < {"text": ..., "path": ..., "max_states": N}

prints one JSON object: {"problems": [...], "sizes": {target: [states, transitions]}}.
"""

from __future__ import annotations

import json
import sys


def main() -> int:
    """Read the request from stdin, check, write the answer to stdout."""
    from .analysis import explore, internal_problem

    request = json.load(sys.stdin)
    try:
        problems, sizes = explore(request["text"], request["path"], int(request["max_states"]))
    except Exception as e:  # noqa: BLE001 - reported to the editor as a diagnostic, not a crash
        problems, sizes = [internal_problem(e)], {}
    json.dump({"problems": [p.to_json() for p in problems], "sizes": sizes}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
