"""benchmarks/compare.py without a real benchmark: its parsing of a benchmark's output, the
medians and ratios of its table, its order of runs and its error paths — on a tiny git
repository whose fake benchmark prints a JSON line, run by a fake runner or for real (a
subprocess of a few milliseconds), each tree importing its own code."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

import pytest

from benchmarks import compare
from benchmarks.compare import (
    CompareError,
    bench_path,
    flatten_metrics,
    medians,
    parse_metrics,
    ratio,
    table,
)
from tests.waiting import wait_until

REPO = Path(__file__).resolve().parents[1]

FAKE_BENCH = """\
import json, sys
from pathlib import Path
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from pkg.speed import SECONDS
print("fake benchmark")
print(f"  run {SECONDS * 1e3:.1f} ms")
if "--json" in sys.argv:
    print(json.dumps({"run_s": SECONDS, "args": sys.argv[1:], "target_s": 1.0, "ok": True}))
"""


def _git(repo: Path, *args: str) -> str:
    done = subprocess.run(
        ["git", "-C", str(repo), *args], capture_output=True, text=True, check=True
    )
    return done.stdout.strip()


@pytest.fixture
def fake_repo(tmp_path: Path) -> tuple[Path, str]:
    """A git repository whose commit has ``pkg.speed.SECONDS = 2.0`` and whose tree (dirty)
    has 1.0, with ``benchmarks/bench_fake.py`` printing it; (root, the commit's hash)."""
    repo = tmp_path / "repo"
    (repo / "benchmarks").mkdir(parents=True)
    (repo / "pkg").mkdir()
    (repo / "pkg" / "__init__.py").write_text("")
    (repo / "pkg" / "speed.py").write_text("SECONDS = 2.0\n")
    (repo / "benchmarks" / "bench_fake.py").write_text(FAKE_BENCH)
    _git(repo.parent, "init", "-q", str(repo))
    _git(repo, "add", ".")
    who = ("-c", "user.name=test", "-c", "user.email=test@example.invalid")
    _git(repo, *who, "commit", "-q", "-m", "old")
    (repo / "pkg" / "speed.py").write_text("SECONDS = 1.0\n")
    return repo, _git(repo, "rev-parse", "HEAD")


def test_the_json_object_s_floats_are_the_metrics() -> None:
    """Nested keys joined by '.', targets, booleans and integers (settings) left out; the last
    JSON object wins, one line or indented over several."""
    doc = {"sim_s": {"passive": 0.004, "hybrid": 0.005}, "sim_target_s": 0.005, "ok": False,
           "repeats": 5, "sweep_s": 0.1, "per": {"a": {"b": 2.5}}, "label": "x"}  # fmt: skip
    want = {"sim_s.passive": 0.004, "sim_s.hybrid": 0.005, "sweep_s": 0.1, "per.a.b": 2.5}
    assert flatten_metrics(doc) == want
    out = "header\n  (a) 4.00 ms\n" + json.dumps({"sweep_s": 9.0}) + "\n" + json.dumps(doc)
    assert parse_metrics(out + "\n") == want
    assert parse_metrics("report\n" + json.dumps(doc, indent=2) + "\n") == want


def test_without_json_each_line_with_a_time_is_a_metric() -> None:
    out = (
        "EMD benchmark\n"
        "      passive      4.25 ms   target ≤ 5 ms  [OK]\n"
        "      passive      3.00 ms\n"
        "(c) paper sweep: 120 µs\n"
        "speed 20 m/s, 2000 steps\n"
        "cold start 1.5 s\n"
        "{not json\n"
    )
    got = parse_metrics(out)
    assert got == pytest.approx(
        {"passive": 4.25e-3, "passive #2": 3e-3, "(c) paper sweep": 120e-6, "cold start": 1.5}
    )
    assert parse_metrics("nothing timed here\n") == {}


def test_medians_and_ratios() -> None:
    runs = [{"a": 1.0, "b": 4.0}, {"a": 3.0}, {"a": 2.0, "b": 6.0, "c": 1.0}]
    assert medians(runs) == {"a": 2.0, "b": 5.0, "c": 1.0}
    assert ratio(2.0, 1.0) == 0.5
    assert all(math.isnan(ratio(*pair)) for pair in ((0.0, 1.0), (None, 1.0), (1.0, None)))
    lines = table({"a": 2.0, "old_only": 1.0}, {"a": 1.5, "new_only": 3.0}, ("abc1234", "new"))
    assert lines[0].split() == ["metric", "median", "abc1234", "median", "new", "new", "/", "old"]
    assert lines[1].split() == ["a", "2", "1.5", "0.750"]
    assert lines[2].split() == ["old_only", "1", "–", "–"]
    assert lines[3].split() == ["new_only", "–", "3", "–"]
    assert len({len(line) for line in lines}) == 1, "columns aligned"


def test_a_benchmark_is_named_with_or_without_py(fake_repo: tuple[Path, str]) -> None:
    repo, _ = fake_repo
    script = repo / "benchmarks" / "bench_fake.py"
    assert bench_path(repo, "bench_fake") == bench_path(repo, "bench_fake.py") == script
    for bad in ("bench_nope", "../pkg/speed", "bench_fake/../../pkg/speed", ""):
        with pytest.raises(CompareError, match=r"unknown benchmark .*: allowed bench_fake$"):
            bench_path(repo, bad)
    assert bench_path(REPO, "bench_sim") == REPO / "benchmarks" / "bench_sim.py"
    for not_a_benchmark in ("_timing", "compare", "__init__"):  # files there, not benchmarks
        with pytest.raises(CompareError, match="unknown benchmark"):
            bench_path(REPO, not_a_benchmark)


def test_runs_alternate_after_a_warm_up_and_the_worktree_is_removed(
    fake_repo: tuple[Path, str],
) -> None:
    """warm-up old, warm-up new, then old, new for each pair; the benchmark's arguments with
    --json added; old is REV's tree (a temporary worktree, gone afterwards)."""
    repo, commit = fake_repo
    calls: list[tuple[Path, list[str]]] = []

    def runner(tree: Path, argv: Sequence[str]) -> subprocess.CompletedProcess[str]:
        calls.append((tree, list(argv)))
        seconds = 1.0 if tree == repo else 2.0 + 0.1 * len(calls)
        out = json.dumps({"run_s": seconds})
        return subprocess.CompletedProcess(list(argv), 1, out + "\n")  # 1: a missed target

    lines = compare.compare(repo, commit[:7], "bench_fake.py", 2, ["--quick"], runner)
    trees = [tree for tree, _ in calls]
    assert len(calls) == 6 and trees[1::2] == [repo] * 3
    old_tree = trees[0]
    assert set(trees[0::2]) == {old_tree} and old_tree != repo
    assert all(argv == [str(tree / "benchmarks/bench_fake.py"), "--quick", "--json"]
               for tree, argv in calls)  # fmt: skip
    assert not old_tree.exists()
    assert _git(repo, "worktree", "list").count("\n") == 0, "only the main tree is left"
    short = _git(repo, "rev-parse", "--short", commit)
    assert lines[0].startswith(f"bench_fake.py --quick: 2 pair(s), old = {short} ")
    assert "new = this tree (" in lines[0] and ", dirty)" in lines[0]
    # timed old runs (calls 3 and 5): 2.3 and 2.5 s, median 2.4; new 1.0
    assert lines[-1].split() == ["run_s", "2.4", "1", "0.417"]


def test_each_tree_imports_its_own_code(
    fake_repo: tuple[Path, str], capsys: pytest.CaptureFixture[str]
) -> None:
    """The real runner: REV's worktree runs its SECONDS = 2.0, this tree its 1.0."""
    repo, commit = fake_repo
    assert compare.main([commit, "--bench", "bench_fake", "--pairs", "1"], repo=repo) == 0
    out, err = capsys.readouterr()
    assert out.splitlines()[-1].split() == ["run_s", "2", "1", "0.500"]
    assert "warm-up, not timed" in err and "pair 1/1" in err
    assert _git(repo, "worktree", "list").count("\n") == 0


def test_an_unknown_revision_exits_2_with_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert compare.main(["no-such-revision-0123"], repo=REPO) == 2
    out, err = capsys.readouterr()
    assert out == ""
    want = f"error: unknown revision 'no-such-revision-0123': git names no such commit in {REPO}"
    assert err == want + "\n"


def test_an_unknown_benchmark_exits_2_before_a_worktree_is_made(
    capsys: pytest.CaptureFixture[str],
) -> None:
    before = _git(REPO, "worktree", "list")
    assert compare.main(["HEAD", "--bench", "bench_nope"], repo=REPO) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: unknown benchmark 'bench_nope': allowed ") and "bench_sim" in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert _git(REPO, "worktree", "list") == before


def test_a_benchmark_rev_does_not_have_exits_2(
    fake_repo: tuple[Path, str], capsys: pytest.CaptureFixture[str]
) -> None:
    repo, commit = fake_repo
    (repo / "benchmarks" / "bench_new.py").write_text(FAKE_BENCH)

    def runner(tree: Path, argv: Sequence[str]) -> subprocess.CompletedProcess[str]:
        raise AssertionError("nothing is run")

    assert compare.main([commit, "--bench", "bench_new"], repo=repo, runner=runner) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: unknown benchmark 'bench_new': allowed bench_fake (at ")
    assert _git(repo, "worktree", "list").count("\n") == 0


def test_a_run_without_metrics_exits_2(
    fake_repo: tuple[Path, str], capsys: pytest.CaptureFixture[str]
) -> None:
    repo, commit = fake_repo

    def runner(tree: Path, argv: Sequence[str]) -> subprocess.CompletedProcess[str]:
        return subprocess.CompletedProcess(list(argv), 3, "Traceback: it broke\n")

    assert compare.main([commit, "--bench", "bench_fake"], repo=repo, runner=runner) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[-1].startswith("error: bench_fake.py in ") and err[-1].endswith(
        "printed no metrics (exit 3)"
    )


def test_pairs_below_one_are_refused() -> None:
    with pytest.raises(SystemExit) as exc:
        compare.main(["HEAD", "--pairs", "0"], repo=REPO)
    assert exc.value.code == 2


def test_the_script_runs_as_a_command() -> None:
    """``python benchmarks/compare.py`` (no package import): an unknown revision, exit 2."""
    done = subprocess.run(
        [sys.executable, str(REPO / "benchmarks" / "compare.py"), "no-such-revision-0123"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2 and done.stderr.startswith("error: unknown revision")


def test_sigterm_kills_the_benchmark_and_removes_the_worktree(fake_repo: tuple[Path, str]) -> None:
    """``kill`` (or a CI timeout) during a run: the benchmark's process ends and the worktree
    is removed, as on Ctrl-C (Python's default for SIGTERM left both behind)."""
    repo, _ = fake_repo
    (repo / "benchmarks" / "bench_slow.py").write_text(
        "import os, pathlib, sys, time\n"
        "pathlib.Path(sys.argv[-1]).write_text(str(os.getpid()))\n"
        "time.sleep(120)\n"
    )
    _git(repo, "add", "benchmarks/bench_slow.py")
    who = ("-c", "user.name=test", "-c", "user.email=test@example.invalid")
    _git(repo, *who, "commit", "-q", "-m", "slow")
    commit = _git(repo, "rev-parse", "HEAD")
    pid_file = repo.parent / "bench.pid"
    argv = [commit, "--bench", "bench_slow", "--no-warmup", "--", str(pid_file)]
    code = (
        "import sys; from pathlib import Path; from benchmarks import compare; "
        f"sys.exit(compare.main({argv!r}, repo=Path({str(repo)!r})))"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], cwd=REPO)
    try:
        wait_until(lambda: pid_file.exists() and pid_file.read_text(), 60, "the benchmark's pid")
        bench_pid = int(pid_file.read_text())
        assert _git(repo, "worktree", "list").count("\n") == 1  # REV's worktree is there
        proc.terminate()
        assert proc.wait(30) == 128 + signal.SIGTERM
    finally:
        proc.kill()
    assert _git(repo, "worktree", "list").count("\n") == 0, "the worktree was left"
    with pytest.raises(ProcessLookupError):
        os.kill(bench_pid, 0)
