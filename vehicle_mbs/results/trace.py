"""Streaming HDF5 traces of time integrations, netCDF4-compatible (written with h5netcdf).

Layout of a trace file (``xarray.open_dataset(path, engine="h5netcdf")`` opens it):

- dimensions ``time`` (unlimited), ``dof`` (the shared DOF labels of :mod:`vehicle_mbs.layout`),
  ``internal`` (first-order internal states, e.g. ``latdamper1.u``; only if there are any) and any
  further dimension a signal needs (``dims=`` at open, e.g. ``{"wheelset": [1, 2, 3, 4]}``);
- coordinate variables ``time`` [s], ``dof``, ``internal`` and one per extra dimension (labels,
  no units); with ``speed=`` at open also ``distance`` (time) [m], the distance along the track
  V t, an auxiliary coordinate of every time-dependent variable (CF ``coordinates`` attribute);
- ``q`` [m or rad] and ``qdot`` [m/s or rad/s], (time, dof), with the unit of each column in the
  attribute ``units_per_dof``; ``u`` (time, internal) [m] if there are internal states;
- every declared signal ``{name: (dims, units, long_name[, attrs])}``; ``dims`` lists the dimensions after
  ``time`` (a leading ``"time"`` may be given or left out): ``("wheelset",)``, ``()``;
- root attributes: ``Conventions`` (CF-1.8), those given at open (dicts and lists of non-strings
  stored as JSON text; e.g. ``history``), plus ``trace_format``, ``created_utc``, ``n_rows``,
  ``t_end`` and ``status`` / ``status_message``.

``status`` is ``running`` while the file is written, then ``complete``; ``interrupted``
(KeyboardInterrupt), ``diverged`` (:class:`Diverged`) or ``failed`` (any other exception) when the
with-block ends with an exception; an exception carrying a ``status`` attribute of ``interrupted``
or ``diverged`` (the integrator's ``StopRun``) records that status and its message. The file is written under a temporary name in the target folder
(``.<name>.<random>.tmp``) and renamed to the final name at close in every one of these cases; the
exception is then re-raised. Two exceptions to the rename, so that a good file is never replaced by
a useless one: a trace that ends 'failed', or stopped before its first row, is discarded if a file
exists under the final name already; and a temporary file that cannot be written or closed (a
full disk) is removed and :class:`TraceWriteError` raised.

A process killed hard (SIGKILL) leaves its temporary file ``.<name>.<pid>.<random>.tmp``; the next
writer on the same path removes those whose process no longer runs (``removed_stale``).

Rows are buffered in fixed preallocated arrays of ``chunk_rows`` rows and written a chunk at a time
(chunked, gzip or lzf compressed datasets), so Python memory does not grow with the trace length.
Note: ``compression="lzf"`` is an HDF5 (h5py) filter that the netCDF-C library cannot read; keep the
default gzip for files other tools must open.
"""

from __future__ import annotations

import contextlib
import datetime
import errno
import glob
import json
import os
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..signals import deferred

try:
    import resource
except ImportError:  # not POSIX: no file size limit to check
    resource = None

TRACE_FORMAT = "vehicle_mbs-trace-1"
CONVENTIONS = "CF-1.8"
#: Room kept free beside each chunk write for the file's metadata and its close [bytes].
SPACE_MARGIN = 1 << 20

#: Unit of a DOF from the suffix of its label (`wheelset1.y` -> m); rates add "/s".
UNIT_OF_SUFFIX = {"s": "m", "x": "m", "y": "m", "z": "m", "u": "m", "psi": "rad", "phi": "rad", "theta": "rad"}

STATUS_RUNNING = "running"
STATUS_COMPLETE = "complete"
STATUS_INTERRUPTED = "interrupted"
STATUS_DIVERGED = "diverged"
STATUS_FAILED = "failed"

_RESERVED = {"time", "q", "qdot", "u", "dof", "internal"}


