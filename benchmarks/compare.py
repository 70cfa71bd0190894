"""A/B timing of one benchmark: a git revision against this tree, runs alternating.

Run: ``.venv/bin/python benchmarks/compare.py REV [--bench NAME] [--pairs N] [-- ARGS...]``,
e.g. ``.venv/bin/python benchmarks/compare.py 8ab7007 --bench bench_sim -- --quick``.

REV is checked out into a temporary git worktree (``git worktree add --detach``, removed and
pruned afterwards whatever happens, also on Ctrl-C or SIGTERM). The benchmark
``benchmarks/NAME.py`` (default ``bench_sim``; ``NAME`` with or without ``.py``) is run with
this interpreter in the worktree and in this tree alternately — old, new, old, new … for N
pairs (default 3) — each with its tree as the working directory and first on ``PYTHONPATH``,
so that each imports its own code
(the benchmarks also put their own root first on ``sys.path``). Before the pairs each tree runs
the benchmark once, untimed (``--no-warmup`` skips it): numba caches compiled code per source
path, and the worktree's sources are new to it.

ARGS after ``--`` go to the benchmark; ``--json`` is added where the script has that option, and
the metrics are every float of its JSON object (nested keys joined by ``.``), targets left out;
without ``--json`` (a heuristic) each output line with a time (``12.3 ms``) gives one metric,
in seconds, named by the text before it. The
table gives each metric's median over the pairs in the old and the new tree and the ratio
new / old (below 1: the new tree is faster on a time). A benchmark's exit status 1 (a missed
target) is not an error.

Exit status 2, with one line, for an unknown REV, an unknown benchmark, one that REV does not
have, or a run that gives no metrics; 0 otherwise.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

__all__ = [
    "CompareError",
    "Runner",
    "Side",
    "bench_path",
    "compare",
    "flatten_metrics",
    "main",
    "medians",
    "parse_metrics",
    "ratio",
    "resolve_rev",
    "run_bench",
    "table",
    "worktree",
]

Runner = Callable[[Path, Sequence[str]], subprocess.CompletedProcess[str]]
"""Runs ``python ARGV`` in a tree (its root) and returns the finished process."""

_TIME = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?(?:e[-+]?\d+)?)\s*(ms|µs|us|s)(?![\w/])")
_UNIT_S = {"s": 1.0, "ms": 1e-3, "µs": 1e-6, "us": 1e-6}


class CompareError(Exception):
    """A problem the user can fix (unknown revision or benchmark, a run without metrics): its
    message is printed as one line and the exit status is 2."""


@dataclass(frozen=True)
class Side:
    """One side of the comparison.

    Attributes
    ----------
    label : str
        Its column heading (``"8ab7007"``, ``"this tree"``).
    tree : Path
        The root of its checkout.
    """

    label: str
    tree: Path


def _git(repo: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        ["git", "-C", str(repo), *args], capture_output=True, text=True, check=False
    )


def resolve_rev(repo: Path, rev: str) -> tuple[str, str]:
    """The full and the short hash of the commit ``rev`` names in ``repo``.

    Raises
    ------
    CompareError
        If ``rev`` names no commit.
    """
    full = None if rev.startswith("-") else _git(repo, "rev-parse", "--verify", "--quiet",
                                                 f"{rev}^{{commit}}")  # fmt: skip
    if full is None or full.returncode != 0:
        raise CompareError(f"unknown revision {rev!r}: git names no such commit in {repo}")
    commit = full.stdout.strip()
    return commit, _git(repo, "rev-parse", "--short", commit).stdout.strip()


def this_tree_label(repo: Path) -> str:
    """``"this tree"`` with its HEAD's short hash, and whether it has uncommitted changes."""
    head = _git(repo, "rev-parse", "--short", "HEAD").stdout.strip() or "no commit"
    dirty = _git(repo, "status", "--porcelain").stdout.strip()
    return f"this tree ({head}{', dirty' if dirty else ''})"


def bench_path(tree: Path, name: str) -> Path:
    """``benchmarks/NAME.py`` of ``tree`` (``name`` with or without ``.py``), a ``bench_*``
    script.

    Raises
    ------
    CompareError
        If ``tree`` has no such benchmark (the message lists those it has).
    """
    stem = name.removesuffix(".py")
    path = tree / "benchmarks" / f"{stem}.py"
    if re.fullmatch(r"bench_\w+", stem, re.ASCII) and path.is_file():
        return path
    known = sorted(p.stem for p in (tree / "benchmarks").glob("bench_*.py"))
    raise CompareError(f"unknown benchmark {name!r}: allowed {', '.join(known) or 'none'}")


