"""``beadpath study``: run, resume, export and report studies (typer sub-app).

Also ``python -m beadpath.study`` (see :mod:`beadpath.study.__main__`).
"""

from __future__ import annotations

import shlex
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape

from beadpath.cli.common import Force, bad_input
from beadpath.cli.common import console as _out
from beadpath.errors import InvalidInputError
from beadpath.outputs import check_dir, check_files, writing

#: Most seeds per point (:data:`beadpath.study.config.MAX_SEEDS`, kept equal by a test;
#: the config module is imported when a command runs).
MAX_SEEDS = 100_000

__all__ = ["study_app"]

study_app = typer.Typer(
    help="Run the paper's study or your own: resumable, parallel, on Dask.",
    no_args_is_help=True,
    rich_markup_mode=None,
)
#: The progress bar's console (stderr, its own width).
_err = Console(stderr=True)

Out = Annotated[Path, typer.Option("--out", "-o", help="Study directory (study.sqlite, figures, report).")]
Workers = Annotated[
    int | None, typer.Option("--workers", "-j", help="Local worker processes (default: all cores).")
]
Executor = Annotated[str, typer.Option("--executor", help="process (default), serial or dask.")]
Scheduler = Annotated[str | None, typer.Option("--scheduler", help="Dask scheduler address tcp://HOST:PORT.")]
DaskWorkers = Annotated[
    int | None, typer.Option("--dask-workers", help="Start a local Dask cluster of N workers.")
]
Seeds = Annotated[
    int | None,
    typer.Option("--seeds", min=1, max=MAX_SEEDS, help=f"Override the seeds per point (<= {MAX_SEEDS})."),
]
Quick = Annotated[bool, typer.Option("--quick", help="A smoke run: 4 seeds per point.")]
Report = Annotated[
    bool, typer.Option("--report/--no-report", help="Write figures and report.md/html after the run.")
]
ProgressOpt = Annotated[bool, typer.Option("--progress/--no-progress", help="Show the progress bar.")]

#: Seeds per point of ``--quick``.
QUICK_SEEDS = 4
#: The files a study run writes into its directory (besides figures/).
STUDY_FILES: tuple[str, ...] = (
    "study.sqlite",
    "study.sqlite-wal",
    "study.sqlite-shm",
    "study.yaml",
    "report.md",
    "report.html",
    "report.fingerprint.json",
)


def _run(
    cfg_path: Path,
    resume_cmd: str,
    out: Path,
    workers: int | None,
    executor: str,
    scheduler: str | None,
    dask_workers: int | None,
    seeds: int | None,
    quick: bool,
    report: bool,
    progress: bool,
) -> None:
    from beadpath.study.config import load_config
    from beadpath.study.executors import SerialExecutor, check_options, make_executor
    from beadpath.study.runner import run_study

    with bad_input():
        check_dir(out, STUDY_FILES, (cfg_path,))
        cfg = load_config(cfg_path)
        if quick or seeds:
            cfg = cfg.with_seeds(seeds or QUICK_SEEDS)
        check_options(executor, workers, dask_workers)
        # a finished study has nothing to run: no workers are started
        done = _done(cfg, out)
        ex = SerialExecutor() if done else make_executor(executor, workers, scheduler, dask_workers)
    try:
        with bad_input(), _writing(out):
            summary = run_study(cfg, out, ex, progress=progress, console=_err)
    finally:
        ex.close()
    if summary.already_complete:
        _out.print(
            f"{summary.total} trials: {summary.skipped} already done, 0 run (the store records this "
            "study as finished with this config and code)",
            highlight=False,
        )
    else:
        cost = ""
        if summary.task_overhead_s > 0:
            cost = (
                f"; {summary.task_overhead_s * 1e3:.1f} ms per batch through the scheduler, "
                f"batches of ~{summary.batch_s:.2f} s"
            )
        _out.print(
            f"{summary.total} trials: {summary.skipped} already done, {summary.ran} run in "
            f"{summary.elapsed_s:.1f} s ({summary.rate:,.0f} trials/s, {escape(summary.executor)}{cost})",
            highlight=False,
        )
    if summary.interrupted:
        _out.print(
            f"interrupted: finished trials are saved in {out / 'study.sqlite'}; resume with:\n  {resume_cmd}",
            highlight=False,
        )
        raise typer.Exit(code=130)
    if report:
        _report(out, rebuild=False)