class Diverged(RuntimeError):
    """Raised by the integrator when the solution blows up (non-finite state, step size collapse, a
    displacement beyond a physical bound). The trace writer records status 'diverged' and `message`.

    `t` is the simulated time [s] of the divergence, if known."""

    def __init__(self, message: str, t: float | None = None):
        self.t = t
        super().__init__(message)


class TraceWriteError(OSError):
    """The trace could not be written (disk full, file size limit, I/O error); the temporary file
    was removed and an existing file under the final name left as it was."""


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def remove_stale_temporaries(path) -> list[str]:
    """Remove the temporary files ``.<name>.<pid>.*.tmp`` beside `path` left by writers killed
    hard (their process no longer runs); returns the removed names. Files of running writers (a
    concurrent run to the same path) are kept."""
    path = Path(path)
    removed = []
    for tmp in path.parent.glob(f".{glob.escape(path.name)}.*.tmp"):
        pid = tmp.name[len(path.name) + 2:].split(".", 1)[0]
        if pid.isdigit() and not _pid_alive(int(pid)):
            tmp.unlink(missing_ok=True)
            removed.append(str(tmp))
    return removed


def unit_of_label(label: str) -> str:
    """SI unit of the coordinate named `label` (suffix after the last dot)."""
    suffix = label.rsplit(".", 1)[-1]
    try:
        return UNIT_OF_SUFFIX[suffix]
    except KeyError:
        raise ValueError(
            f"unknown unit of coordinate {label!r}: suffix {suffix!r} not in {sorted(UNIT_OF_SUFFIX)}"
        ) from None


def _rate_unit(unit: str) -> str:
    return f"{unit}/s"


def _attr_value(value: Any):
    """An attribute value netCDF4 can store: str, number, bool (as int8), array of numbers or strings."""
    if value is None:
        return "null"
    if isinstance(value, (bool, np.bool_)):
        return np.int8(value)
    if isinstance(value, (str, int, float, np.integer, np.floating)):
        return value
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, Mapping):
        return json.dumps(value, sort_keys=True, default=str)
    if isinstance(value, (list, tuple, np.ndarray)):
        items = list(value)
        if items and all(isinstance(v, str) for v in items):
            return items
        if items and all(
            isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) for v in items
        ):
            return np.asarray(items)
        return json.dumps(items, default=str)
    return str(value)