@contextlib.contextmanager
def worktree(repo: Path, commit: str) -> Iterator[Path]:
    """A detached git worktree of ``commit`` in a temporary folder, removed on exit.

    Raises
    ------
    CompareError
        If git cannot add the worktree.
    """
    folder = Path(tempfile.mkdtemp(prefix="emd-compare-"))
    tree = folder / "tree"
    try:
        added = _git(repo, "worktree", "add", "--detach", str(tree), commit)
        if added.returncode != 0:
            raise CompareError(f"git worktree add failed: {added.stderr.strip()}")
        yield tree
    finally:
        _git(repo, "worktree", "remove", "--force", str(tree))
        _git(repo, "worktree", "prune")
        shutil.rmtree(folder, ignore_errors=True)


def run_bench(tree: Path, argv: Sequence[str]) -> subprocess.CompletedProcess[str]:
    """``sys.executable ARGV`` in ``tree``, with ``tree`` first on ``PYTHONPATH``; its stdout
    captured, its stderr passed through."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, (str(tree), env.get("PYTHONPATH"))))
    return subprocess.run(
        [sys.executable, *argv], cwd=tree, env=env, stdout=subprocess.PIPE, text=True, check=False
    )


def flatten_metrics(obj: object, prefix: str = "") -> dict[str, float]:
    """Every float of a JSON value, keyed by its path (``"speedup.hybrid"``); booleans,
    integers (counts, settings) and keys naming a target are left out."""
    if isinstance(obj, dict):
        out: dict[str, float] = {}
        for key, value in obj.items():
            if "target" not in str(key):
                out |= flatten_metrics(value, f"{prefix}{key}.")
        return out
    if isinstance(obj, float):
        return {prefix.removesuffix("."): obj}
    return {}


def _last_json_object(stdout: str) -> dict[str, object] | None:
    """The last JSON object of ``stdout`` that starts a line and runs to the end."""
    decoder = json.JSONDecoder()
    starts = [m.start(1) for m in re.finditer(r"^(\s*)\{", stdout, re.M)]
    for start in reversed(starts):
        try:
            obj, end = decoder.raw_decode(stdout, start)
        except json.JSONDecodeError:
            continue
        if isinstance(obj, dict) and not stdout[end:].strip():
            return obj
    return None


def _line_metrics(stdout: str) -> dict[str, float]:
    """One metric per line with a time: the text before it (the name) → seconds."""
    out: dict[str, float] = {}
    for line in stdout.splitlines():
        m = _TIME.search(line)
        name = line[: m.start()].strip(" :=,") if m else ""
        if m is None or not name:
            continue
        key, k = name, 1
        while key in out:
            k += 1
            key = f"{name} #{k}"
        out[key] = float(m.group(1)) * _UNIT_S[m.group(2)]
    return out


def parse_metrics(stdout: str) -> dict[str, float]:
    """A benchmark's metrics from its output: its JSON object's floats
    (:func:`flatten_metrics`) if it printed one last, else its lines with a time."""
    obj = _last_json_object(stdout)
    return flatten_metrics(obj) if obj is not None else _line_metrics(stdout)


def medians(runs: Sequence[dict[str, float]]) -> dict[str, float]:
    """Each metric's median over ``runs`` (the runs that have it), in order of appearance."""
    names = list(dict.fromkeys(name for run in runs for name in run))
    return {n: statistics.median(run[n] for run in runs if n in run) for n in names}


def ratio(old: float | None, new: float | None) -> float:
    """new / old, NaN where either is missing or old is 0 (or not finite)."""
    if old is None or new is None or old == 0 or not math.isfinite(old):
        return math.nan
    return new / old


def _cell(value: float | None, spec: str) -> str:
    return "–" if value is None or math.isnan(value) else format(value, spec)


def table(old: dict[str, float], new: dict[str, float], labels: tuple[str, str]) -> list[str]:
    """The lines of the table: metric, median old, median new, ratio new / old ("–" where a
    side lacks the metric); ``labels`` name the old and the new side."""
    names = list(dict.fromkeys([*old, *new]))
    heads = ["metric", f"median {labels[0]}", f"median {labels[1]}", "new / old"]
    rows = [heads] + [
        [n, _cell(old.get(n), ".4g"), _cell(new.get(n), ".4g"),
         _cell(ratio(old.get(n), new.get(n)), ".3f")]
        for n in names
    ]  # fmt: skip
    widths = [max(len(row[k]) for row in rows) for k in range(len(heads))]
    aligned = ([c.ljust(w) if k == 0 else c.rjust(w) for k, (c, w) in
                enumerate(zip(row, widths, strict=True))] for row in rows)  # fmt: skip
    return ["  ".join(cells) for cells in aligned]


