"""Check of exercise t1-ex-start: run by grader.check("t1-ex-start") on its page."""

OK_FORMAT = True

test = {
    "name": "t1-ex-start",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_t1_straight, numbers.Real) and not"
                        " isinstance(answer_t1_straight, bool) and math.isfinite(answer_t1_straight))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_t1_straight must be a number (a count of cases); replace the ... of the"
                        " skeleton by your answer"
                    ),
                },
                {
                    "code": (
                        ">>> bool(int(answer_t1_straight) == answer_t1_straight == sum(r['start'] =="
                        " 'straight' for r in rows if r['algorithm'] == 'max-ee'))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_t1_straight is not the number of Max-EE rows of `rows` whose `start` is"
                        ' "straight" (count the Max-EE runs only, not the benchmarks\')'
                    ),
                },
                {
                    "code": (
                        ">>> bool(0 <= answer_t1_straight <= sum(r['algorithm'] == 'max-ee' for r in rows))\nTrue"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("the count is not between 0 and the number of Max-EE cases"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}
