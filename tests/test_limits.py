"""The one budget mechanism: checks, overrides and the CLI option form."""

from __future__ import annotations

import pytest

from ltlfleet.errors import BudgetExceededError
from ltlfleet.limits import Budgets, check, parse_budget_option


def test_check_passes_at_the_limit_and_refuses_beyond_it() -> None:
    check(Budgets(grid_cells=100), "grid_cells", 100)
    with pytest.raises(BudgetExceededError) as err:
        check(Budgets(grid_cells=100), "grid_cells", 101, what="grid 11x11")
    assert err.value.exit_status == 4
    message = str(err.value)
    assert "grid_cells" in message and "101" in message and "--budget grid_cells=N" in message


def test_overrides_replace_only_what_they_name() -> None:
    b = Budgets().with_overrides({"robots": 3})
    assert b.robots == 3 and b.people == Budgets().people


@pytest.mark.parametrize("bad", [{"nope": 3}, {"robots": 0}, {"robots": True}, {"robots": 2.5}])
def test_bad_overrides_are_bad_input(bad: dict[str, object]) -> None:
    with pytest.raises(BudgetExceededError) as err:
        Budgets().with_overrides(bad)  # type: ignore[arg-type]
    assert err.value.exit_status == 2


def test_cli_option_form() -> None:
    assert parse_budget_option("tree_samples=5_000") == ("tree_samples", 5000)
    for bad in ("tree_samples", "x=3", "ticks=-1", "ticks=abc"):
        with pytest.raises(BudgetExceededError):
            parse_budget_option(bad)
