"""Check of exercise lo-ex-rank: run by grader.check("lo-ex-rank") on its page."""

OK_FORMAT = True

test = {
    "name": "lo-ex-rank",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_lo_swapped, numbers.Real) and not"
                        " isinstance(answer_lo_swapped, bool) and math.isfinite(answer_lo_swapped))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_lo_swapped must be a number (a count of pairs); replace the ... of the"
                        " skeleton by your answer"
                    ),
                },
                {
                    "code": (
                        ">>> _n = len(table)\n"
                        ">>> _swapped = sum((table[i]['ee0'] - table[j]['ee0']) * (table[i]['ee'] -"
                        " table[j]['ee']) < 0 for i in range(_n) for j in range(i + 1, _n))\n"
                        ">>> bool(int(answer_lo_swapped) == answer_lo_swapped == _swapped)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_lo_swapped is not the number of pairs of rows of `table` whose order by 'ee0'"
                        " (the start's EE) is the other way round than their order by 'ee' (the EE reached);"
                        " count each unordered pair once"
                    ),
                },
                {
                    "code": (
                        ">>> _n = len(table)\n"
                        ">>> _swapped = sum((table[i]['ee0'] - table[j]['ee0']) * (table[i]['ee'] -"
                        " table[j]['ee']) < 0 for i in range(_n) for j in range(i + 1, _n))\n"
                        ">>> bool(0 <= answer_lo_swapped <= len(table) * (len(table) - 1) // 2)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("more pairs than there are"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}
