"""Sweeps: a configuration, its cells, the engines that run them, streamed results and resume.

A configuration (YAML, :func:`load_config`)::

    study: grasp                 # a study of secr_env.studies.cells.STUDIES
    grid:                        # every combination of these values is a cell...
      variant: [secr, ccecr]
      size_scale: [0.25, 0.5, 1.0, 2.0]
    fixed: {object: cylinder}    # ...with these settings
    seeds: 3                     # ...run once per seed (0, 1, 2; or a list)
    resources: {num_cpus: 1}     # per Ray task

Keys of ``grid`` and ``fixed`` are the study's inputs (:mod:`secr_env.studies.cells`):
settings, ``robot.<RobotParams field>`` and ``policy.<arg>``. Every cell is checked before the
sweep starts.

Output directory: ``sweep.json`` (the configuration, the number of cells, the software
versions), ``results.jsonl`` (one line per finished cell, appended and flushed as each one
finishes, in finishing order), and at the end ``results.csv`` (the table: one row per cell
and seed in cell order, with every input, every output, the status and error, and the
software versions; written atomically). A cell that raises is recorded with
``status="failed"`` and its error, and the sweep goes on.

Resume: running the same configuration into the same directory skips every cell already in
``results.jsonl`` (``retry_failed=True`` runs the failed ones again); a line cut short by a
kill is dropped. Another configuration in that directory is an error.

A progress bar (tqdm) counts the cells done and shows the failed ones and those pending
(submitted, running or queued).

Engines: ``local`` runs the cells one after another in this process; ``ray`` runs each cell as
a Ray task (``ray.init()`` on this machine with ``workers`` CPUs, or ``address`` to join a
cluster). A cell's result depends on its inputs only, so both engines give the same table.
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib.metadata
import itertools
import json
import os
import sys
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

from secr_env._io import check_output_dir, write_text_atomic
from secr_env.studies.cells import STUDIES, check_inputs

BACKENDS = ("local", "ray")
_CONFIG_KEYS = ("study", "grid", "fixed", "seeds", "resources")
_VERSIONED = ("secr-env", "mujoco", "numpy", "gymnasium")


@dataclasses.dataclass(frozen=True)
class SweepConfig:
    """A validated sweep configuration (see the module docstring)."""

    study: str
    grid: tuple[tuple[str, tuple[Any, ...]], ...]
    fixed: tuple[tuple[str, Any], ...] = ()
    seeds: tuple[int, ...] = (0,)
    num_cpus: float = 1.0

    def __post_init__(self) -> None:
        if self.study not in STUDIES:
            raise ValueError(f"invalid study={self.study!r}: allowed {sorted(STUDIES)}")
        if not self.seeds or any(
            isinstance(s, bool) or not isinstance(s, int) or s < 0 for s in self.seeds
        ):
            raise ValueError(f"invalid seeds={list(self.seeds)!r}: allowed integers >= 0")
        if len(set(self.seeds)) != len(self.seeds):
            raise ValueError(f"invalid seeds={list(self.seeds)!r}: repeated seed")
        for key, values in self.grid:
            if not values:
                raise ValueError(f"invalid grid entry {key!r}: allowed a non-empty list")
        both = {k for k, _ in self.grid} & {k for k, _ in self.fixed}
        if both:
            raise ValueError(f"keys in both grid and fixed: {sorted(both)}")
        if not (isinstance(self.num_cpus, int | float) and 0 < self.num_cpus <= 1024):
            raise ValueError(f"invalid resources.num_cpus={self.num_cpus!r}: allowed (0, 1024]")
        for inputs in self.cells():
            check_inputs(self.study, inputs)

    def cells(self) -> Iterator[dict[str, Any]]:
        """Every cell's inputs, in cell order: the grid's product (first key slowest), each
        with the fixed settings, then the seeds (fastest)."""
        keys = [k for k, _ in self.grid]
        for combo in itertools.product(*(v for _, v in self.grid)):
            for seed in self.seeds:
                yield {**dict(self.fixed), **dict(zip(keys, combo, strict=True)), "seed": seed}

    def as_dict(self) -> dict[str, Any]:
        return {
            "study": self.study,
            "grid": {k: list(v) for k, v in self.grid},
            "fixed": dict(self.fixed),
            "seeds": list(self.seeds),
            "resources": {"num_cpus": self.num_cpus},
        }


def config_from_dict(data: Any, source: str = "configuration") -> SweepConfig:
    """A :class:`SweepConfig` from a mapping (ValueError naming ``source`` and the key)."""
    if not isinstance(data, dict):
        raise ValueError(f"{source}: a sweep configuration must be a mapping")
    unknown = sorted(set(data) - set(_CONFIG_KEYS))
    if unknown:
        raise ValueError(f"{source}: unknown key(s) {unknown}: allowed {list(_CONFIG_KEYS)}")
    if "study" not in data:
        raise ValueError(f"{source}: 'study' is missing (one of {sorted(STUDIES)})")
    grid = data.get("grid") or {}
    fixed = data.get("fixed") or {}
    if not isinstance(grid, dict) or not all(isinstance(v, list) for v in grid.values()):
        raise ValueError(f"{source}: 'grid' must map input names to lists of values")
    if not isinstance(fixed, dict):
        raise ValueError(f"{source}: 'fixed' must map input names to values")
    seeds = data.get("seeds", 1)
    if isinstance(seeds, int) and not isinstance(seeds, bool):
        if seeds < 1:
            raise ValueError(f"{source}: seeds={seeds}: allowed a count >= 1 or a list")
        seeds = list(range(seeds))
    if not isinstance(seeds, list):
        raise ValueError(f"{source}: seeds must be a count or a list of integers")
    resources = data.get("resources") or {}
    if not isinstance(resources, dict) or set(resources) - {"num_cpus"}:
        raise ValueError(f"{source}: resources allows only num_cpus")
    try:
        return SweepConfig(
            study=data["study"],
            grid=tuple((str(k), tuple(v)) for k, v in grid.items()),
            fixed=tuple((str(k), v) for k, v in fixed.items()),
            seeds=tuple(seeds),
            num_cpus=resources.get("num_cpus", 1.0),
        )
    except ValueError as exc:
        raise ValueError(f"{source}: {exc}") from None


def load_config(path: str | os.PathLike[str]) -> SweepConfig:
    """The sweep configuration in the YAML file ``path`` (ValueError for a bad one)."""
    import yaml

    p = Path(path)
    if not p.is_file():
        raise ValueError(f"invalid config={os.fspath(path)!r}: no such file")
    try:
        data = yaml.safe_load(p.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        raise ValueError(f"{p}: not valid YAML: {' '.join(str(exc).split())}") from None
    return config_from_dict(data, str(p))


def cell_id(study: str, inputs: dict[str, Any]) -> str:
    """A stable id of a cell: the first 16 hex digits of the SHA-1 of its study and inputs."""
    text = json.dumps({"study": study, "inputs": inputs}, sort_keys=True, default=str)
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def software_versions() -> dict[str, str]:
    out = {"python": sys.version.split()[0]}
    for name in _VERSIONED:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "none"
    return out


def run_cell(study: str, inputs: dict[str, Any]) -> dict[str, Any]:
    """Run one cell: ``{"status", "outputs", "error", "wall_s"}``; an exception in the cell is
    caught and returned as ``status="failed"`` with a one-line error."""
    start = time.perf_counter()
    try:
        outputs = STUDIES[study](dict(inputs))
        status, error = "ok", None
    except Exception as exc:  # a failed cell is a result, not the end of the sweep
        outputs, status = {}, "failed"
        where = traceback.extract_tb(exc.__traceback__)[-1]
        error = f"{type(exc).__name__}: {exc} ({Path(where.filename).name}:{where.lineno})"
    return {
        "status": status,
        "outputs": outputs,
        "error": error,
        "wall_s": time.perf_counter() - start,
    }


@dataclasses.dataclass
class SweepResult:
    out_dir: Path
    rows: list[dict[str, Any]]  # every finished cell, in cell order
    ran: int  # cells run by this call
    skipped: int  # cells already finished (resume)
    failed: int  # failed cells in the table
    wall_s: float  # this call's wall time

    @property
    def table_path(self) -> Path:
        return self.out_dir / "results.csv"


def _read_rows(path: Path) -> list[dict[str, Any]]:
    """The complete lines of ``results.jsonl``; a torn last line (a kill mid-write) is dropped
    and the file rewritten without it."""
    if not path.is_file():
        return []
    text = path.read_text(encoding="utf-8")
    rows, good = [], []
    for line in text.splitlines(keepends=True):
        try:
            row = json.loads(line)
        except ValueError:
            continue
        if line.endswith("\n") and isinstance(row, dict) and "cell_id" in row:
            rows.append(row)
            good.append(line)
    if "".join(good) != text:
        write_text_atomic(path, "".join(good))
    return rows


def _append(path: Path, row: dict[str, Any]) -> None:
    line = json.dumps(row, sort_keys=True, default=str) + "\n"
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, line.encode())
        os.fsync(fd)
    finally:
        os.close(fd)


def _check_directory(out: Path, config: SweepConfig, n_cells: int) -> None:
    meta = out / "sweep.json"
    record = {"config": config.as_dict(), "cells": n_cells}
    if meta.is_file():
        try:
            old = json.loads(meta.read_text(encoding="utf-8"))
        except ValueError:
            old = None
        if not isinstance(old, dict) or old.get("config") != record["config"]:
            raise ValueError(
                f"invalid out={os.fspath(out)!r}: it holds a sweep of another configuration "
                "(resume needs the same one; choose another directory)"
            )
    write_text_atomic(meta, json.dumps({**record, "versions": software_versions()}, indent=2))


def table_rows(config: SweepConfig, rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Flat table rows (one per finished cell, in cell order): cell, cell_id, status, the
    inputs, the outputs, error and the software versions (no timings: the table of a sweep
    does not depend on the engine that ran it)."""
    by_id = {r["cell_id"]: r for r in rows}
    out = []
    for i, inputs in enumerate(config.cells()):
        r = by_id.get(cell_id(config.study, inputs))
        if r is None:
            continue
        flat: dict[str, Any] = {"cell": i, "cell_id": r["cell_id"], "status": r["status"]}
        flat.update({f"in.{k}": v for k, v in inputs.items()})
        flat.update({f"out.{k}": v for k, v in (r.get("outputs") or {}).items()})
        flat["error"] = r.get("error") or ""
        flat.update({f"version.{k}": v for k, v in (r.get("versions") or {}).items()})
        out.append(flat)
    return out


