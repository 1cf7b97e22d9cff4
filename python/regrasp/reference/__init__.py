"""Plain numpy implementations of the papers' equations.

They are written straight from the equations, independently of the Rust core, and serve
as oracles in the tests and as the baseline the benchmarks measure the core against.
They validate nothing and are not meant for control loops.
"""
