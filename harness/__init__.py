"""The validation harness: compares the tracer with the Mitsuba reference.

Metrics, gates, the conformance run, the benchmark, the report and the CLI.
"""