def write_table(path: Path, table: list[dict[str, Any]]) -> None:
    """``table`` as CSV (columns in first-seen order; missing values empty), atomically."""
    import csv
    import io

    columns: list[str] = []
    for row in table:
        columns.extend(k for k in row if k not in columns)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for row in table:
        writer.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in columns})
    write_text_atomic(path, buf.getvalue())


def _progress(total: int, initial: int, enabled: bool) -> Any:
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, initial=initial, unit="cell", dynamic_ncols=True)


def run_sweep(
    config: SweepConfig,
    out_dir: str | os.PathLike[str],
    *,
    backend: str = "local",
    address: str | None = None,
    workers: int | None = None,
    retry_failed: bool = False,
    progress: bool = True,
) -> SweepResult:
    """Run (or resume) ``config`` into ``out_dir``; see the module docstring.

    ``workers``: CPUs of the local Ray instance (default: all; ignored with ``address``).
    """
    if backend not in BACKENDS:
        raise ValueError(f"invalid backend={backend!r}: allowed one of {list(BACKENDS)}")
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise ValueError(f"invalid workers={workers!r}: allowed an integer >= 1")
    if backend == "local" and address is not None:
        raise ValueError("address is for backend='ray'")
    if backend == "ray":
        import importlib.util

        if importlib.util.find_spec("ray") is None:
            raise ValueError("backend='ray' needs Ray: pip install 'secr-env[sweep]'")
    out = check_output_dir(out_dir, "out")
    cells = list(config.cells())
    out.mkdir(parents=True, exist_ok=True)
    _check_directory(out, config, len(cells))
    log = out / "results.jsonl"
    previous = _read_rows(log)
    keep = {r["cell_id"]: r for r in previous if r["status"] == "ok" or not retry_failed}
    ids = [cell_id(config.study, c) for c in cells]
    todo = [(i, c) for i, c in enumerate(cells) if ids[i] not in keep]
    if retry_failed and len(keep) != len(previous):
        write_text_atomic(log, "".join(json.dumps(r, sort_keys=True) + "\n" for r in keep.values()))
    versions = software_versions()
    bar = _progress(len(cells), len(cells) - len(todo), progress)
    failed = sum(r["status"] == "failed" for r in keep.values())
    start = time.perf_counter()

    def finished(i: int, result: dict[str, Any], in_flight: int) -> None:
        """Record cell ``i``'s result; ``in_flight``: cells submitted and not finished (running
        or queued), shown on the progress bar as ``pending``."""
        nonlocal failed
        row = {"cell": i, "cell_id": ids[i], "study": config.study, "inputs": cells[i]}
        row.update(result, versions=versions)
        _append(log, row)
        keep[ids[i]] = row
        failed += result["status"] == "failed"
        if bar is not None:
            bar.update(1)
            bar.set_postfix(failed=failed, pending=in_flight)

    try:
        if backend == "local":
            for i, inputs in todo:
                finished(i, run_cell(config.study, inputs), 0)
        elif todo:
            _run_on_ray(config, todo, finished, address, workers)
    finally:
        if bar is not None:
            bar.close()
    rows = [keep[i] for i in ids if i in keep]
    write_table(out / "results.csv", table_rows(config, rows))
    return SweepResult(
        out, rows, len(todo), len(cells) - len(todo), failed, time.perf_counter() - start
    )


