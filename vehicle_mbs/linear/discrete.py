r"""Fast linear time-domain runs of the eigen model: exact discretisation of its state-space form with
the track input held first-order (docs/model.md, "Fast linear path").

Continuous model
----------------
x = [q, qdot, u] (:meth:`LinearModel.state_matrix`), w = [y_t,1..y_t,nw]: the alignment [m] under
each moving wheelset. The track enters the creepages through the rolling-radius difference
(:func:`vehicle_mbs.linear.response.track_forcing`; no alignment rate, docs/model.md), so
x' = A x + B w with B = [0; M^-1 F_y; 0].

Exact discretisation (first-order hold)
---------------------------------------
With w linear between the samples w_k at t_k = k h, the solution at the samples is

    x_{k+1} = Phi x_k + Gamma0 w_k + Gamma1 (w_{k+1} - w_k)

exactly, with Phi, Gamma0, Gamma1 the blocks of expm(h [[A, B, 0], [0, 0, I/h], [0, 0, 0]]) (first
row). No integration error: the only approximation is the input's linear interpolation between its
samples (the 3-D model reads the track sampled every 5 cm along its distance).

Outputs y_k = C x_k + D w_k: the signals of a run's trace (vehicle_mbs.multibody.signals) that the
linear model has (car body floor accelerations front/rear, frame accelerations, wheelset lateral
displacement relative to the track, the alignment at the leading wheelset); accelerations from the
state equation (qdd = A_2 x + B_2 w), not by differences.

Run loop
--------
Only the samples at the output rate are kept, so the recursion runs from sample to sample, `stride`
steps apart (:meth:`DiscreteLinear.lifted`): Phi^stride and the step recursion's input matrices
composed over the stride, exact. It runs BLOCK_STEPS steps at a time (memory flat for long runs),
the forcing of a block in two matrix products. Inside a block the recursion is split into
SUB_BLOCKS stretches run side by side: one pass from zero state gives each stretch's forced end
state, a short sequential pass over the stretch ends with Phi^L gives their true start states, a
second pass from those gives the states. Each pass is L products (SUB_BLOCKS x n) @ (n x n) instead
of SUB_BLOCKS * L matrix-vector products in Python: the same arithmetic reordered, equal to
round-off (tests/unit/test_discrete.py). Measured on the 600 s benchmark run (300 km/h, 1 ms, 200 Hz,
benchmarks/bench_linear_discrete.py): stepping every 1 ms in a Python loop 4.9 s, sample to sample
with stretches 0.5 s, of which most is the evaluation of the track input (1-min load about 3 on
2 shared cores).

Limits: the linear model only (conicity contact with linear Kalker creep; no flange, no profile
contact, no nonlinear yaw damper options: those scenarios are refused). A run above the critical
speed grows without bound: like the Exudyn run, this one stops ('diverged') at the first sample
with a wheelset beyond the flange clearance.
Units: SI (s, m, rad, m/s^2).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm

from ..errors import ScenarioError
from .assembly import LinearModel
from .response import floor_rows, track_forcing

#: Steps of the discrete recursion computed per block (inputs, states and outputs of one block in memory).
BLOCK_STEPS = 131072
#: Stretches of one block run side by side (module docstring, "Run loop").
SUB_BLOCKS = 64


def input_matrix(lm: LinearModel, speed: float) -> np.ndarray:
    """B (n_states, n_wheelsets): x' = A x + B w for w = the alignments [m] under the moving
    wheelsets (order of :func:`vehicle_mbs.linear.response.wheelset_delays`), at speed [m/s]."""
    n = lm.layout.n
    per_alignment = track_forcing(lm, speed)
    B = np.zeros((lm.layout.n_states, per_alignment.shape[-1]))
    B[n : 2 * n] = np.linalg.solve(lm.matrices(speed)[0], per_alignment)
    return B


def discretise(A: np.ndarray, B: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Phi, Gamma0, Gamma1 of the first-order-hold discretisation of x' = A x + B w at step h [s]:
    x_{k+1} = Phi x_k + Gamma0 w_k + Gamma1 (w_{k+1} - w_k), exact for w linear over each step."""
    ns, m = B.shape
    aug = np.zeros((ns + 2 * m, ns + 2 * m))
    aug[:ns, :ns] = A * h
    aug[:ns, ns : ns + m] = B * h
    aug[ns : ns + m, ns + m :] = np.eye(m)  # (I/h) * h
    E = expm(aug)
    return E[:ns, :ns], E[:ns, ns : ns + m], E[:ns, ns + m :]


