"""Running the learned perception's scripts (data, training, benchmark) as the CLI runs commands: bad input is one
line on stderr and exit code 2, never a traceback."""

from __future__ import annotations

import sys
from collections.abc import Callable


def exit_on_user_error(main: Callable[[], int]) -> int:
    from egoagent.errors import UserError

    try:
        return main()
    except UserError as e:
        print(f"error: {' '.join(str(e).split())}", file=sys.stderr)
        return 2
