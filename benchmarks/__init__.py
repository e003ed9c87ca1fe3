"""ueejam's benchmarks: speed measured by commands that print figures, outside the package (not in the wheel).

Run from the repository root: ``python -m benchmarks --help``. Every command prints the
host gauge (:func:`benchmarks.host.host_loop_s`) before its figures, since the shared
machines these run on vary several-fold in speed from day to day; compare only figures
printed by one run.
"""
