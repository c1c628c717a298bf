"""The repository stands alone: nothing in the product or its tests reads files beside it."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# a path into a sibling directory of the checkout, e.g. ../shared or parents[3] / "shared"
OUTSIDE = re.compile(r"""\.\./shared|["']shared["']\s*[/)]|/\s*["']shared["']""")


def test_no_source_or_test_file_reads_the_developers_shared_folder():
    offenders = [
        f"{path.relative_to(ROOT)}:{number}"
        for folder in ("src", "tests", "benchmarks", "examples")
        for path in sorted((ROOT / folder).rglob("*.py"))
        if path != Path(__file__).resolve()
        for number, line in enumerate(path.read_text().splitlines(), 1)
        if OUTSIDE.search(line)
    ]
    assert offenders == [], f"files outside the repository are read at {offenders}"


def test_the_reference_data_ships_with_its_provenance():
    data = ROOT / "tests" / "data"
    assert (data / "dft_crossframework_1d.json").stat().st_size > 100_000
    assert "Jgocunha/dynamic-field-theory-software" in (data / "README.md").read_text()
