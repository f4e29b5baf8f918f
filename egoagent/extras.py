"""The optional extras of the install, and the one-line refusal when a command needs one that is missing.

The core install runs ALFRED (the simulator, the planners, the language model and the learned perception, so torch
is core). ``babyai`` adds Farama minigrid and pygame-ce (minigrid draws its levels with pygame), ``ray`` adds Ray
for ``egoagent eval --backend ray``, ``dev`` the test and lint tools; ``make setup`` installs them all.
``require(extra, what)`` is called where a command first needs an extra: without it, the user gets a
``UserError`` (one line, exit code 2) with the install line, instead of an ImportError's traceback.
"""

from __future__ import annotations

import importlib

from egoagent.errors import UserError

# extra -> (the modules it provides, in the order they are tried; what it is called in the message)
EXTRAS: dict[str, tuple[tuple[str, ...], str]] = {
    "babyai": (("minigrid", "pygame"), "minigrid and pygame-ce"),
    "ray": (("ray",), "Ray"),
}


def install_line(extra: str) -> str:
    """How to install ``extra``, from PyPI or in a checkout."""
    return f"pip install 'egoagent[{extra}]', or `make setup` in a checkout"


def require(extra: str, what: str) -> None:
    """Nothing if every module of ``extra`` imports; otherwise a ``UserError`` saying that ``what`` (a flag or a
    command, e.g. "--env babyai") needs the extra and how to install it."""
    modules, name = EXTRAS[extra]
    for module in modules:
        try:
            importlib.import_module(module)
        except ImportError as e:
            raise UserError(
                f"{what} needs {name}, which cannot be imported ({e})",
                f"install the {extra} extra: {install_line(extra)}",
            ) from None