def _run_on_ray(
    config: SweepConfig,
    todo: list[tuple[int, dict[str, Any]]],
    finished: Callable[[int, dict[str, Any], int], None],
    address: str | None,
    workers: int | None,
) -> None:
    """Run ``todo`` (cell index, inputs) as Ray tasks; ``finished`` gets each result as it
    comes. Starts (and shuts down) a local Ray instance unless one is running."""
    import logging

    import ray

    started_here = not ray.is_initialized()
    if started_here:
        kwargs: dict[str, Any] = {
            "include_dashboard": False,
            "log_to_driver": False,
            "logging_level": logging.ERROR,
        }
        if address is not None:
            ray.init(address=address, **kwargs)
        else:
            ray.init(num_cpus=workers or os.cpu_count() or 1, **kwargs)
    try:
        remote = ray.remote(num_cpus=config.num_cpus, max_retries=0)(run_cell)
        pending = {remote.remote(config.study, inputs): i for i, inputs in todo}
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                i = pending.pop(ref)
                try:
                    result = ray.get(ref)
                except Exception as exc:  # the worker died: the cell failed
                    result = {
                        "status": "failed",
                        "outputs": {},
                        "error": f"{type(exc).__name__}: {exc}".splitlines()[0],
                        "wall_s": None,
                    }
                finished(i, result, len(pending))
    finally:
        if started_here:
            ray.shutdown()
