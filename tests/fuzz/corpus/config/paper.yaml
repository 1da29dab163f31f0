paper: true
evaluations: 2000
planner: sa
threads: 1
top: 3
quiet: true
