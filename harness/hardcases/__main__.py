"""`python -m harness.hardcases [--json PATH] [--no-mitsuba]`: measure and print the table.

Every figure of every column is then checked against its expected range
(`expected.EXPECTED`, `gates.check`): one line per figure out of range, naming
case, column, figure, range and reason. Exit status 0 when every figure is in
range, 1 when one is not, 2 on bad usage, 130 when interrupted (no JSON is
written then).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from tracer.atomic import quote
from tracer.errors import OutputError

from ..errors import UsageError
from ..output_file import claim_file
from .gates import check
from .registry import run_all
from .table import TABLE_WRITER, format_header, format_row, format_table, write_table


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.hardcases", description=__doc__)
    parser.add_argument("--json", metavar="PATH", help="write the table as JSON here")
    parser.add_argument("--no-mitsuba", action="store_true", help="skip the Mitsuba column")
    args = parser.parse_args(argv)
    out = None
    if args.json:
        try:
            out = claim_file(args.json, "--json", TABLE_WRITER)  # checked before measuring
        except (UsageError, OutputError) as err:
            print(f"{parser.prog}: error: {err}", file=sys.stderr)
            return 2
    try:
        print(format_header(), flush=True)
        run = run_all(
            mitsuba=not args.no_mitsuba, on_record=lambda r: print(format_row(r), flush=True)
        )
    except KeyboardInterrupt:
        return 130
    print(format_table(run).splitlines()[-1])
    if out is not None:
        try:
            print(f"wrote {quote(write_table(run, out))}")
        except (UsageError, OutputError) as err:  # a file of others arrived meanwhile
            print(f"{parser.prog}: error: {err}", file=sys.stderr)
            return 2
    outside = check(run)
    for line in outside:
        print(f"out of range: {line}")
    columns = "every column" if run.variant else "every column but Mitsuba's (skipped)"
    print(f"gates: {len(outside)} figures out of range ({columns} of {len(run.records)} cases)")
    return 1 if outside else 0


if __name__ == "__main__":
    sys.exit(main())