def propagate(Phi: np.ndarray, x0: np.ndarray, forcing: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """States x_0 .. x_{N-1} (N, n) of x_{k+1} = Phi x_k + forcing[k] from x0 (forcing (N, n)), and
    x_N; by stretches run side by side (module docstring)."""
    N, ns = forcing.shape
    L = max(1, -(-N // SUB_BLOCKS))
    nb = -(-N // L)
    F = np.zeros((nb * L, ns))
    F[:N] = forcing
    F = F.reshape(nb, L, ns)
    PhiT = Phi.T.copy()
    z = np.zeros((nb, ns))
    for i in range(L):  # pass 1: each stretch's forced end state from zero
        z = z @ PhiT + F[:, i]
    PhiL_T = np.linalg.matrix_power(Phi, L).T
    starts = np.empty((nb, ns))
    s = np.asarray(x0, dtype=float)
    for b in range(nb):  # the true start state of each stretch
        starts[b] = s
        s = s @ PhiL_T + z[b]
    X = np.empty((nb, L, ns))
    z = starts
    for i in range(L):  # pass 2: the states
        X[:, i] = z
        z = z @ PhiT + F[:, i]
    X = X.reshape(nb * L, ns)
    end = s if nb * L == N else X[N]
    return X[:N], end


class DiscreteLinear:
    """The eigen model of a scenario discretised at step h [s]: Phi, Gamma0, Gamma1, the output rows
    (C, D) of each signal, and its run loop over a track input."""

    def __init__(self, lm: LinearModel, speed: float, step: float):
        self.lm, self.speed, self.step = lm, speed, step
        self.A = lm.state_matrix(speed)
        self.B = input_matrix(lm, speed)
        self.Phi, self.Gamma0, self.Gamma1 = discretise(self.A, self.B, step)
        self.wheelsets = [j for j in (1, 2, 3, 4) if f"wheelset{j}.y" in lm.layout.index]  # as wheelset_delays
        self.outputs = self._outputs()

    def _outputs(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Signal name -> (C (k, n_states), D (k, n_inputs)), y = C x + D w; k columns of the signal."""
        lm, n, ix = self.lm, self.lm.layout.n, self.lm.layout.index
        nw = len(self.wheelsets)
        acc_x, acc_w = self.A[n : 2 * n], self.B[n : 2 * n]  # qdd = acc_x x + acc_w w
        out = {}
        if "carbody.y" in ix:
            D = floor_rows(lm)
            out["carbody_acc_front"] = (D[:1] @ acc_x, D[:1] @ acc_w)
            out["carbody_acc_rear"] = (D[1:] @ acc_x, D[1:] @ acc_w)
        frames = [ix[f"frame{i}.y"] for i in (1, 2) if f"frame{i}.y" in ix]
        if frames:
            out["frame_acc"] = (acc_x[frames], acc_w[frames])
        C = np.zeros((nw, lm.layout.n_states))
        C[np.arange(nw), [ix[f"wheelset{j}.y"] for j in self.wheelsets]] = 1.0
        out["wheelset_y_rel"] = (C, -np.eye(nw))
        out["track_alignment"] = (np.zeros((1, lm.layout.n_states)), np.eye(1, nw))
        return out

    def lifted(self, stride: int) -> tuple[np.ndarray, list[np.ndarray]]:
        """The recursion from sample to sample, `stride` steps apart: Phi^stride and H_0..H_stride with
        x_{k+stride} = Phi^stride x_k + sum_j H_j w_{k+j} (the step recursion composed, exact)."""
        Ga, Gb = self.Gamma0 - self.Gamma1, self.Gamma1
        powers = [np.eye(len(self.Phi))]
        for _ in range(stride):
            powers.append(self.Phi @ powers[-1])
        H = [(powers[stride - 1 - j] @ Ga if j < stride else 0.0) + (powers[stride - j] @ Gb if j > 0 else 0.0)
             for j in range(stride + 1)]
        return powers[stride], H

    def run(self, feed, n_steps: int, stride: int, x0=None, states: bool = False, limit: float = math.inf) -> dict:
        """Samples every `stride` steps of n_steps steps (t = 0, stride h, ... < n_steps h): time [s]
        and the signals (SI), with the input w from `feed.inputs(t)` (its alignment [m] per wheelset,
        TrackFeed conventions); x0: initial state (default zero); states: also q [m, rad]
        (samples, n). The recursion runs from sample to sample (:meth:`lifted`).

        The run stops at the first sample with a wheelset more than `limit` [m] from the track (kept,
        as the Exudyn run keeps it): 'status' is then 'diverged' (else 'complete'), 'message' says why.
        """
        ns, n = self.lm.layout.n_states, self.lm.layout.n
        x = np.zeros(ns) if x0 is None else np.asarray(x0, dtype=float)
        cols = [j - 1 for j in self.wheelsets]
        Phi_s, H = self.lifted(stride)
        H_first, H_last = np.hstack(H[:-1]).T.copy(), H[-1].T.copy()
        C = np.vstack([c for c, _ in self.outputs.values()])
        D = np.vstack([d for _, d in self.outputs.values()])
        ends = np.cumsum([len(c) for c, _ in self.outputs.values()])
        where = {name: slice(end - len(c), end) for (name, (c, _)), end in zip(self.outputs.items(), ends)}
        n_samples = -(-n_steps // stride)
        per_block = max(1, BLOCK_STEPS // stride)  # samples per block
        times, ys, qs = [], [], []
        status, message = "complete", ""
        for m0 in range(0, n_samples, per_block):
            count = min(per_block, n_samples - m0)
            last = m0 + count == n_samples  # the state after the last sample is not needed
            k = np.arange(m0 * stride, (m0 + count - last) * stride + 1)
            t = k * self.step
            w = feed.inputs(t)[0][cols].T.copy()  # the alignments (len(k), n_inputs)
            intervals = count - last
            forcing = np.zeros((count, ns))
            # one product for w_{k+j}, j < stride, of all intervals (rows of `stride` samples), one for j = stride
            forcing[:intervals] = w[: intervals * stride].reshape(intervals, -1) @ H_first + w[stride::stride][:intervals] @ H_last
            X, x = propagate(Phi_s, x, forcing)
            y = X @ C.T + w[::stride][:count] @ D.T
            rel = np.abs(y[:, where["wheelset_y_rel"]]).max(axis=1)
            beyond = np.flatnonzero(rel > limit)
            if beyond.size:
                count = beyond[0] + 1
                status = "diverged"
                message = (f"wheelset beyond the flange clearance ({limit * 1e3:.1f} mm) at t = {t[(count - 1) * stride]:.3f} s: "
                           f"lateral {rel[count - 1] * 1e3:.1f} mm relative to the track")
            times.append(t[::stride][:count])
            ys.append(y[:count])
            if states:
                qs.append(X[:count, :n].copy())
            if beyond.size:
                break
        y = np.concatenate(ys)
        out = {"time": np.concatenate(times)}
        for name, cols_y in where.items():
            out[name] = y[:, cols_y.start] if name.startswith(("carbody", "track")) else y[:, cols_y]
        if states:
            out["q"] = np.concatenate(qs)
        out["status"], out["message"] = status, message
        return out


def check_linear(scenario) -> None:
    """ScenarioError, naming the key, if the scenario needs more than the linear model."""
    if scenario.wheel_rail.contact != "conicity":
        raise ScenarioError(f"the fast linear path has conicity contact only, got {scenario.wheel_rail.contact!r}; "
                            "allowed: 'conicity'", scenario.source, "wheel_rail.contact")
    yd = scenario.yaw_damper
    for key in ("blow_off_force", "stroke_limit"):
        if math.isfinite(getattr(yd, key)):
            raise ScenarioError(f"the fast linear path has the linear yaw damper only, got {getattr(yd, key):g}; "
                                "allowed: inf (none)", scenario.source, f"yaw_damper.{key}")


def simulate_linear(scenario, duration: float | None = None, track=None, step: float | None = None,
                    states: bool = False) -> dict:
    """Linear run of `scenario` by exact discretisation: {'time' [s], signal name: samples (SI),
    'status', 'message'}.

    duration [s] (default run.duration); track: a TrackIrregularity instead of the scenario's
    (default: the scenario's, realised as the Exudyn run realises it); step [s]: discretisation
    step (default run.step: the same input samples as the Exudyn model); samples at run.sample_rate
    [Hz] from t = 0 like the Exudyn run, the input faded in over the first second (TrackFeed);
    the leading wheelset starts at track.kick [m]. states: also 'q' (samples, n) in layout order.
    Like the Exudyn run, it stops as 'diverged' at the first sample with a wheelset further than
    wheel_rail.flange_clearance from the track (the linear contact no longer holds there).
    """
    from ..layout import wheelset_positions
    from ..track.feed import TrackFeed, track_feed

    check_linear(scenario)
    run = scenario.run
    duration = run.duration if duration is None else float(duration)
    step = run.step if step is None else float(step)
    if not (duration > 0 and math.isfinite(duration)):
        raise ScenarioError(f"duration must be > 0 s, got {duration!r}", scenario.source, "run.duration")
    if not (step > 0 and math.isfinite(step)):
        raise ScenarioError(f"step must be > 0 s, got {step!r}", scenario.source, "run.step")
    if track is None:
        feed = track_feed(scenario, duration)
    else:
        feed = TrackFeed(track, wheelset_positions(scenario.vehicle.params), run.speed, step, duration)
    lm = LinearModel.from_scenario(scenario)
    model = DiscreteLinear(lm, run.speed, step)
    x0 = np.zeros(lm.layout.n_states)
    if scenario.track.kick and "wheelset1.y" in lm.layout.index:
        x0[lm.layout.index["wheelset1.y"]] = scenario.track.kick
    stride = max(1, int(round(1.0 / (run.sample_rate * step))))
    return model.run(feed, int(round(duration / step)), stride, x0, states, scenario.wheel_rail.flange_clearance)
