"""Configuration: one pydantic model per package, composed here, loaded from YAML with ``--set key.sub=value``.

``configs/default.yaml`` holds every tunable with its default (``egoagent config show`` prints the same). A wrong key
or value raises ``UserError`` naming it and, for a key, the allowed ones.
"""

from __future__ import annotations

import copy
import functools
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError, model_validator

from egoagent.agent.config import AgentConfig
from egoagent.envs import EnvConfig, check_perception
from egoagent.errors import UserError
from egoagent.evaluation.config import EvalConfig
from egoagent.language.config import LanguageConfig
from egoagent.planning.config import PlannerConfig
from egoagent.sim.config import SimConfig

REPO_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_CONFIG = REPO_ROOT / "configs" / "default.yaml"


class Config(BaseModel):
    """The whole configuration, one section per package (``egoagent config show`` prints it); made by
    ``load_config``, read-only by convention (``model_copy(update=...)`` for a variant)."""

    model_config = ConfigDict(extra="forbid")

    env: EnvConfig = EnvConfig()  # pydantic copies model defaults per instance
    sim: SimConfig = SimConfig()  # pydantic copies model defaults per instance
    planner: PlannerConfig = PlannerConfig()  # pydantic copies model defaults per instance
    agent: AgentConfig = AgentConfig()  # pydantic copies model defaults per instance
    language: LanguageConfig = LanguageConfig()  # pydantic copies model defaults per instance
    eval: EvalConfig = EvalConfig()  # pydantic copies model defaults per instance

    @model_validator(mode="after")
    def _perception_of_the_environment(self) -> Config:
        """``agent.perception`` is one of the modes ``env.name``'s registration supports (``egoagent.envs``)."""
        try:
            check_perception(self.env.name, self.agent.perception)
        except UserError as e:
            raise ValueError(str(e)) from None
        return self


def _model_at(path: tuple[str | int, ...]) -> type[BaseModel] | None:
    model: type[BaseModel] | None = Config
    for part in path:
        if model is None or not isinstance(part, str) or part not in model.model_fields:
            return None
        ann = model.model_fields[part].annotation
        model = ann if isinstance(ann, type) and issubclass(ann, BaseModel) else None
    return model


def _explain(err: ValidationError) -> str:
    e = err.errors()[0]
    loc = tuple(e["loc"])
    if not loc:  # a check across sections (Config's own validator): its message says it all
        return str(e["msg"]).removeprefix("Value error, ")
    key = ".".join(str(p) for p in loc)
    if e["type"] == "extra_forbidden":
        parent = _model_at(loc[:-1])
        allowed = ", ".join(parent.model_fields) if parent else "?"
        return f"unknown config key '{key}' (allowed here: {allowed})"
    return f"bad value for config key '{key}': {_short_repr(e.get('input'))}: {e['msg']}"


def _short_repr(value: Any) -> str:
    """A value as the user wrote it, cut short (a YAML alias bomb or a 5,000-digit number stays one short line)."""
    import reprlib

    r = reprlib.Repr()
    r.maxstring, r.maxother, r.maxlevel = 80, 80, 3
    try:
        return r.repr(value)
    except ValueError:  # an integer too long to print
        return f"<{type(value).__name__}>"


def _deep_merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _deep_merge(out[k], v)
        else:
            out[k] = v
    return out


def parse_override(text: str) -> dict[str, Any]:
    """``agent.max_anchors=5`` -> ``{"agent": {"max_anchors": 5}}`` (the value is read as YAML)."""
    if "=" not in text:
        raise UserError(
            f"--set {text!r} has no '='", "write --set section.key=value, e.g. --set planner.name=pyperplan"
        )
    key, _, raw = text.partition("=")
    parts = [p for p in key.strip().split(".") if p]
    if not parts:
        raise UserError(f"--set {text!r} names no key")
    try:
        if _bracket_depth(raw) > MAX_DEPTH:
            raise RecursionError
        value = yaml.safe_load(raw) if raw.strip() else ""
    except (yaml.YAMLError, ValueError, RecursionError):  # e.g. an integer too long for Python: taken as text
        value = raw
    tree: dict[str, Any] = {parts[-1]: value}
    for p in reversed(parts[:-1]):
        tree = {p: tree}
    return tree


MAX_DEPTH = 64  # how deeply a config file's [ ] and { } may nest


def _bracket_depth(text: str) -> int:
    depth = deepest = 0
    for c in text:
        if c in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif c in "]}":
            depth = max(0, depth - 1)
    return deepest


@functools.lru_cache(maxsize=8)
def _parse_yaml(text: str) -> Any:
    """A YAML text's value, kept for the next call with the same text: PyYAML's pure-Python reader takes 2 ms for
    ``configs/default.yaml``, which every in-process command (tests, the fuzzer) would read again."""
    return yaml.safe_load(text)


def load_yaml(path: Path) -> dict[str, Any]:
    if "\x00" in str(path):
        raise UserError(f"config file name {str(path)!r} holds a NUL character")
    if not path.exists():
        raise UserError(f"config file {path} does not exist", "give an existing YAML file to --config")
    if not path.is_file():
        raise UserError(f"config file {path} is not a file", "give a YAML file to --config")
    try:
        text = path.read_text()
        if _bracket_depth(text) > MAX_DEPTH:  # PyYAML takes quadratic time on deep flow nesting
            raise RecursionError
        data = copy.deepcopy(_parse_yaml(text)) or {}
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark else ""
        raise UserError(f"config file {path} is not valid YAML{where}") from None
    except UnicodeDecodeError:
        raise UserError(f"config file {path} is not UTF-8 text") from None
    except RecursionError:
        raise UserError(f"config file {path} is nested too deeply (over {MAX_DEPTH} levels)") from None
    except ValueError as e:  # e.g. an integer too long for Python
        raise UserError(f"config file {path} holds a value Python cannot read: {str(e)[:120]}") from None
    except OSError as e:
        raise UserError(f"cannot read config file {path}: {e.strerror or type(e).__name__}") from None
    if not isinstance(data, dict):
        raise UserError(f"config file {path} must hold a mapping of sections (sim, planner, agent, ...)")
    return data


def load_config(path: str | Path | None = None, overrides: list[str] | None = None) -> Config:
    """Defaults, then ``configs/default.yaml`` (or ``path``), then each ``--set`` override, validated."""
    data: dict[str, Any] = {}
    if path is not None:
        p = Path(path)
        data = load_yaml(p)
        # A preset may start from another file: `extends: default.yaml` (relative to the preset).
        parent = data.pop("extends", None)
        if parent:
            data = _deep_merge(load_yaml(p.parent / str(parent)), data)
    elif DEFAULT_CONFIG.exists():
        data = load_yaml(DEFAULT_CONFIG)
    for o in overrides or []:
        data = _deep_merge(data, parse_override(o))
    try:
        return Config.model_validate(data)
    except ValidationError as e:
        raise UserError(_explain(e)) from None


def dump_defaults() -> str:
    """The YAML of every default value: what ``configs/default.yaml`` must hold."""
    return yaml.safe_dump(Config().model_dump(mode="json"), sort_keys=False)