def _report(out: Path, rebuild: bool) -> None:
    """Write the report of ``out`` and its fingerprint; unless ``rebuild``, only when the
    store, config or code changed since the last one (:mod:`beadpath.study.fingerprint`)."""
    from beadpath.study import fingerprint

    with bad_input(), _writing(out):
        if not rebuild and fingerprint.report_is_current(out):
            _out.print(
                f"report up to date: {escape(str(out / 'report.md'))} and report.html (the store and "
                f"config are unchanged since they were written; `beadpath study report "
                f"{escape(shlex.quote(str(out)))}` rebuilds them)",
                highlight=False,
            )
            return
        from beadpath.study.report import write_report

        paths = write_report(out)
        fingerprint.save(out)
    _out.print(f"wrote {paths['md']} and {paths['html']}", highlight=False)


def _done(cfg: object, out: Path) -> bool:
    """True when ``out`` holds a finished run of ``cfg`` (see :func:`~beadpath.study.runner.is_complete`)."""
    import sqlite3

    from beadpath.study.runner import is_complete

    try:
        return is_complete(cfg, out)  # type: ignore[arg-type]
    except (OSError, sqlite3.Error):
        return False  # the run itself says what is wrong


@contextmanager
def _writing(out: Path) -> Iterator[None]:
    """Write errors inside the study directory (files or its database) as bad input."""
    import sqlite3

    with writing(out):
        try:
            yield
        except sqlite3.OperationalError as exc:
            raise InvalidInputError(f"cannot write {out / 'study.sqlite'}: {exc}") from None


def _resume(fallback: list[str]) -> str:
    """The command that resumes this run: the command line as given (it is idempotent)."""
    argv = sys.argv[1:]
    if len(argv) >= 2 and argv[0] == "study":
        return "beadpath " + shlex.join(argv)
    return "beadpath study " + shlex.join(fallback)


@study_app.command("run")
def run(
    config: Annotated[Path, typer.Argument(metavar="STUDY.yaml", help="Study config.")],
    out: Out = Path("study-out"),
    workers: Workers = None,
    executor: Executor = "process",
    scheduler: Scheduler = None,
    dask_workers: DaskWorkers = None,
    seeds: Seeds = None,
    quick: Quick = False,
    report: Report = True,
    progress: ProgressOpt = True,
) -> None:
    """Run (or resume) the study in STUDY.yaml into --out; then write the report."""
    resume = _resume(["run", str(config), "--out", str(out)])
    _run(config, resume, out, workers, executor, scheduler, dask_workers, seeds, quick, report, progress)


@study_app.command("paper")
def paper(
    out: Out = Path("study-paper"),
    workers: Workers = None,
    executor: Executor = "process",
    scheduler: Scheduler = None,
    dask_workers: DaskWorkers = None,
    seeds: Seeds = None,
    quick: Quick = False,
    report: Report = True,
    progress: ProgressOpt = True,
) -> None:
    """Run (or resume) the paper's whole study (the config shipped in the package)."""
    from beadpath.study.config import paper_config_path

    extra = ["--seeds", str(seeds)] if seeds else (["--quick"] if quick else [])
    resume = _resume(["paper", "--out", str(out), *extra])
    cfg = paper_config_path()
    _run(cfg, resume, out, workers, executor, scheduler, dask_workers, seeds, quick, report, progress)


@study_app.command("report")
def report_cmd(directory: Annotated[Path, typer.Argument(metavar="DIR", help="Study directory.")]) -> None:
    """(Re)write figures, tables, report.md and report.html of a study directory."""
    with bad_input():
        check_dir(directory, ("report.md", "report.html", "report.fingerprint.json"))
    _report(directory, rebuild=True)


@study_app.command("export")
def export(
    directory: Annotated[Path, typer.Argument(metavar="DIR", help="Study directory.")],
    fmt: Annotated[str, typer.Option("--format", "-f", help="csv or parquet.")] = "csv",
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="File (default DIR/trials.FORMAT).")
    ] = None,
    force: Force = False,
) -> None:
    """Export every trial row to CSV or Parquet."""
    from beadpath.study.export import export_rows

    with bad_input():
        target = output or directory / f"trials.{fmt}"
        inputs = tuple(directory / n for n in STUDY_FILES[:4])
        check_files([target], inputs, force=force)
        with writing(target):
            path = export_rows(directory, fmt, target)
    _out.print(f"wrote {path}", highlight=False)