class TraceWriter:
    """Context manager writing a trace incrementally; see the module docstring for the layout.

    Parameters
    ----------
    path: final file name (``.nc`` or ``.h5``); parent folders are created.
    dof_labels: DOF labels, e.g. ``layout.dofs``; units from the suffix (see :data:`UNIT_OF_SUFFIX`).
    internal_labels: labels of the first-order internal states (``layout.internal``), may be empty.
    signals: ``{name: (dims, units, long_name[, attrs])}``, ``dims`` the dimensions after ``time`` (with or
        without a leading ``"time"``), e.g. ``{"creep_force_y": (("wheelset",), "N", "lateral creep force")}``;
        ``attrs`` further attributes of the variable (a limit's formula and parameters), stored like root attributes.
    attrs: root attributes (scenario text, parameters, package versions, seed, ...).
    chunk_rows: rows per HDF5 chunk and per write.
    dims: sizes or labels of the extra dimensions signals use: ``{"wheelset": [1, 2, 3, 4]}``,
        ``{"yawdamper": ["yawdamper1", ...]}`` or a size ``{"bogie": 2}`` (labels 1..n, the
        package's numbering of wheelset1.., frame1.., yawdamper1..).
    compression: ``"gzip"`` (netCDF4-compatible, default), ``"lzf"`` (h5py only) or None.
    dtype: floating type of the data variables (float64 by default).
    speed: running speed [m/s]; if given, the ``distance`` coordinate V t [m] is written.
    late: names of declared signals that `append` does not take: they are computed from the whole
        run and written by `write_late` before close (e.g. sliding means over the record).
    """

    def __init__(
        self,
        path,
        dof_labels: Sequence[str],
        internal_labels: Sequence[str] = (),
        signals: Mapping[str, tuple] | None = None,
        attrs: Mapping[str, Any] | None = None,
        chunk_rows: int = 1024,
        dims: Mapping[str, int | Sequence] | None = None,
        compression: str | None = "gzip",
        compression_level: int = 4,
        dtype=np.float64,
        speed: float | None = None,
        late: Sequence[str] = (),
    ):
        self.path = Path(path)
        self.speed = None if speed is None else float(speed)
        self.removed_stale: list[str] = []
        self.written: Path | None = None  #: the final path after close, None if the trace was discarded
        self.dof_labels = [str(s) for s in dof_labels]
        self.internal_labels = [str(s) for s in internal_labels]
        self.chunk_rows = int(chunk_rows)
        if self.chunk_rows < 1:
            raise ValueError(f"chunk_rows must be >= 1, got {chunk_rows}")
        if compression not in (None, "gzip", "lzf"):
            raise ValueError(f"compression must be 'gzip', 'lzf' or None, got {compression!r}")
        self.compression = compression
        self.compression_level = int(compression_level)
        self.dtype = np.dtype(dtype)
        self._dof_units = [unit_of_label(s) for s in self.dof_labels]
        self._internal_units = [unit_of_label(s) for s in self.internal_labels]
        self._extra_dims = self._parse_dims(dims or {})
        self._signals = self._parse_signals(signals or {})
        self._late = set(late)
        if self._late - set(self._signals):
            raise ValueError(f"late signals {sorted(self._late - set(self._signals))} are not declared")
        self._attrs = dict(attrs or {})
        self._file = None
        self._tmp: Path | None = None
        self._rows = 0  # rows written to the file
        self._nbuf = 0  # rows waiting in the buffers
        self._t_last = -np.inf
        self.status: str | None = None

    # -- declaration -------------------------------------------------------------------------------
    def _parse_dims(self, dims):
        out = {}
        for name, spec in dims.items():
            if name in _RESERVED:
                raise ValueError(f"dimension name {name!r} is reserved")
            labels = list(range(1, int(spec) + 1)) if isinstance(spec, (int, np.integer)) else list(spec)
            if not labels:
                raise ValueError(f"dimension {name!r} is empty")
            out[name] = labels
        return out

    def _parse_signals(self, signals):
        known = {"dof": len(self.dof_labels), "internal": len(self.internal_labels)}
        known.update({k: len(v) for k, v in self._extra_dims.items()})
        out = {}
        for name, spec in signals.items():
            if name in _RESERVED or name in self._extra_dims:
                raise ValueError(f"signal name {name!r} is reserved")
            try:
                sdims, units, long_name, *extra = spec
            except (TypeError, ValueError):
                extra = [None, None]
            if len(extra) > 1 or (extra and not isinstance(extra[0], Mapping)):
                raise ValueError(f"signal {name!r}: expected (dims, units, long_name[, attrs]), got {spec!r}")
            sdims = (sdims,) if isinstance(sdims, str) else tuple(sdims)
            if not sdims or sdims[0] != "time":
                sdims = ("time",) + sdims
            if "time" in sdims[1:]:
                raise ValueError(f"signal {name!r}: 'time' may only be the first dimension, got {sdims}")
            for d in sdims[1:]:
                if d not in known:
                    raise ValueError(f"signal {name!r}: dimension {d!r} not declared (dims= at open)")
            out[name] = (sdims, tuple(known[d] for d in sdims[1:]), str(units), str(long_name), dict(extra[0]) if extra else {})
        return out

    # -- context -----------------------------------------------------------------------------------
    def __enter__(self):
        self.open()
        return self

    def __exit__(self, exc_type, exc, tb) -> bool:
        if exc_type is None:
            self.close(STATUS_COMPLETE, "")
        elif issubclass(exc_type, KeyboardInterrupt):
            self.close(STATUS_INTERRUPTED, "KeyboardInterrupt" + (f": {exc}" if str(exc) else ""))
        elif issubclass(exc_type, Diverged):
            self.close(STATUS_DIVERGED, str(exc))
        elif getattr(exc, "status", None) in (STATUS_INTERRUPTED, STATUS_DIVERGED):
            self.close(exc.status, str(exc))
        elif issubclass(exc_type, OSError) and not isinstance(exc, TraceWriteError):
            raise self._discard(exc) from None
        else:
            self.close(STATUS_FAILED, f"{exc_type.__name__}: {exc}")
        return False  # re-raise

    def open(self) -> TraceWriter:
        """Create the temporary file with every variable and attribute (Ctrl-C and SIGTERM are
        held until it is open)."""
        with deferred():
            return self._open()

    def _open(self) -> TraceWriter:
        import h5netcdf

        if self._file is not None:
            raise RuntimeError("trace already open")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.removed_stale = remove_stale_temporaries(self.path)
        fd, tmp = tempfile.mkstemp(dir=self.path.parent, prefix=f".{self.path.name}.{os.getpid()}.", suffix=".tmp")
        os.close(fd)
        self._tmp = Path(tmp)
        try:
            f = h5netcdf.File(self._tmp, "w")
            self._file = f
            ndof, nint = len(self.dof_labels), len(self.internal_labels)
            dims = {"time": None, "dof": ndof}
            if nint:
                dims["internal"] = nint
            dims.update({k: len(v) for k, v in self._extra_dims.items()})
            f.dimensions = dims

            self._label_variable("dof", self.dof_labels, "degree of freedom")
            if nint:
                self._label_variable("internal", self.internal_labels, "first-order internal state")
            for name, labels in self._extra_dims.items():
                self._label_variable(name, labels, name)

            self._vars = {}
            self._bufs = {}
            self._data_variable("time", ("time",), (), "s", "time", attrs={"standard_name": "time", "axis": "T"})
            if self.speed is not None:
                self._data_variable("distance", ("time",), (), "m", "distance along the track (V t)",
                                    attrs={"speed_m_per_s": self.speed})
            self._data_variable(
                "q",
                ("time", "dof"),
                (ndof,),
                "m or rad",
                "generalised displacements",
                attrs={"units_per_dof": self._dof_units},
            )
            self._data_variable(
                "qdot",
                ("time", "dof"),
                (ndof,),
                "m/s or rad/s",
                "generalised velocities",
                attrs={"units_per_dof": [_rate_unit(u) for u in self._dof_units]},
            )
            if nint:
                units = sorted(set(self._internal_units))
                self._data_variable(
                    "u",
                    ("time", "internal"),
                    (nint,),
                    units[0] if len(units) == 1 else " or ".join(units),
                    "first-order internal states",
                    attrs={"units_per_internal": self._internal_units},
                )
            for name, (sdims, shape, units, long_name, extra) in self._signals.items():
                self._data_variable(name, sdims, shape, units, long_name, {k: _attr_value(v) for k, v in extra.items()})
            for name in self._late:
                del self._bufs[name]

            attrs = {
                "Conventions": CONVENTIONS,
                "trace_format": TRACE_FORMAT,
                "created_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            }
            attrs.update(self._attrs)
            for key, value in attrs.items():
                f.attrs[str(key)] = _attr_value(value)
            self._set_status(STATUS_RUNNING, "")
            f.flush()
        except BaseException as exc:
            if self._file is not None:
                with contextlib.suppress(Exception):
                    self._file.close()
                self._file = None
            self._tmp.unlink(missing_ok=True)
            if isinstance(exc, OSError):
                raise TraceWriteError(f"cannot write the trace {self.path}: {_reason(exc)}") from None
            raise
        return self

    def _label_variable(self, name, labels, long_name):
        import h5py

        if all(isinstance(v, (int, np.integer)) for v in labels):
            data, dtype = np.asarray(labels, dtype=np.int32), np.int32
        else:
            data, dtype = np.array([str(v) for v in labels], dtype=object), h5py.string_dtype()
        v = self._file.create_variable(name, (name,), dtype=dtype, data=data)
        v.attrs["long_name"] = long_name

    def _data_variable(self, name, dims, shape, units, long_name, attrs=None):
        kwargs = {}
        if self.compression == "gzip":
            kwargs = {"compression": "gzip", "compression_opts": self.compression_level, "shuffle": True}
        elif self.compression == "lzf":
            kwargs = {"compression": "lzf", "shuffle": True}
        dtype = np.float64 if name == "time" else self.dtype
        v = self._file.create_variable(
            name, dims, dtype=dtype, chunks=(self.chunk_rows,) + tuple(shape), fillvalue=np.nan, **kwargs
        )
        v.attrs["units"] = units
        v.attrs["long_name"] = long_name
        if self.speed is not None and name not in ("time", "distance"):
            v.attrs["coordinates"] = "distance"
        for k, val in (attrs or {}).items():
            v.attrs[k] = val
        self._vars[name] = v
        self._bufs[name] = np.empty((self.chunk_rows,) + tuple(shape), dtype=dtype)

    def _set_status(self, status, message):
        self.status = status
        self._file.attrs["status"] = status
        self._file.attrs["status_message"] = message

    # -- writing -----------------------------------------------------------------------------------
    @property
    def n_rows(self) -> int:
        """Rows appended so far (written or buffered)."""
        return self._rows + self._nbuf

    def append(self, t_block, q_block, qdot_block, **signal_blocks) -> None:
        """Append rows: `t_block` [s] shape (n,) (or a scalar for one row), `q_block`/`qdot_block`
        (n, ndof) (or (ndof,)), `u=` (n, ninternal) if there are internal states, and every declared
        signal as a keyword (n, *signal shape). Times must increase strictly across appends.
        Without `u` the internal states are stored as NaN (pass internal_labels=() at open if they
        are not recorded)."""
        if self._file is None:
            raise RuntimeError("trace is not open")
        t = np.atleast_1d(np.asarray(t_block, dtype=np.float64))
        if t.ndim != 1:
            raise ValueError(f"t_block must be 1-D, got shape {t.shape}")
        n = t.shape[0]
        if n == 0:
            return
        if not (t[0] > self._t_last and np.all(np.diff(t) > 0)):
            raise ValueError(f"time must increase strictly: last written {self._t_last}, block starts {t[0]}")
        blocks = {"time": t, "q": q_block, "qdot": qdot_block}
        if self.speed is not None:
            signal_blocks = {**signal_blocks, "distance": self.speed * t}
        if self.internal_labels and "u" not in signal_blocks:
            signal_blocks = {**signal_blocks, "u": np.full((n, len(self.internal_labels)), np.nan)}
        expected = set(self._signals) - self._late | ({"u"} if self.internal_labels else set()) | ({"distance"} if self.speed is not None else set())
        given = set(signal_blocks)
        if given != expected:
            missing, unknown = sorted(expected - given), sorted(given - expected)
            raise ValueError(f"append: missing signals {missing}, undeclared signals {unknown}")
        blocks.update(signal_blocks)
        arrays = {}
        for name, block in blocks.items():
            shape = self._bufs[name].shape[1:]
            a = np.asarray(block, dtype=self._bufs[name].dtype)
            if a.shape == shape and n == 1:
                a = a.reshape((1,) + shape)
            if a.shape != (n,) + shape:
                raise ValueError(f"append: {name} has shape {a.shape}, expected {(n,) + shape}")
            arrays[name] = a
        self._t_last = float(t[-1])

        start = 0
        if self._nbuf:  # fill the partial buffer first
            k = min(n, self.chunk_rows - self._nbuf)
            for name, a in arrays.items():
                self._bufs[name][self._nbuf : self._nbuf + k] = a[:k]
            self._nbuf += k
            start = k
            if self._nbuf == self.chunk_rows:
                self._flush_buffer()
        while n - start >= self.chunk_rows:  # whole chunks straight from the caller's arrays
            stop = start + self.chunk_rows
            self._write({name: a[start:stop] for name, a in arrays.items()})
            start = stop
        if start < n:
            k = n - start
            for name, a in arrays.items():
                self._bufs[name][:k] = a[start:]
            self._nbuf = k

    def _flush_buffer(self):
        if self._nbuf:
            k = self._nbuf
            self._write({name: buf[:k] for name, buf in self._bufs.items()})
            self._nbuf = 0

    def _check_space(self, n_bytes: int) -> None:
        """Raise OSError (EFBIG / ENOSPC) unless the temporary file can grow by twice `n_bytes`
        plus SPACE_MARGIN under the file size limit and on the disk: HDF5 does not report failed
        writes reliably (they surface when objects are freed, and closing such a file can crash
        the process), so a write that could fail is not started, and there is room to close."""
        need = 2 * n_bytes + SPACE_MARGIN
        if resource is not None:
            soft = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
            if soft != resource.RLIM_INFINITY and self._tmp.stat().st_size + need > soft:
                raise OSError(errno.EFBIG, os.strerror(errno.EFBIG))
        st = os.statvfs(self._tmp.parent)
        if st.f_bavail * st.f_frsize < need:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    def _write(self, arrays):
        n = next(iter(arrays.values())).shape[0]
        self._check_space(sum(a.nbytes for a in arrays.values()))
        r0, r1 = self._rows, self._rows + n
        self._file.resize_dimension("time", r1)
        for name, a in arrays.items():
            self._vars[name][r0:r1] = a
        self._rows = r1
        self._file.attrs["n_rows"] = np.int64(r1)
        self._file.attrs["t_end"] = float(arrays["time"][-1])
        self._file.flush()

    def write_late(self, attrs: Mapping[str, Any] | None = None, **signals) -> None:
        """Write the `late` signals, each over all rows appended (n_rows, *shape), and further root
        attributes `attrs`, after the last append."""
        self._flush_buffer()
        for name, values in signals.items():
            if name not in self._late:
                raise ValueError(f"write_late: {name!r} is not a late signal")
            a = np.asarray(values, dtype=self.dtype)
            if a.shape != (self._rows,) + self._signals[name][1]:
                raise ValueError(f"write_late: {name} has shape {a.shape}, expected {(self._rows,) + self._signals[name][1]}")
            self._check_space(a.nbytes)
            self._vars[name][:] = a
        for key, value in (attrs or {}).items():
            self._file.attrs[str(key)] = _attr_value(value)
        self._file.flush()

    def flush(self) -> None:
        """Write the buffered rows to the (temporary) file now."""
        self._flush_buffer()

    # -- closing -----------------------------------------------------------------------------------
    def close(self, status: str = STATUS_COMPLETE, message: str = "") -> Path | None:
        """Write the remaining rows, set `status`/`status_message`, close and rename the temporary
        file to `path`. Returns the final path, or None if the trace was discarded (a 'failed' or
        empty stopped trace where a file exists already, see the module docstring). Raises
        TraceWriteError if the file cannot be written (it is removed then)."""
        with deferred():
            return self._close(status, message)

    def _discard(self, exc: OSError) -> TraceWriteError:
        """After a failed write: close the file as far as possible, remove it; the error to raise."""
        f, self._file = self._file, None
        if f is not None:
            with contextlib.suppress(Exception):
                f.close()
        self._tmp.unlink(missing_ok=True)
        return TraceWriteError(f"cannot write the trace {self.path}: {_reason(exc)}; "
                               + ("the previous file is kept" if self.path.exists() else "no trace written"))

    def _close(self, status, message):
        if self._file is None:
            raise RuntimeError("trace is not open")
        f = self._file
        try:
            try:
                self._flush_buffer()
            except OSError:
                raise
            except Exception as exc:  # noqa: BLE001 -- keep the rows written, say why the rest are missing
                status, message = STATUS_FAILED, f"{message}; last rows lost: {type(exc).__name__}: {exc}".lstrip("; ")
            f.attrs["n_rows"] = np.int64(self._rows)
            if self._rows == 0:
                f.attrs["t_end"] = np.nan
            self._set_status(status, message)
            f.close()
            self._file = None
        except OSError as exc:
            raise self._discard(exc) from None
        useless = status == STATUS_FAILED or (status != STATUS_COMPLETE and self._rows == 0)
        if useless and self.path.exists():
            self._tmp.unlink(missing_ok=True)
            self.written = None
        else:
            os.chmod(self._tmp, 0o644)
            os.replace(self._tmp, self.path)
            self.written = self.path
        return self.written


def _reason(exc: OSError) -> str:
    """The system's words for an I/O error (h5py wraps them in long messages)."""
    if exc.errno in (errno.EFBIG, errno.ENOSPC, errno.EDQUOT):
        return f"{os.strerror(exc.errno)} (disk full or file size limit)"
    return exc.strerror or str(exc).split("(")[0].strip() or type(exc).__name__


# -- reading --------------------------------------------------------------------------------------
@dataclass
class Trace:
    """A trace read into memory. `time` [s]; `q`, `qdot` (time, dof); `u` (time, internal) or None;
    `signals` {name: array}; `coords` {dimension: labels}; `units` {variable: units attribute};
    `var_attrs` {variable: attributes}; `attrs` root attributes (strings decoded)."""

    time: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    dof: list[str]
    internal: list[str]
    u: np.ndarray | None
    signals: dict[str, np.ndarray] = field(default_factory=dict)
    coords: dict[str, list] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)
    var_attrs: dict[str, dict] = field(default_factory=dict)
    attrs: dict[str, Any] = field(default_factory=dict)

    @property
    def status(self) -> str:
        return self.attrs.get("status", "")

    def __getitem__(self, name: str) -> np.ndarray:
        if name in ("time", "q", "qdot", "u"):
            return getattr(self, name)
        return self.signals[name]

    def dof_index(self, label: str) -> int:
        return self.dof.index(label)

    def coordinate(self, label: str) -> np.ndarray:
        """Displacement history of one DOF, e.g. ``trace.coordinate("wheelset1.y")`` [m]."""
        return self.q[:, self.dof_index(label)]

    def velocity(self, label: str) -> np.ndarray:
        return self.qdot[:, self.dof_index(label)]