def _bench_argv(script: Path, extra: Sequence[str]) -> list[str]:
    """The benchmark's command line: the script, ``extra``, and ``--json`` if it has one."""
    text = script.read_text(encoding="utf-8")
    has_json = '"--json"' in text or "bench_arguments(" in text
    wants = has_json and "--json" not in extra
    return [str(script), *extra, *(["--json"] if wants else [])]


def _measure(side: Side, argv: Sequence[str], runner: Runner, what: str) -> dict[str, float]:
    """One run of the benchmark on ``side``, parsed.

    Raises
    ------
    CompareError
        If the run printed no metrics.
    """
    print(f"[compare] {what}: {side.label}", file=sys.stderr, flush=True)
    proc = runner(side.tree, argv)
    metrics = parse_metrics(proc.stdout or "")
    if not metrics:
        raise CompareError(
            f"{Path(argv[0]).name} in {side.label} printed no metrics (exit {proc.returncode})"
        )
    return metrics


def compare(
    repo: Path,
    rev: str,
    bench: str,
    pairs: int,
    extra: Sequence[str] = (),
    runner: Runner = run_bench,
    warmup: bool = True,
) -> list[str]:
    """Run ``bench`` at ``rev`` and in ``repo``'s tree alternately; the report's lines.

    Parameters
    ----------
    repo : Path
        The root of this tree (a git checkout).
    rev : str
        The revision to compare with.
    bench : str
        ``benchmarks/BENCH.py`` (with or without ``.py``).
    pairs : int
        Old/new pairs timed (≥ 1).
    extra : sequence of str
        Arguments for the benchmark.
    runner : callable, optional
        Runs a command in a tree (:data:`Runner`; tests pass a fake).
    warmup : bool
        Run each tree once, untimed, before the pairs.

    Raises
    ------
    CompareError
        For an unknown revision or benchmark, or a run without metrics.
    """
    bench_path(repo, bench)  # an unknown name is refused before a worktree is made
    commit, short = resolve_rev(repo, rev)
    new = Side(this_tree_label(repo), repo)
    with worktree(repo, commit) as tree:
        old = Side(short, tree)
        try:
            argvs = {s.label: _bench_argv(bench_path(s.tree, bench), extra) for s in (old, new)}
        except CompareError as exc:
            raise CompareError(f"{exc} (at {short})") from None
        if warmup:
            for side in (old, new):
                _measure(side, argvs[side.label], runner, "warm-up, not timed")
        runs: dict[str, list[dict[str, float]]] = {old.label: [], new.label: []}
        for k in range(pairs):
            for side in (old, new):
                what = f"pair {k + 1}/{pairs}"
                runs[side.label].append(_measure(side, argvs[side.label], runner, what))
    name = Path(argvs[new.label][0]).name
    head = f"{name} {' '.join(extra)}".strip()
    lines = [f"{head}: {pairs} pair(s), old = {short} ({commit[:12]}), new = {new.label}", ""]
    return lines + table(medians(runs[old.label]), medians(runs[new.label]), (short, "this tree"))


def _arguments(argv: Sequence[str]) -> tuple[argparse.Namespace, list[str]]:
    """This script's options, and the benchmark's arguments (those after ``--``)."""
    argv = list(argv)
    cut = argv.index("--") if "--" in argv else len(argv)
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("rev", metavar="REV", help="the git revision to compare with")
    parser.add_argument("--bench", default="bench_sim", help="benchmarks/NAME.py (bench_sim)")
    parser.add_argument("--pairs", type=int, default=3, help="old/new pairs timed (3)")
    parser.add_argument("--no-warmup", action="store_true", help="skip the untimed first runs")
    args = parser.parse_args(argv[:cut])
    if args.pairs < 1:
        parser.error(f"--pairs {args.pairs}: allowed ≥ 1")
    return args, argv[cut + 1 :]


@contextlib.contextmanager
def _sigterm_exits() -> Iterator[None]:
    """SIGTERM (``kill``, a CI timeout) raises SystemExit here, as Ctrl-C raises
    KeyboardInterrupt: the running benchmark is killed and the worktree removed on the way out
    (Python's default for SIGTERM ends the process at once, leaving both behind)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def _exit(signum: int, _frame: object) -> None:
        raise SystemExit(128 + signum)

    previous = signal.signal(signal.SIGTERM, _exit)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def main(argv: Sequence[str] | None = None, repo: Path = ROOT, runner: Runner = run_bench) -> int:
    """The command line; returns the exit status (2 with a one-line message on an error)."""
    args, extra = _arguments(sys.argv[1:] if argv is None else argv)
    try:
        with _sigterm_exits():
            lines = compare(
                repo, args.rev, args.bench, args.pairs, extra, runner, not args.no_warmup
            )
    except CompareError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
