"""Language settings: the model that turns a description into a goal."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field


class LanguageConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    min_confidence: float = Field(0.5, ge=0, le=1, description="below this the parser reports alternatives")
    top_k: int = Field(3, ge=1, le=10, description="how many alternative readings the parser reports")
    hypotheses: int = Field(
        8,
        ge=1,
        le=32,
        description="how many of the parser's next readings an agent keeps as goal hypotheses to revise to",
    )
    threads: int = Field(1, ge=1, le=8, description="CPU threads the language model may use")
    rerank: bool = Field(
        False,
        description="reorder the parser's likeliest readings with the reranker trained on generated descriptions "
        "(egoagent/data/language/rerank.pt; off: it measured worse on human descriptions, see its model card)",
    )
    unknown_names: bool = Field(
        True,
        description="match a noun phrase the lexicon lacks to classes by their glosses with the frozen encoder "
        "(egoagent/language/glosses.py), as a name with alternative classes",
    )
    revise_goal: bool = Field(
        True,
        description="keep the parser's readings as goal hypotheses and, once nothing is left to explore, revise "
        "the goal to a reading whose every class the agent has perceived (ALFRED)",
    )
    revise_after_steps: int = Field(
        200,
        ge=0,
        description="steps taken before a goal may be revised while there is still something to explore",
    )
