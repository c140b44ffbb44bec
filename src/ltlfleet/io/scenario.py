"""Reading scenario files: the one place ltlfleet parses scenario YAML.

``load_scenario(path)`` returns a validated :class:`~ltlfleet.world.scenario.Scenario`;
a missing file, malformed YAML (with line and column) or an invalid scenario (with the
key path) all raise :class:`~ltlfleet.errors.ScenarioError`.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from ltlfleet.errors import ScenarioError
from ltlfleet.io.human_timeline import with_timelines
from ltlfleet.world.scenario import Scenario, scenario_from_dict


class _StrictLoader(yaml.SafeLoader):
    """A safe loader that rejects duplicate keys (PyYAML would keep the last silently)."""


def _mapping_without_duplicates(loader: _StrictLoader, node: yaml.MappingNode) -> dict[Any, Any]:
    seen: set[Any] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        seen.add(key)
    return loader.construct_mapping(node, deep=True)


_StrictLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG,
    _mapping_without_duplicates,
)


MAX_FILE_BYTES = 16 * 2**20  # a scenario is a page of YAML; anything this big is a mistake
MAX_VALUES = 1_000_000  # values of the document once YAML aliases are expanded
MAX_DEPTH = 64  # nesting of mappings and lists


def _expanded_size(data: Any, source: str) -> int:
    """The number of values ``data`` holds with aliases expanded (shared nodes counted once
    per use, computed once per node), refusing documents too deep or too large to validate."""
    memo: dict[int, int] = {}

    def size(node: Any, depth: int) -> int:
        if depth > MAX_DEPTH:
            raise ScenarioError(f"{source}: the document is nested more than {MAX_DEPTH} deep")
        if not isinstance(node, dict | list):
            return 1
        key = id(node)
        if key not in memo:
            items = node.values() if isinstance(node, dict) else node
            memo[key] = 1 + sum(size(item, depth + 1) for item in items)
            if memo[key] > MAX_VALUES:
                raise ScenarioError(
                    f"{source}: the document holds more than {MAX_VALUES} values "
                    "(with YAML aliases expanded); a scenario is far smaller"
                )
        return memo[key]

    return size(data, 0)


def parse_scenario_text(
    text: str, *, source: str = "<scenario>", budgets: Mapping[str, int] | None = None
) -> Scenario:
    """A scenario from YAML text (``source`` names it in error messages).

    ``budgets`` override the file's ``budgets:`` entries (the CLI's ``--budget NAME=N``).
    """
    try:
        data: Any = yaml.load(text, Loader=_StrictLoader)  # a SafeLoader subclass: safe
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark is not None else source
        problem = exc.problem or str(exc)
        raise ScenarioError(f"{where}: invalid YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise ScenarioError(f"{source}: invalid YAML: {exc}") from None
    except RecursionError:
        raise ScenarioError(f"{source}: invalid YAML: nested too deeply") from None
    if data is None:
        raise ScenarioError(f"{source}: the file is empty")
    _expanded_size(data, source)
    sc = scenario_from_dict(data, source=source, budgets=budgets)
    _check_colors(sc, source)
    return sc


def _check_colors(sc: Scenario, source: str) -> None:
    """Robot colours are drawn by matplotlib: refuse one it would not understand now."""
    given = [(i, r.color) for i, r in enumerate(sc.robots) if r.color is not None]
    if not given:
        return
    from matplotlib.colors import is_color_like  # only when a scenario names colours

    bad = [f"{source}: robots[{i}].color: {c!r} is not a colour (a name such as 'tab:blue' "
           "or '#1f77b4')" for i, c in given if not is_color_like(c)]  # fmt: skip
    if bad:
        raise ScenarioError("\n".join(bad))


def load_scenario(path: str | Path, *, budgets: Mapping[str, int] | None = None) -> Scenario:
    """Read and validate the scenario file at ``path`` (``budgets``: see parse_scenario_text)."""
    p = Path(path)
    try:
        if p.is_file() and p.stat().st_size > MAX_FILE_BYTES:
            raise ScenarioError(f"{p}: larger than {MAX_FILE_BYTES >> 20} MiB; not a scenario")
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(f"{p}: no such scenario file") from None
    except IsADirectoryError:
        raise ScenarioError(f"{p}: is a directory, not a scenario file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"{p}: cannot read the scenario file: {exc}") from None
    sc = parse_scenario_text(text, source=str(p), budgets=budgets)
    return with_timelines(sc, p.parent)  # human input timelines are relative to the file