def _decode(value):
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray) and value.dtype.kind in "OSU":
        return [_decode(v) for v in value.tolist()]
    if isinstance(value, list):
        return [_decode(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def read_trace(path, signals: Sequence[str] | None = None, states: bool = True) -> Trace:
    """Read a trace file written by :class:`TraceWriter` (h5netcdf only, no xarray).

    signals: names of the signals to load (None: all); states: load q, qdot and u (else None).
    Loading only what is needed keeps post-processing of long traces lean.
    """
    with deferred():
        return _read(path, signals, states)


def _read(path, signals, states) -> Trace:
    import h5netcdf

    wanted = None if signals is None else set(signals)

    with h5netcdf.File(path, "r") as f:
        variables = f.variables
        dims = set(f.dimensions)
        coords = {
            name: [_decode(v) for v in np.asarray(variables[name][...]).tolist()]
            for name in dims
            if name in variables and name != "time"
        }
        units, var_attrs, loaded = {}, {}, {}
        for name, v in variables.items():
            a = {k: _decode(val) for k, val in v.attrs.items() if not k.startswith("_")}
            var_attrs[name] = a
            units[name] = a.get("units", "")
            if name not in dims and name not in ("q", "qdot", "u") and (wanted is None or name in wanted):
                loaded[name] = np.asarray(v[...])
        state = (lambda name: np.asarray(variables[name][...]) if name in variables else None) if states else (lambda name: None)
        return Trace(
            time=np.asarray(variables["time"][...]),
            q=state("q"),
            qdot=state("qdot"),
            dof=list(coords.get("dof", [])),
            internal=list(coords.get("internal", [])),
            u=state("u"),
            signals=loaded,
            coords={k: list(v) for k, v in coords.items()},
            units=units,
            var_attrs=var_attrs,
            attrs={k: _decode(v) for k, v in f.attrs.items() if not k.startswith("_")},
        )
