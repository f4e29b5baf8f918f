"""What a description must be before the language model reads it, checked without loading the model (no torch):
not empty, at most ``MAX_CHARS`` characters, and naming at least one object the vocabulary knows.

``egoagent.tasks.make_task`` calls ``check_readable`` before it loads the parser, so a description the parser
would refuse anyway is refused in milliseconds; the parser calls the same checks first.
"""

from __future__ import annotations

from egoagent.errors import UserError
from egoagent.language.vocab import Mention, find_mentions

# The longest description accepted, in characters: ALFRED's human descriptions are at most ~120, so this leaves room
# for a long paragraph and keeps a description whole in the encoder's window.
MAX_CHARS = 1000


def check_description(text: str) -> None:
    """``UserError`` (one line) if ``text`` is empty or longer than ``MAX_CHARS``: checked before any parsing."""
    if not text or not text.strip():
        raise UserError(
            "the task description is empty",
            'describe the task, e.g. "put a heated apple in the garbage can"',
        )
    if len(text) > MAX_CHARS:
        raise UserError(
            f"the task description is {len(text)} characters long, over the limit of {MAX_CHARS}",
            "describe one task in a sentence or two",
        )


def check_readable(text: str) -> list[Mention]:
    """The vocabulary's mentions in ``text``; ``UserError`` (one line) if it is not a description the parser can
    read (empty, too long, or naming no object the vocabulary knows)."""
    check_description(text)
    mentions = find_mentions(text)
    if not mentions:
        raise UserError(
            f"the description {text.strip()!r} names no object the vocabulary knows",
            "name ALFRED objects, e.g. apple, mug, counter, fridge, desk lamp (see egoagent parse --help)",
        )
    return mentions
