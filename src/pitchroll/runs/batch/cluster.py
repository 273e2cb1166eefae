"""The Dask cluster of a batch: the client, on an embedded LocalCluster or a running
scheduler, and the watch on its health.

:func:`open_client` starts an embedded LocalCluster (one single-threaded worker process per
core, :data:`ALLOWED_FAILURES` worker deaths tolerated per task) or connects to a running
scheduler, whose address is checked first (:func:`check_scheduler_address`) and asked who it
is within the timeout (:func:`probe_scheduler`): nothing is created before the cluster is
known to be usable, and a scheduler that never answers, or has no workers, is refused with
one line. The embedded cluster keeps every file Dask writes (spill, locks, its
``dask-scratch-space``) in a temporary folder that is removed when the batch ends. During
the run, :class:`Watchdog` stops the batch with
:class:`~pitchroll.runs.batch.failures.BatchError` (parts kept) when the scheduler is lost,
or the cluster has had no workers, for ``--timeout`` seconds. Distributed's own log lines
(reconnections, the workers' tracebacks after Ctrl-C) are silenced in favour of pitchroll's
one line (:func:`quiet_command`).
"""

from __future__ import annotations

import contextlib
import math
import os
import tempfile
import time
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from pitchroll.base.errors import OptionError
from pitchroll.base.files import shown
from pitchroll.runs.batch.failures import BatchError, error_text

if TYPE_CHECKING:
    from distributed import Client

#: Worker deaths tolerated per task on the embedded cluster before ``KilledWorker``.
ALLOWED_FAILURES = 2
#: Seconds to wait for an external scheduler to answer.
CONNECT_TIMEOUT_S = 10.0
#: How often the client refreshes what the scheduler says of itself (its worker count, which
#: the watchdog reads) [s]; distributed's default, 2 s, would start the clock of a cluster
#: without workers up to 2 s late. One small message per interval.
SCHEDULER_INFO_INTERVAL_S = 0.25


def _collect_half_made_clients() -> None:
    """Collect garbage now, at a safe point.

    A ``Client`` whose connection failed half-way is left to the garbage collector, and its
    ``__del__`` closes its event-loop runner. Run from inside distributed's own loop start-up
    (a later ``LocalCluster``), that close waits on a lock the start-up holds: a deadlock,
    seen in this project's tests. Collecting right away runs it where no lock is held.
    """
    import gc

    gc.collect()


#: Longest wait for a scheduler or its workers [s] (a day): longer is a mistake (1e300).
MAX_TIMEOUT_S = 86400.0


def check_timeout(timeout_s: Any, option: str = "--timeout") -> float:
    """A timeout [s]: a finite number > 0 (NaN, infinity, ``1_0``, non-ASCII digits and other
    text are refused)."""
    import re

    value = math.nan
    if isinstance(timeout_s, str):
        if re.fullmatch(r"\s*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\s*", timeout_s, re.ASCII):
            value = float(timeout_s)
    elif isinstance(timeout_s, (int, float)):
        value = float(timeout_s)
    if isinstance(timeout_s, bool) or not (math.isfinite(value) and 0 < value <= MAX_TIMEOUT_S):
        raise OptionError(f"{option} must be a finite number of seconds in (0, "
                          f"{MAX_TIMEOUT_S:g}] (a day), got {timeout_s!r}")
    return value


