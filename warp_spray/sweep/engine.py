"""Run the cases of one or more sweeps on a Dask distributed cluster.

Dask distributed (not a process pool) because the same code then runs on this machine's
cores, on a GPU machine's cards or on a cluster someone already started
(``--scheduler tcp://host:8786``), and because it notices a worker process that dies and
reports the case it was running. It is imported only here, lazily.

Default cluster: a LocalCluster of worker processes, one thread each (Warp's CPU backend is
single-threaded, and one case per process keeps the cases apart). On the CPU one worker per
core; on CUDA ``workers_per_gpu`` workers per card, worker k on cuda:(k mod n_gpus): a small
axisymmetric case is launch-bound (1.6 ms/step for 34 k points on an H100), so several run
side by side on one card. DEFAULT_WORKERS_PER_GPU is to be set from
``benchmarks/gpu_sweep.sh`` (the concurrency scan there measures it).
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from warp_spray.io.atomic import atomic_path
from warp_spray.progress import _fmt_seconds
from warp_spray.sweep.case import (
    EXIT_ERROR,
    EXIT_WORKER_DIED,
    RESULT,
    CaseJob,
    read_record,
    run_case,
    same_scenario,
    write_record,
)
from warp_spray.sweep.spec import SweepSpec
from warp_spray.sweep.table import write_tables

# Measured by benchmarks/gpu_sweep.sh on one NVIDIA H200 (2026-12-17; BENCHMARKS.md): 1, 2, 4, 8
# workers per card gave 27.9, 40.0, 45.3, 42.9 axisymmetric d_p/50 cases a minute. Not measured on an H100.
DEFAULT_WORKERS_PER_GPU = 4
SWEEP_RECORD = "sweep.json"


@dataclass
class SweepOutcome:
    spec: SweepSpec
    out_dir: Path
    reused: list[str] = field(default_factory=list)      # complete before this call
    ran: list[str] = field(default_factory=list)          # completed by this call
    failed: dict[str, dict] = field(default_factory=dict)  # case -> record

    @property
    def ok(self) -> bool:
        return not self.failed


@dataclass(frozen=True)
class ClusterPlan:
    n_workers: int
    n_gpus: int          # 0 = CPU workers
    device: str | None   # the device each job names; None = chosen on the worker

    def describe(self) -> str:
        if self.n_gpus:
            return f"{self.n_workers} workers on {self.n_gpus} GPU(s) ({self.n_workers // self.n_gpus} per GPU)"
        return f"{self.n_workers} CPU workers"


def plan_local(device: str, n_jobs: int, workers: int | None, workers_per_gpu: int | None) -> ClusterPlan:
    """How many local workers, on which devices. device: auto | cpu | cuda."""
    import warp as wp

    from warp_spray.device_choice import check_device_name, resolve_device
    from warp_spray.warp_init import init_warp

    check_device_name(device)
    init_warp(cpu_only=device == "cpu", no_driver_warning=device != "auto")
    use_cuda = device.startswith("cuda") or (device == "auto" and wp.is_cuda_available())
    if use_cuda:
        resolve_device("cuda")  # one line and exit 2 if there is none
        if device.startswith("cuda:"):
            n = workers or workers_per_gpu or DEFAULT_WORKERS_PER_GPU
            return ClusterPlan(max(1, min(n, n_jobs)), 0, device)
        n_gpus = wp.get_cuda_device_count()
        per = workers_per_gpu or DEFAULT_WORKERS_PER_GPU
        n = workers or n_gpus * per
        return ClusterPlan(max(1, min(n, n_jobs)), n_gpus, None)
    n = workers or os.cpu_count() or 1
    return ClusterPlan(max(1, min(n, n_jobs)), 0, "cpu")


def _open_client(scheduler: str | None, plan: ClusterPlan | None):
    import logging

    import dask
    from dask.distributed import Client, LocalCluster

    # A case that kills its worker is reported, not retried on the next worker.
    dask.config.set({"distributed.scheduler.allowed-failures": 0})
    if scheduler:
        return Client(scheduler), None
    # No dashboard; the scheduler's HTTP server (health, metrics) still binds a port, 8787
    # unless told otherwise, which warns in 4 lines when another cluster holds it: a free one.
    cluster = LocalCluster(n_workers=plan.n_workers, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.CRITICAL,
                           scheduler_kwargs={"dashboard_address": ":0"},
                           memory_limit=0)  # Warp's device memory is checked by the builder
    return Client(cluster), cluster


def _write_sweep_record(spec: SweepSpec, out: Path) -> None:
    import json

    out.mkdir(parents=True, exist_ok=True)
    doc = {"name": spec.name, "description": spec.description, "sweep_file": str(spec.path),
           "sweep_toml": spec.text, "base": str(spec.base_path), "mode": spec.mode,
           "axes": spec.axes,
           "cases": [{"name": c.name, "axis": c.axis, "values": c.values, "overrides": list(c.overrides)}
                     for c in spec.cases]}
    with atomic_path(out / SWEEP_RECORD) as tmp:
        tmp.write_text(json.dumps(doc, indent=1) + "\n")


class _Ticker:
    """One line per finished case on stderr, with counts and an ETA."""

    def __init__(self, total: int, enabled: bool):
        self.total, self.enabled = total, enabled
        self.done = self.failed = 0
        self.t0 = time.perf_counter()

    def tick(self, label: str, record: dict) -> None:
        self.done += 1
        ok = record.get("status") == "ok"
        self.failed += 0 if ok else 1
        if not self.enabled:
            return
        elapsed = time.perf_counter() - self.t0
        eta = elapsed * (self.total - self.done) / self.done
        what = f"ok {record.get('case_wall_s', 0.0):6.1f} s" if ok else \
            f"FAILED (exit {record.get('exit_code')}): {record.get('message', '')}"
        print(f"[{self.done:>{len(str(self.total))}}/{self.total}] {label}  {what}  "
              f"({self.failed} failed, elapsed {_fmt_seconds(elapsed)}, ETA {_fmt_seconds(eta)})",
              file=sys.stderr, flush=True)


def run_sweeps(specs: list[SweepSpec], out_root: Path, *, scheduler: str | None = None,
               device: str | None = None, workers: int | None = None,
               workers_per_gpu: int | None = None, progress: bool = True) -> list[SweepOutcome]:
    """Run every case without a complete result; write each sweep's table. Returns outcomes."""
    outcomes, jobs = [], []
    for spec in specs:
        out = Path(out_root) / spec.name
        oc = SweepOutcome(spec, out)
        for case in spec.cases:
            if same_scenario(out / case.name / RESULT, case.scenario):
                oc.reused.append(case.name)
            else:
                jobs.append((oc, case))
        outcomes.append(oc)
    if progress:
        for oc in outcomes:
            print(f"sweep {oc.spec.name}: {len(oc.spec.cases)} cases, {len(oc.reused)} already complete "
                  f"-> {oc.out_dir}", file=sys.stderr)
    if jobs:  # every case's outputs stay: they must fit together, whatever runs at once
        from warp_spray.disk_estimate import refuse_if_disk_short
        from warp_spray.memory_estimate import estimate

        refuse_if_disk_short([(case.scenario, estimate(case.scenario).n_points) for _, case in jobs], Path(out_root))
    for oc in outcomes:
        _write_sweep_record(oc.spec, oc.out_dir)
    try:
        if jobs:
            _run_on_cluster(jobs, specs, scheduler, device, workers, workers_per_gpu, progress)
    except KeyboardInterrupt:  # leave the table of what has finished; the caller says how to resume
        for oc in outcomes:
            write_tables(oc.spec, oc.out_dir)
        raise
    for oc in outcomes:
        write_tables(oc.spec, oc.out_dir)
    return outcomes


