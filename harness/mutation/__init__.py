"""Mutation testing of the C++ core: how many of its seeded random changes the suite catches.

python -m harness.mutation [--count 200] [--seed S]   # make mutation
"""
