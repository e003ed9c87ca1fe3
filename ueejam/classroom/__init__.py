"""The live classroom explorer (``pip install "ueejam[explorer]"``), above the core and the reproduction.

- :mod:`.explorer`: the explorer's state (plain Python, no widgets), with :mod:`.planner`, how each
  result is obtained, :mod:`.render`, its table and figure, and :mod:`.worker`, its latest-wins thread;
- :mod:`.widgets`: the ipywidgets front end (the only module that needs ipywidgets);
- :mod:`.server`, :mod:`.solvequeue`, :mod:`.voila_kernels`: serving a class with Voila
  (``ueejam classroom``), its shared results, its solves in turn and its kernel pool;
- ``explorer-app.ipynb``: the app notebook Voila serves, shipped as package data.

Importing this package imports none of them (so ``import ueejam.classroom`` needs no ipywidgets).
"""
