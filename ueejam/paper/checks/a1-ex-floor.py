# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

test = {
    "name": "a1-ex-floor",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": """>>> bool(abs(floor / (floor_share * R_sum(lib.q)) - 1) < 1e-9 and abs(thr[0] / R_sum(lib.q) - 1) < 1e-9)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "floor must be floor_share times the true throughput of the design above, and thr must start "
                        "with that design's throughput (energies with its energy)."
                    ),
                },
                {
                    "code": """>>> len(thr) == len(energies) >= 2 and bool(min(thr[1:]) >= floor * (1 - 1e-6))
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "an iterate's true throughput is below the floor: is the floor on the bound, "
                        "num >= floor, a constraint of your problem?"
                    ),
                },
                {
                    "code": """>>> bool(all(b <= a * (1 + 1e-6) for a, b in zip(energies, energies[1:])) and energies[-1] < energies[0])
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "the energy must fall from the design above and never rise: minimise the energy bound den "
                        "(E~ of (24)), not the ratio or the throughput."
                    ),
                },
                {
                    "code": """>>> bool(abs(energies[0] / energy(lib.v, lib.a) - 1) < 1e-9 and energies[-1] < 0.99 * energies[0])
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "energies must start at the design above and fall by more than 1 % under a floor of 80 %.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}