def check_scheduler_address(address: str) -> str:
    """A scheduler address the client can dial (``tcp://HOST:PORT``; ``tls://`` with TLS set).

    Raises
    ------
    OptionError
        One line for an address that is no scheduler's: a web address (``http://``, the
        dashboard's), an unknown scheme, no port, ``tls://`` without the Dask config's TLS
        settings.
    """
    from distributed.comm import parse_address
    from distributed.comm.addressing import parse_host_port, unparse_host_port

    text = str(address).strip()
    option = f"--scheduler {shown(text)!r}"
    scheme = text.split("://", 1)[0].lower() if "://" in text else "tcp"
    if scheme in ("http", "https"):
        raise OptionError(
            f"{option}: a web address (the dashboard's); give the scheduler's own, "
            "e.g. tcp://HOST:8786"
        )
    if scheme not in ("tcp", "tls"):
        raise OptionError(f"{option}: bad address (scheme {scheme!r}; allowed: tcp://, tls://)")
    try:
        _, location = parse_address(text)
        host, port = parse_host_port(location)
    except (ValueError, TypeError) as exc:
        raise OptionError(f"{option}: bad address ({str(exc).splitlines()[0]}); "
                          "expected tcp://HOST:PORT") from None
    given_port = location.rsplit(":", 1)[-1]
    if not host:
        raise OptionError(f"{option}: bad address (no host); expected tcp://HOST:PORT")
    if not (given_port.isascii() and given_port.isdigit()) or not 0 < int(port) < 65536:
        raise OptionError(f"{option}: bad address (the port must be a number 1-65535); "
                          "expected tcp://HOST:PORT")
    if scheme == "tls" and _tls_context() is None:
        raise OptionError(
            f"{option}: tls:// needs TLS settings (distributed.comm.tls.ca-file, "
            ".client.cert, .client.key in the Dask config); none are set"
        )
    return f"{scheme}://{unparse_host_port(host, int(port))}"


def _tls_context() -> Any:
    from distributed.security import Security

    try:
        return Security().get_connection_args("client").get("ssl_context")
    except Exception:  # noqa: BLE001 - unusable settings: as none
        return None


def probe_scheduler(address: str, timeout_s: float) -> dict[str, Any]:
    """Ask `address` who it is, giving up after `timeout_s` in all (connect and answer).

    A plain TCP listener or a web server accepts the connection and then says nothing a
    Dask client understands; distributed's own client would wait far beyond its timeout
    there. This probe bounds the whole exchange.

    Returns
    -------
    dict
        The scheduler's identity (``n_workers`` ...).

    Raises
    ------
    OptionError
        Nothing answered in time, or what answered is not a Dask scheduler.
    """
    import asyncio

    from distributed.comm import connect

    kwargs: dict[str, Any] = {}
    if address.startswith("tls://"):
        kwargs["ssl_context"] = _tls_context()

    async def ask() -> Any:
        comm = await connect(address, timeout=timeout_s, **kwargs)
        try:
            await comm.write({"op": "identity", "n_workers": 0, "reply": True})
            return await comm.read()
        finally:
            comm.abort()

    try:
        reply = asyncio.run(asyncio.wait_for(ask(), timeout_s))
    except (TimeoutError, OSError):
        raise OptionError(
            f"--scheduler {shown(address)}: no scheduler answered within {timeout_s:g} s"
        ) from None
    except Exception as exc:  # noqa: BLE001 - anything else a server said
        raise OptionError(
            f"--scheduler {shown(address)}: not a Dask scheduler ({error_text(exc)})"
        ) from None
    if not isinstance(reply, dict) or reply.get("type") != "Scheduler":
        raise OptionError(f"--scheduler {shown(address)}: answered, but not as a Dask scheduler")
    return reply


@contextlib.contextmanager
def _quiet_distributed() -> Iterator[None]:
    """Silence distributed's loggers in this process: its reconnection errors, and the
    workers' tracebacks after Ctrl-C, are replaced by pitchroll's one line."""
    loggers, levels = _silence_loggers()
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)


_EXIT_SILENCE: list[Any] = []


def _silence_loggers() -> tuple[list[Any], list[int]]:
    """Silence distributed's, tornado's and asyncio's loggers; return them and their levels."""
    import logging

    import distributed  # noqa: F401 - its import sets these loggers' levels: first

    names = ["distributed", "tornado", "asyncio"]
    names += [n for n in list(logging.root.manager.loggerDict)
              if n.startswith(("distributed.", "tornado."))]  # they set their own levels
    loggers = [logging.getLogger(name) for name in names]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL + 1)
    return loggers, levels


