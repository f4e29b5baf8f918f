"""The environment a trace's episode ran in, made again from the trace's config, for replaying the episode (the
`egoagent trace video` command and the strips of the run report)."""

from __future__ import annotations

from typing import Any

from egoagent.errors import UserError


def trace_env(config_doc: Any) -> Any:
    """The environment a trace's config document makes (the one its episode ran in, perception mode included)."""
    from pydantic import ValidationError

    from egoagent.config import Config
    from egoagent.envs import make_env

    try:
        config = Config.model_validate(config_doc)
    except ValidationError as e:
        first = str(e).splitlines()[0]
        raise UserError(
            f"the trace cannot be replayed: {first}", "give a trace written by `egoagent run`"
        ) from None
    return make_env("alfred", config)
