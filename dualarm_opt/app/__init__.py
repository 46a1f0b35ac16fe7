"""The application layer: each command's workflow, a function of typed options.

It sits between the domain packages and the command line. A workflow opens
the mechanism a command names with its study defaults
(:mod:`~dualarm_opt.app.study`), applies the defaults where the options leave
a choice open, runs the analysis and returns a typed result; it shows its
progress through the display its caller gives (:mod:`~dualarm_opt.app.progress`).
The command line parses its arguments into the options, prints and writes the
results, and names its own options in the errors.

The modules are imported one by one (the design and paper workflows load
heavy modules only when they run).
"""