@contextlib.contextmanager
def quiet_command() -> Iterator[None]:
    """For ``pitchroll batch``: distributed's loggers silent for the whole command and at the
    interpreter's exit. A client closed under load can leave tasks that are collected, and
    logged (asyncio's "Task exception was never retrieved"), only after the client's own
    silence has ended: after, or beside, pitchroll's one line."""
    import atexit

    if not _EXIT_SILENCE:  # once per process; runs before distributed's own exit handlers
        _EXIT_SILENCE.append(atexit.register(_silence_loggers))
    with _quiet_distributed():
        yield


def _ignore_sigint() -> None:  # pragma: no cover - runs in the worker processes
    """Worker processes leave Ctrl-C to the client (which cancels and closes them)."""
    import signal

    with contextlib.suppress(ValueError, OSError):
        signal.signal(signal.SIGINT, signal.SIG_IGN)


@contextlib.contextmanager
def open_client(
    workers: int | None = None,
    scheduler: str | None = None,
    timeout_s: float = CONNECT_TIMEOUT_S,
) -> Iterator[Client]:
    """A Dask client: on an embedded LocalCluster, or connected to `scheduler`.

    Parameters
    ----------
    workers : int, optional
        Worker processes of the embedded cluster (one thread each); default the
        machine's cores.
    scheduler : str, optional
        Address of a running scheduler (``tcp://host:port``); the cluster's own
        settings (allowed failures, memory limits) then apply.
    timeout_s : float
        Seconds to wait for the scheduler to answer, and for it to have a worker [s].

    Raises
    ------
    OptionError
        Both given, a bad worker count, a bad or unreachable address, a scheduler
        without workers.
    """
    timeout_s = check_timeout(timeout_s)
    with _quiet_distributed():
        yield from _open_client(workers, scheduler, timeout_s)


def _open_client(
    workers: int | None, scheduler: str | None, timeout_s: float
) -> Iterator[Client]:

    import dask
    from distributed import Client, LocalCluster

    if scheduler is not None:
        if workers is not None:
            raise OptionError("--workers applies to the embedded cluster, not to --scheduler")
        address = check_scheduler_address(scheduler)
        start = time.monotonic()
        probe_scheduler(address, timeout_s)
        try:
            remaining = max(timeout_s - (time.monotonic() - start), 1.0)
            with dask.config.set({"distributed.client.scheduler-info-interval":
                                  f"{SCHEDULER_INFO_INTERVAL_S}s"}):
                client = Client(address, timeout=remaining, set_as_default=False)
        except (OSError, ValueError, TimeoutError) as exc:
            _collect_half_made_clients()
            raise OptionError(
                f"--scheduler {shown(address)}: could not connect within {timeout_s:g} s "
                f"({error_text(exc)})"
            ) from None
        try:
            try:
                client.wait_for_workers(1, timeout=timeout_s)
            except (TimeoutError, OSError):
                raise OptionError(
                    f"--scheduler {shown(address)}: the scheduler has no workers (waited "
                    f"{timeout_s:g} s); start some with `dask worker {address}`"
                ) from None
            yield client
        finally:
            with contextlib.suppress(Exception):
                client.close(timeout=timeout_s)
        return
    n = (os.cpu_count() or 1) if workers is None else workers
    if not (isinstance(n, int) and n >= 1):
        raise OptionError(f"--workers must be an integer >= 1, got {workers!r}")
    settings = {
        # the Nanny's default 65536 costs numpy-heavy kernels 30-50 % (measured-here.md)
        "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
        "distributed.scheduler.allowed-failures": ALLOWED_FAILURES,
        "distributed.client.scheduler-info-interval": f"{SCHEDULER_INFO_INTERVAL_S}s",
    }
    import sys

    if sys.executable and not os.access(sys.executable, os.X_OK):
        # every worker process (and multiprocessing's resource tracker) runs it again: their
        # failures to start printed tracebacks of their own
        raise OptionError(f"--workers {n}: the worker processes would run "
                          f"{shown(sys.executable)}, which this user may not run; run "
                          "pitchroll with a Python this user can start")
    _collect_half_made_clients()
    # every file Dask makes (the workers' spill and locks, the nannies' and scheduler's
    # "dask-scratch-space") goes into a temporary folder pitchroll removes at the end
    with tempfile.TemporaryDirectory(prefix="pitchroll-dask-") as tmp, \
            dask.config.set({**settings, "temporary-directory": tmp}):
        try:
            cluster = _local_cluster(LocalCluster, n, tmp)
        except RuntimeError as exc:  # "Nanny failed to start.": no worker process could run
            _collect_half_made_clients()
            raise OptionError(
                f"--workers {n}: the local Dask cluster could not start its worker processes "
                f"({error_text(exc)}); this process may not start others (a sandbox, a "
                "process limit, a Python it cannot run again)"
            ) from None
        try:
            client = Client(cluster, set_as_default=False)
            try:
                with contextlib.suppress(Exception):
                    client.run(_ignore_sigint)
                yield client
            finally:
                client.close()
        finally:
            cluster.close()