def _run_on_cluster(jobs, specs, scheduler, device, workers, workers_per_gpu, progress) -> None:
    dev = device or specs[0].cases[0].scenario.numerics.device
    plan = None if scheduler else plan_local(dev, len(jobs), workers, workers_per_gpu)
    job_device = device if scheduler else plan.device
    client, cluster = _open_client(scheduler, plan)
    if progress:
        where = f"scheduler {scheduler}" if scheduler else plan.describe()
        print(f"running {len(jobs)} cases on {where}", file=sys.stderr, flush=True)
    try:
        _run_jobs(client, jobs, job_device, plan.n_gpus if plan else 0, progress)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _run_jobs(client, jobs, job_device, n_gpus, progress) -> None:
    from dask.distributed import as_completed

    futures = {}
    for oc, case in jobs:
        job = CaseJob(oc.spec.name, case.name, str(oc.spec.base_path), case.overrides,
                      str(oc.out_dir / case.name), job_device, n_gpus)
        fut = client.submit(run_case, job, key=f"case-{oc.spec.name}-{case.name}-{time.time_ns()}",
                            pure=False, retries=0)
        futures[fut] = (oc, case, job)
    ticker = _Ticker(len(futures), progress)
    try:
        for fut in as_completed(futures):
            oc, case, job = futures[fut]
            record = _record_of(fut, job)
            if record.get("status") == "ok":
                oc.ran.append(case.name)
            else:
                oc.failed[case.name] = record
            ticker.tick(f"{oc.spec.name}/{case.name}", record)
    except KeyboardInterrupt:
        for fut in futures:
            fut.cancel()
        raise


def _record_of(fut, job: CaseJob) -> dict:
    """The case's record; a worker that died or a task that could not run becomes one too."""
    from distributed.scheduler import KilledWorker

    try:
        return fut.result()
    except KilledWorker as e:
        code, msg = EXIT_WORKER_DIED, f"the worker process died while running this case ({e})".splitlines()[0]
    except Exception as e:  # noqa: BLE001 - anything the cluster raises is recorded, the sweep goes on
        code, msg = EXIT_ERROR, f"{type(e).__name__}: {e}".splitlines()[0]
    out = Path(job.out_dir)
    record = read_record(out) or {}
    record.update(sweep=job.sweep, case=job.case, status="failed", exit_code=code, message=msg)
    write_record(out, record)
    return record
