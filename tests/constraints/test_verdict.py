"""One verdict decision and one verdict order, for the checker and ``report merge`` alike."""

from __future__ import annotations

import itertools
import math

import pytest

from inbetween_cli import report
from inbetween_cli.constraints import check, verdict
from inbetween_cli.constraints.criteria import Criterion
from inbetween_cli.constraints.verdict import CRITERIA, VERDICTS, combine, decide, worst

from ._scenes import ATTACH, mickey, validated


def crit(**failing: bool) -> dict[str, Criterion]:
    return {name: Criterion(not failing.get(name, False), name) for name in CRITERIA}


@pytest.mark.parametrize("bad", [(), *((c,) for c in CRITERIA), ("linear", "keys")])
@pytest.mark.parametrize("residual", [0.0, 1.0, 2.0, math.nan])
def test_decide_table(bad: tuple[str, ...], residual: float) -> None:
    got = decide(crit(**{c: True for c in bad}), residual, 1.0)
    within = residual <= 1.0  # NaN is never within
    if "keys" in bad:
        assert got == "broken-at-keys"
    elif not bad and within:
        assert got == "guaranteed"
    else:
        assert got == ("observed" if within else "violated")


def test_order_and_combine() -> None:
    assert VERDICTS == ("guaranteed", "observed", "repaired", "violated", "broken-at-keys")
    assert check.VERDICTS is VERDICTS and check.CRITERIA is CRITERIA
    assert combine([]) == "guaranteed"
    for a, b in itertools.product(VERDICTS, repeat=2):
        assert combine([a, b]) == VERDICTS[max(VERDICTS.index(a), VERDICTS.index(b))]


def test_report_verdict_type_is_the_order() -> None:
    assert report.Verdict is verdict.Verdict


def test_merge_decides_again_with_the_same_function() -> None:
    """A shard that saw a larger residual turns ``guaranteed`` into ``violated``, as one run would."""
    from inbetween_cli import pipeline

    s = validated(mickey([ATTACH]))
    whole = pipeline.check(s, "test", pipeline.plan(s)).report
    first = pipeline.check(s, "test", pipeline.plan(s, 0, 20)).report
    second = pipeline.check(s, "test", pipeline.plan(s, 21, 48)).report
    assert report.merge([first, second]).constraints == whole.constraints
    (c,) = second.constraints
    parts = [p.model_copy(update={"max_residual": 10 * p.tolerance}) for p in c.parts]
    bumped = second.model_copy(update={"constraints": [c.model_copy(update={"parts": parts})]})
    (merged,) = report.merge([first, bumped]).constraints
    assert [p.verdict for p in merged.parts] == [
        decide(p.criteria, p.max_residual, p.tolerance) for p in merged.parts
    ]
    assert [p.verdict for p in merged.parts] == ["violated", "violated"]
    assert merged.verdict == "violated"
    assert worst(merged.parts) is merged.parts[0]  # equal severity: the first
