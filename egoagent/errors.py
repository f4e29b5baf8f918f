"""The one exception type that means "the user gave bad input": the CLI prints it on one line, exit code 2."""

from __future__ import annotations


class UserError(Exception):
    """Bad input from the user (a file, a flag, a config key, a name): says what is wrong and how to fix it."""

    def __init__(self, problem: str, fix: str | None = None) -> None:
        self.problem = problem
        self.fix = fix
        super().__init__(problem if not fix else f"{problem} ({fix})")

    def __str__(self) -> str:
        return self.problem if not self.fix else f"{self.problem} ({self.fix})"
