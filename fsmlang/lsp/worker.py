"""The explored checks of one text in a process of their own, so that the server can kill a slow one.

    python -m fsmlang.lsp.worker < {"text": ..., "path": ..., "max_states": N}

prints one JSON object: {"problems": [...], "sizes": {target: [states, transitions]}}.
"""

from __future__ import annotations

import json
import os
import sys
import threading
import time


def _exit_with_parent(poll: float = 1.0) -> None:
    """End this process when the server that started it is gone (killed, crashed): an orphaned
    search would go on using a core for nobody."""
    parent = os.getppid()

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(poll)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def main() -> int:
    """Read the request from stdin, check, write the answer to stdout."""
    from .analysis import explore, internal_problem

    _exit_with_parent()
    request = json.load(sys.stdin)
    try:
        problems, sizes = explore(request["text"], request["path"], int(request["max_states"]))
    except Exception as e:  # noqa: BLE001 - reported to the editor as a diagnostic, not a crash
        problems, sizes = [internal_problem(e)], {}
    json.dump({"problems": [p.to_json() for p in problems], "sizes": sizes}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
