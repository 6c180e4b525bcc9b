"""The driver: any number of named pools behind the ask/tell contract
(:mod:`coevo.pools.contract`), composed from configuration and run with an evaluator.

``driver`` holds the schedule and the tables' rows, ``pool`` a steady-state pool of
encounters, ``encounters`` the evaluator of a coevolution, ``compose`` the coevolution as a
configuration, ``fixed`` the single-pool GP on fixed fitness cases. See ``docs/driver.md``.
"""
