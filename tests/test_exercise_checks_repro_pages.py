"""The checks of the reproduction and extension pages' exercises accept a right answer and reject a wrong one.

Each check (ueejam/paper/checks/<label>.py) runs, hidden cases included, in a small namespace that stands
for the page's: the names the check reads from the page, computed cheaply here (coarse slots where a
check would re-solve), and the student's answer. No notebook runs.
"""

from __future__ import annotations

import numpy as np

import ueejam
from ueejam.paper import exercises


def passes(label: str, namespace: dict) -> bool:
    """Whether every case of `label`'s check passes in (a copy of) `namespace`."""
    return exercises.run_check(label, dict(namespace)).passed_all


def assert_right_and_wrong(label: str, page: dict, right: dict, *wrongs: dict) -> None:
    """The check passes with the right answers and fails with each wrong variant (answers replaced)."""
    assert passes(label, page | right), exercises.run_check(label, page | right).summary()
    for wrong in wrongs:
        assert not passes(label, page | right | wrong), f"{label} accepts the wrong answer {wrong}"


def test_f1_ex_loudest():
    from ueejam.model import channel_gain

    s = ueejam.paper_case(4)
    jam = s.jammer_powers * channel_gain(s, np.array([s.source]), s.jammer_array)[0]
    right = {"answer_f1_loudest": int(np.argmax(jam)) + 1, "answer_f1_share": 100 * jam.max() / jam.sum()}
    assert_right_and_wrong(
        "f1-ex-loudest",
        {"s": s},
        right,
        {"answer_f1_loudest": 1},
        {"answer_f1_share": jam.max() / jam.sum()},  # a fraction, not %
        {"answer_f1_share": ...},  # the skeleton left as it is
    )


def test_f1_ex_line():
    from ueejam.model import rate

    s1 = ueejam.paper_case(1)
    line = ueejam.straight_line(s1)
    R = rate(s1, line.q)
    right = {"answer_f1_lo_x": line.q[np.argmin(R), 0], "answer_f1_hi_x": line.q[np.argmax(R), 0]}
    assert_right_and_wrong("f1-ex-line", {}, right, {"answer_f1_lo_x": 500.0}, {"answer_f1_hi_x": 0.0})


def test_los_ex_footnote():
    from ueejam import channel

    e = channel.CHANNELS["al-hourani-suburban"]
    theta = e.a - np.log((1 / 0.95 - 1) / e.a) / e.b
    r95 = 100.0 / np.tan(np.radians(theta))
    assert_right_and_wrong(
        "los-ex-footnote",
        {},
        {"answer_los_r95": r95},
        {"answer_los_r95": 100.0 * np.tan(np.radians(theta))},  # H tan(theta): the height's formula upside down
        {"answer_los_r95": 100.0 / np.tan(theta)},  # theta taken in radians
    )
