"""The project's Python side: one supervisor of processes and DDS domains for every script
(supervisor), the resolved scenario as the programs print it (scenario), and the parameter
sweep (sweep). Run with Debian's /usr/bin/python3; no package beyond Debian's python3-yaml,
numpy, matplotlib (and pytest for the tests)."""
