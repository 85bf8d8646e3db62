"""The parameter sweep behind scripts/sweep.py, in the order a sweep uses them: spec (load and
check the spec), points (scenarios and points, checked by the real loader), store (the sweep
directory and its records), runner (the runs, through the supervisor), progress (what it
prints while running), report (sweep.csv, sweep.md, the plots) and cli (the command line)."""
