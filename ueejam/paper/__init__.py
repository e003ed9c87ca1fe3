"""The reproduction of the paper: Table I (:mod:`.table1`), Figure 5 (:mod:`.figure5`), the static
book's explorer grid (:mod:`.static_explorer`) and the book's glue helpers (:mod:`.booktools`).

Built on the core (``ueejam``); nothing in the core imports this package.
"""
