"""Configuration: defaults, the YAML file, --set overrides, and one-line errors with exit code 2."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from egoagent.cli import main
from egoagent.config import DEFAULT_CONFIG, Config, dump_defaults, load_config, parse_override
from egoagent.errors import UserError


def test_default_yaml_holds_every_default() -> None:
    assert yaml.safe_load(DEFAULT_CONFIG.read_text()) == yaml.safe_load(dump_defaults()), (
        "configs/default.yaml is out of date: run `make config-defaults`"
    )


def test_overrides_are_typed_yaml() -> None:
    cfg = load_config(None, ["planner.name=pyperplan", "agent.max_anchors=5", "agent.fault_recovery=false"])
    assert (
        cfg.planner.name == "pyperplan" and cfg.agent.max_anchors == 5 and cfg.agent.fault_recovery is False
    )
    assert parse_override("a.b.c=1") == {"a": {"b": {"c": 1}}}


def test_preset_extends_another_file(tmp_path: Path) -> None:
    (tmp_path / "base.yaml").write_text("agent:\n  max_anchors: 7\n")
    (tmp_path / "p.yaml").write_text("extends: base.yaml\nagent:\n  fault_recovery: false\n")
    cfg = load_config(tmp_path / "p.yaml")
    assert cfg.agent.max_anchors == 7 and cfg.agent.fault_recovery is False


@pytest.mark.parametrize(
    ("override", "needle"),
    [
        ("agent.foo=1", "unknown config key 'agent.foo' (allowed here: init_observation_steps"),
        ("nosection.x=1", "unknown config key 'nosection'"),
        ("agent.max_anchors=many", "bad value for config key 'agent.max_anchors'"),
        ("sim.max_steps=0", "bad value for config key 'sim.max_steps'"),
    ],
)
def test_bad_keys_and_values_name_the_key(override: str, needle: str) -> None:
    with pytest.raises(UserError) as e:
        load_config(None, [override])
    assert needle in str(e.value)


def test_cli_reports_bad_config_in_one_line_with_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["config", "--set", "agent.foo=1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: unknown config key 'agent.foo'")


def test_cli_rejects_a_broken_yaml_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("agent: [unclosed\n")
    assert main(["config", "--config", str(bad)]) == 2
    assert "is not valid YAML" in capsys.readouterr().err


def test_every_section_forbids_unknown_keys() -> None:
    for name, field in Config.model_fields.items():
        model = field.annotation
        assert model is not None and model.model_config.get("extra") == "forbid", name
