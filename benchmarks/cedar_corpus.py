"""Load and run every cedar architecture file under a directory; report what works.

Run: ``python benchmarks/cedar_corpus.py DIR [--steps 200] [--backend numpy|numba]``.
``DIR`` holds cedar JSON files, e.g. exported from a snapshot of cedar's own repository::

    git -C <mirror of cedar/cedar> archive HEAD resources examples tests | tar -x -C DIR

or, from a snapshot that lacks its large binary files (``git archive`` then stops at the first
missing blob), the JSON files one by one::

    cd <mirror>; for f in $(git ls-tree -r --name-only HEAD resources examples tests |
        grep json$); do mkdir -p "DIR/$(dirname "$f")"; git show "HEAD:$f" > "DIR/$f"; done

(the files are third-party data: keep them out of this repository). JSON files that are not
architectures (robot configurations, editor settings) are skipped. Each architecture is loaded
as it is (``unknown="error"``), else with its unsupported steps as placeholders
(``unknown="external"``), then compiled and run for ``--steps`` Euler steps from rest with the
file's own noise. A run *diverges* when an activation leaves +-1e6 or stops being finite.
Every file that loads is also saved with ``save_cedar`` and loaded again; the *round trip* is
lossless when both architectures have the same elements (names, types, shapes, parameters),
connections (source, target, slot, read, couplings and their parameters), dt and unsupported
steps (``intentio.dft.cedar.compare.differences``). Prints one Markdown row per file, totals,
and the unsupported step types by number of files.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
import warnings
from collections import Counter
from pathlib import Path

import numpy as np

from intentio.dft import CedarFormatError, DFTError, UnsupportedStepError, load_cedar, save_cedar
from intentio.dft.cedar.compare import differences

LIMIT = 1e6


def is_architecture(path: Path) -> bool:
    """A JSON object with steps or groups at its top (what cedar writes for architectures)."""
    try:
        document = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return False
    return isinstance(document, dict) and any(
        k in document for k in ("steps", "groups", "networks")
    )


def first_line(exc: BaseException) -> str:
    text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return text.split(": ", 1)[-1][:110].replace("|", "/")


def try_file(path: Path, steps: int, backend: str) -> dict:
    """Load, compile and run one file; a dict of what happened."""
    row: dict = {"file": path, "unsupported": []}
    start = time.perf_counter()
    try:
        arch = load_cedar(path)
        row["load"] = "as is"
    except UnsupportedStepError as exc:
        row["unsupported"] = [t for _, t, _ in exc.steps]
        try:
            arch = load_cedar(path, unknown="external")
            row["load"] = "external"
        except CedarFormatError as inner:
            row.update(load="fails", error=first_line(inner))
            return row
        except Exception as inner:  # a bug of the engine: report it, keep going
            row.update(load="crashes", error=f"{type(inner).__name__}: {first_line(inner)}")
            return row
    except CedarFormatError as exc:
        row.update(load="fails", error=first_line(exc))
        return row
    except Exception as exc:  # a bug of the engine: report it, keep going
        row.update(load="crashes", error=f"{type(exc).__name__}: {first_line(exc)}")
        return row
    row["load ms"] = (time.perf_counter() - start) * 1e3
    row["elements"] = len(arch)
    row["dt"] = arch.dt
    row["round trip"] = round_trip(arch, "external" if row["unsupported"] else "error")
    arch.backend = backend
    start = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            arch.compile()
            arch.run(steps=steps)
    except DFTError as exc:
        row.update(run="fails", error=first_line(exc))
        return row
    except Exception as exc:  # a bug of the engine: report it, keep going
        row.update(run="crashes", error=f"{type(exc).__name__}: {first_line(exc)}")
        return row
    row["run ms"] = (time.perf_counter() - start) * 1e3
    states = [np.asarray(e.activation) for e in arch if e.has_state]
    finite = all(np.all(np.isfinite(s)) and np.all(np.abs(s) < LIMIT) for s in states)
    row["run"] = "runs" if finite else "diverges"
    return row


def round_trip(arch, unknown: str) -> str:
    """'lossless', or what a save and a second load changed (before the run)."""
    with tempfile.TemporaryDirectory() as scratch:
        try:
            again = load_cedar(save_cedar(arch, Path(scratch) / "again.json"), unknown=unknown)
        except Exception as exc:  # a file the writer cannot write or read back: say so
            return f"fails: {type(exc).__name__}: {first_line(exc)}"
    found = differences(arch, again, limit=1)
    return "lossless" if not found else f"differs: {found[0][:100].replace('|', '/')}"


def backend_difference(path: Path, load: str, steps: int) -> tuple[float, int]:
    """Largest difference of any state between the numpy and numba runs of one file, and the
    threads the numba backend stepped it on (independent sub-networks share the cores)."""
    unknown = "external" if load == "external" else "error"
    runs = []
    for backend in ("numpy", "numba"):
        arch = load_cedar(path, unknown=unknown)
        arch.backend = backend
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            arch.run(steps=steps)
        runs.append({e.name: np.array(e.activation) for e in arch if e.has_state})
    difference = max(
        (float(np.max(np.abs(runs[0][k] - runs[1][k]), initial=0.0)) for k in runs[0]), default=0.0
    )
    return difference, arch._stepper.parts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", type=Path)
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--backend", default="numpy", choices=["numpy", "numba"])
    parser.add_argument(
        "--compare",
        action="store_true",
        help="also run on the numba backend; report the difference",
    )
    args = parser.parse_args()
    files = sorted(p for p in args.directory.rglob("*.json") if is_architecture(p))
    rows = [try_file(p, args.steps, args.backend) for p in files]
    if args.compare:
        for r in rows:
            if r.get("run") == "runs":
                r["difference"], r["threads"] = backend_difference(r["file"], r["load"], args.steps)
    print(f"## cedar files under {args.directory} ({args.steps} steps, {args.backend})\n")
    print(
        "| file | load | elements | dt ms | run | load ms | run ms | numba diff | numba threads "
        "| round trip | note |"
    )
    print("|---|---|---:|---:|---|---:|---:|---:|---:|---|---|")
    for r in rows:
        name = r["file"].relative_to(args.directory)
        note = r.get("error", "")
        if r["unsupported"] and not note:
            note = "placeholders: " + ", ".join(
                sorted({t.rsplit(".", 1)[-1] for t in r["unsupported"]})
            )
        difference = f"{r['difference']:.1e}" if "difference" in r else ""
        print(
            f"| {name} | {r['load']} | {r.get('elements', '')} | {r.get('dt', '')} | "
            f"{r.get('run', '')} | {r.get('load ms', 0):.0f} | {r.get('run ms', 0):.0f} | "
            f"{difference} | {r.get('threads', '')} | {r.get('round trip', '')} | {note} |"
        )
    loads = Counter(r["load"] for r in rows)
    runs = Counter(r.get("run", "not run") for r in rows)
    print(
        f"\n{len(rows)} architecture files: {loads['as is']} load as they are, "
        f"{loads['external']} with unknown='external', {loads['fails']} do not load"
        f" ({loads['crashes']} crash); "
        f"{runs['runs']} run {args.steps} steps, {runs['diverges']} diverge, "
        f"{runs['fails']} fail at compile or run time; "
        f"{sum(r.get('round trip') == 'lossless' for r in rows)} of the "
        f"{loads['as is'] + loads['external']} that load round-trip losslessly "
        "(load -> save_cedar -> load)."
    )
    by_type = Counter(t for r in rows for t in set(r["unsupported"]))
    if by_type:
        print("\n| unsupported step type | files |")
        print("|---|---:|")
        for step_type, count in by_type.most_common():
            print(f"| {step_type} | {count} |")


if __name__ == "__main__":
    main()