def _local_cluster(local_cluster: Any, n: int, tmp: str) -> Any:
    """The embedded LocalCluster of `n` single-threaded worker processes, its files in
    `tmp`."""
    import logging

    return local_cluster(
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        # the scheduler's HTTP server (health, metrics) starts even without the
        # dashboard; a free port avoids a warning when 8787 is taken
        scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
        local_directory=tmp,
        # the workers share this terminal: after Ctrl-C on a loaded machine they still
        # logged heartbeat errors (ERROR) beside pitchroll's one line; what they fail at
        # reaches the client as an exception (KilledWorker, a failed task) anyway
        silence_logs=logging.CRITICAL,
    )


class Watchdog:
    """Gives up on a cluster that lost its scheduler, or all its workers, for `timeout_s`."""

    def __init__(self, client: Client, timeout_s: float, watch_workers: bool = True) -> None:
        self.client, self.timeout_s, self.watch_workers = client, timeout_s, watch_workers
        self._lost: float | None = None
        self._empty: float | None = None

    def lost(self) -> bool:
        """Whether the client has lost its scheduler (it may still be reconnecting)."""
        return str(getattr(self.client, "status", "running")) not in ("running", "newly-created")

    def check(self) -> None:
        now = time.monotonic()
        if self.lost():
            self._lost = self._lost if self._lost is not None else now
            if now - self._lost > self.timeout_s:
                raise self.lost_error()
        else:
            self._lost = None
        # refreshed every SCHEDULER_INFO_INTERVAL_S by the client (open_client sets it)
        identity = getattr(self.client, "_scheduler_identity", None)
        n_workers = identity.get("n_workers") if isinstance(identity, dict) else None
        if n_workers == 0 and self.watch_workers:
            self._empty = self._empty if self._empty is not None else now
            if now - self._empty > self.timeout_s:
                raise BatchError(
                    f"the batch stopped: the cluster has had no workers for "
                    f"{self.timeout_s:g} s (all gone); finished files are kept, start "
                    "workers and rerun the same command to resume"
                )
        else:
            self._empty = None

    def becomes_lost(self) -> bool:
        """Whether the client reports its scheduler lost within `timeout_s`: a gather can
        meet the closed connection (``CommClosedError``, an OSError) before the client has
        noticed it and changed its status."""
        deadline = time.monotonic() + self.timeout_s
        while not self.lost():
            if time.monotonic() > deadline:
                return False
            time.sleep(0.05)
        return True

    def lost_error(self) -> BatchError:
        return BatchError(
            "the batch stopped: lost the connection to the scheduler; finished files are "
            "kept, rerun the same command to resume"
        )
