"""The sosmc quadrotor lab's core from Python.

A scenario is a plain dict in the scenario JSON's own form (``paper()`` gives
the paper's, ``load()`` reads a file or JSON text, ``preset()`` gives a design to
put at ``scenario["controller"]["placement"]["x_theta"]``). ``run()`` flies one
and returns its trajectory as numpy arrays with the metrics and the outcome;
``batch()``, ``montecarlo()`` and ``sweep()`` run many on all cores with the GIL
released (the keyword arguments are the CLI's flags) and return a ``Study``:
one row per run, and the distributions per group. ``sosmc.dask`` runs the same
studies split into shards over a ``dask.distributed`` cluster.

Everything is computed by the Rust core (the same code as the ``sosmc`` CLI
and the lab); this module only converts. A scenario the core refuses raises
``ValueError`` with the core's message (the field, and for JSON text the line
and column); a run that diverges is a result (``Result.diverged``), not an
exception.
"""

from __future__ import annotations

import json
import math
import os
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, TypeVar, Union

import numpy as np

from . import _loop, _sosmc
from ._sosmc import Part, Spec
from .vecenv import Law, VecEnv

__version__: str = _sosmc.__version__

#: The 12 state names, in the order of ``Result.states``' columns (paper eq. 6).
STATE_NAMES: List[str] = list(_sosmc.STATE_NAMES)

#: Every column of the trajectory CSV (``sosmc run --csv``), in order.
CSV_COLUMNS: List[str] = list(_sosmc.csv_columns())

#: The metric keys of a study's rows (``rmse.x``, ``settling_time.y``, ...), in order.
METRIC_KEYS: List[str] = list(_sosmc.metric_keys())

#: A scenario as accepted everywhere: a dict, JSON text, a path, or None (the paper's).
ScenarioLike = Union[Mapping[str, Any], str, "os.PathLike[str]", None]

__all__ = [
    "STATE_NAMES",
    "CSV_COLUMNS",
    "METRIC_KEYS",
    "Law",
    "Part",
    "Result",
    "Spec",
    "Study",
    "batch",
    "batch_spec",
    "design",
    "load",
    "montecarlo",
    "montecarlo_spec",
    "export",
    "optimize",
    "paper",
    "preset",
    "presets",
    "realised_poles",
    "run",
    "shapes",
    "speed_and_shape",
    "sweep",
    "sweep_spec",
    "VecEnv",
]


def _read_path(path: Union[str, "os.PathLike[str]"]) -> str:
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except OSError as e:
        raise ValueError(f"cannot read scenario file `{os.fspath(path)}`: {e.strerror or e}") from None


def _looks_like_json(text: str) -> bool:
    return text.lstrip().startswith(("{", "["))


def _text(scenario: ScenarioLike, what: str = "scenario", pretty: bool = False) -> Optional[str]:
    """The scenario as JSON text for the core (None: the paper's).

    A dict is written compact (``json.dumps`` with an indent takes Python's slow
    encoder: 0.23 ms against 0.06 ms for the paper's scenario, 3 % of a run);
    ``pretty`` writes it with ``indent=2``, for an error's line and column.
    """
    if scenario is None:
        return None
    if isinstance(scenario, Mapping):
        try:
            return json.dumps(scenario, indent=2 if pretty else None)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{what}: cannot be written as JSON: {e}") from None
    if isinstance(scenario, os.PathLike):
        return _read_path(scenario)
    if isinstance(scenario, str):
        return scenario if _looks_like_json(scenario) else _read_path(scenario)
    raise TypeError(f"{what}: expected a dict, JSON text, a path or None, not {type(scenario).__name__}")


T = TypeVar("T")


def _pretty_on_error(call: Callable[[bool], T]) -> T:
    """``call(False)``; if the core refuses, ``call(True)`` (dicts written with
    ``indent=2``), so that the ValueError's line and column point into that
    text rather than into one long line. The field path is the dict's own
    either way; the second call only happens on the way to an error."""
    try:
        return call(False)
    except ValueError:
        pass
    return call(True)


def paper() -> Dict[str, Any]:
    """The paper's scenario (``assets/scenarios/paper.json``, the built-in default) as a
    dict with every field, as ``load()`` gives it, ready to change any of them."""
    return json.loads(_sosmc.normalise(_sosmc.paper_json()))


def load(path_or_text: Union[str, "os.PathLike[str]"]) -> Dict[str, Any]:
    """Reads a scenario file (or JSON text) with the core's parser.

    Returns the whole scenario as a dict, every field filled in (a file only
    needs what it changes). A bad file raises ValueError naming the field, line
    and column, as ``sosmc run --scenario FILE`` does.
    """
    if isinstance(path_or_text, str) and _looks_like_json(path_or_text):
        text, where = path_or_text, "scenario"
    else:
        text, where = _read_path(path_or_text), f"scenario file `{os.fspath(path_or_text)}`"
    try:
        return json.loads(_sosmc.normalise(text))
    except ValueError as e:
        raise ValueError(f"{where}: {e}") from None


def preset(name: str) -> Dict[str, Any]:
    """A preset's design, e.g. ``{"coefficients": {"p2": 5.0, "p1": 12.0, "p0": 5.0}}``
    for ``"s33"``: the form of ``scenario["controller"]["placement"]["x_theta"]``.

    Put it there (and ``y_phi`` to None, linking y–φ to it) to fly that preset,
    as ``sosmc run --preset NAME`` does.
    """
    return json.loads(_sosmc.preset_json(name))


def presets() -> List[str]:
    """The preset names: reference, table1, s33, eq19, eq19-complex."""
    return list(_sosmc.preset_names())


def shapes() -> Dict[str, str]:
    """The shapes a design can be given by, name → what it is: the prototypes
    (binomial, butterworth, bessel, itae, and this loop's own itae-opt,
    iae-opt, itae-opt-ff), then each preset's own shape."""
    return dict(_sosmc.shape_names())


def design(
    shape: Union[str, Mapping[str, float], None] = None,
    omega0: Optional[float] = None,
    *,
    preset: Optional[str] = None,
) -> Dict[str, Any]:
    """A design from its speed and shape, the form of
    ``scenario["controller"]["placement"]["x_theta"]`` (as ``preset()`` gives).

    ``design(shape="itae-opt", omega0=2)`` is a prototype at ω0 = 2 rad/s
    (λ³ + a2·ω0 λ² + a1·ω0² λ + ω0³); ``design(shape={"a2": 2.5, "a1": 3},
    omega0=2)`` a shape of your own; ``design(preset="s33", omega0=2)`` (or
    ``shape="s33"``) re-times a preset keeping its shape and form, and with no
    ``omega0`` gives the preset's own design, bit for bit. ``sosmc run
    --shape NAME --omega0 W`` and ``--preset NAME --omega0 W`` fly the same.

    Raises ValueError naming the keyword: ``omega0`` not a finite number > 0
    (or missing for a prototype), an unknown ``shape`` (the message lists
    them), a shape that is not Hurwitz (a2 > 0, a1 > 0, a2·a1 > 1), an unknown
    ``preset``, or both ``shape`` and ``preset``.
    """
    if omega0 is not None:
        if isinstance(omega0, bool) or not isinstance(omega0, (int, float)):
            raise TypeError(f"omega0: a number, got {type(omega0).__name__}")
        omega0 = float(omega0)
    if shape is not None and not isinstance(shape, (str, Mapping)):
        raise TypeError(f"shape: a name or {{'a2': .., 'a1': ..}}, got {type(shape).__name__}")
    shape_json = None if shape is None else json.dumps(shape if isinstance(shape, str) else dict(shape))
    return json.loads(_sosmc.design_json(preset, shape_json, omega0))


def speed_and_shape(design: Union[str, Mapping[str, Any]]) -> Dict[str, Any]:
    """The speed ω0 = p0^(1/3) and normalised shape μ³ + a2μ² + a1μ + 1 of a
    design (a design dict in any form the scenario reads, ``{"shape": ..,
    "omega0": ..}`` included, or a preset's name):
    ``{"omega0", "a2", "a1", "names", "coefficients": {"p2", "p1", "p0"}}``,
    ``names`` the known shapes it matches (e.g. ``["binomial", "reference"]``
    for ``"reference"``), as ``sosmc presets`` shows them. A design that is
    not Hurwitz has no speed: ValueError naming ``design``."""
    if not isinstance(design, (str, Mapping)):
        raise TypeError(f"design: a preset name or a design dict, got {type(design).__name__}")
    text = json.dumps(design if isinstance(design, str) else dict(design))
    return json.loads(_sosmc.speed_and_shape_json(text))


class Result:
    """One run: the trajectory (every ``record_every`` steps plus the last state)
    as numpy arrays, the metrics and the outcome.

    Arrays (n samples): ``t`` (n,); ``states`` (n, 12) with ``state_names``;
    ``u`` (n, 4) commanded inputs with ``u_names``; ``surfaces`` (n, 4) the
    sliding variables s1..s4 with ``surface_names``; ``reference`` (n, 4) x, y,
    z, ψ references with ``reference_names``; and ``omega_sq`` (rotor ω²),
    ``coefficients`` (c1..c8), ``u_applied`` (what the plant received), each
    with its ``*_names``. The names are the trajectory CSV's columns.

    ``metrics`` is the dict ``sosmc run --json`` prints as "metrics";
    ``outcome`` is ``{"status": "completed"}`` or ``{"status": "diverged", "t":
    ..., "step": ..., "reason": ...}``; ``diverged`` says which; ``design`` the
    two channels' designed polynomials; ``steps``; ``checksum`` (16 hex digits,
    with ``run(..., checksum=True)``, as ``sosmc run --json --checksum``).

    With a ``sensors`` section in the scenario the law flew on an estimate:
    ``estimated`` (n, 12) is it at each sample (columns ``state_names``) and
    ``estimation`` its RMS errors (``rmse_position``, ``rmse_velocity``,
    ``rmse_tilt``, ``rmse_yaw``, ``max_tilt``); both are None without.
    """

    state_names: List[str] = CSV_COLUMNS[1:13]
    u_names: List[str] = CSV_COLUMNS[13:17]
    surface_names: List[str] = CSV_COLUMNS[17:21]
    reference_names: List[str] = CSV_COLUMNS[21:25]
    omega_sq_names: List[str] = CSV_COLUMNS[25:29]
    coefficient_names: List[str] = CSV_COLUMNS[29:37]
    u_applied_names: List[str] = CSV_COLUMNS[37:41]

    def __init__(self, raw: Dict[str, Any]) -> None:
        # Views of the samples as the core stored them (no copy), read-only:
        # ``np.array(r.states)`` or ``.copy()`` gives an array to change.
        views = {name: np.asarray(block) for name, block in raw["blocks"].items()}
        self.t: np.ndarray = views["t"]
        self.states: np.ndarray = views["states"]
        self.u: np.ndarray = views["u"]
        self.surfaces: np.ndarray = views["surfaces"]
        self.reference: np.ndarray = views["reference"]
        self.omega_sq: np.ndarray = views["omega_sq"]
        self.coefficients: np.ndarray = views["coefficients"]
        self.u_applied: np.ndarray = views["u_applied"]
        self.steps: int = int(raw["steps"])
        self.checksum: Optional[str] = raw["checksum"]
        est = raw.get("estimated") or []
        self.estimated: Optional[np.ndarray] = np.array(est, dtype=np.float64).reshape(-1, 12) if est else None
        self._json = {k: raw[k] for k in ("metrics", "outcome", "design")}
        self._estimation = raw.get("estimation", "null")
        self._parsed: Dict[str, Any] = {}

    def _get(self, key: str) -> Any:
        # Read when first asked for: a study that only wants the arrays pays nothing.
        if key not in self._parsed:
            self._parsed[key] = json.loads(self._json[key])
        return self._parsed[key]

    @property
    def metrics(self) -> Dict[str, Any]:
        """The metrics, as ``sosmc run --json``'s "metrics" (serde of ``sosmc::Metrics``)."""
        return self._get("metrics")

    @property
    def outcome(self) -> Dict[str, Any]:
        """``{"status": "completed"}`` or ``{"status": "diverged", "t", "step", "reason"}``."""
        return self._get("outcome")

    @property
    def design(self) -> List[Dict[str, Any]]:
        """The x–θ and y–φ designs: cubic, poles, Hurwitz, ζ, ωn, settling estimate."""
        return self._get("design")

    @property
    def estimation(self) -> Optional[Dict[str, float]]:
        """The estimate's RMS errors when the law flew on sensors, else None."""
        return json.loads(self._estimation)

    @property
    def diverged(self) -> bool:
        """True when the divergence checks stopped the run (see ``outcome``)."""
        return self.outcome.get("status") == "diverged"

    def _blocks(self) -> Iterable[Tuple[List[str], np.ndarray]]:
        yield ["t"], self.t.reshape(-1, 1)
        yield self.state_names, self.states
        yield self.u_names, self.u
        yield self.surface_names, self.surfaces
        yield self.reference_names, self.reference
        yield self.omega_sq_names, self.omega_sq
        yield self.coefficient_names, self.coefficients
        yield self.u_applied_names, self.u_applied

    def column(self, name: str) -> np.ndarray:
        """One trajectory column by its CSV name (``x``, ``dtheta``, ``u2``, ``psi_ref``, ...)."""
        for names, block in self._blocks():
            if name in names:
                return block[:, names.index(name)]
        raise KeyError(f"no column `{name}` (one of: {', '.join(CSV_COLUMNS)})")

    def columns(self) -> Dict[str, np.ndarray]:
        """Every trajectory column by its CSV name, in the CSV's order."""
        out: Dict[str, np.ndarray] = {}
        for names, block in self._blocks():
            for i, name in enumerate(names):
                out[name] = block[:, i]
        return out

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        o = self.outcome
        how = "completed" if not self.diverged else f"diverged at t = {o.get('t')} s: {o.get('reason')}"
        return f"<sosmc.Result {len(self)} samples, {self.steps} steps, {how}>"


def run(
    scenario: ScenarioLike = None,
    *,
    checksum: bool = False,
    controller: Any = None,
    control_rate: Optional[float] = None,
    delay: Optional[float] = None,
    motor_tau: Optional[float] = None,
    sliding: Optional[str] = None,
    estimator: Optional[str] = None,
) -> Result:
    """Flies one scenario (a dict, JSON text or a path; None: the paper's).

    ``checksum=True`` also hashes every state at every step (FNV-1a), the
    ``checksum`` of ``sosmc run --json --checksum``. The GIL is released while
    it simulates. Raises ValueError (the core's message, naming the field) for
    a scenario the core refuses; a diverged run is returned, not raised.

    ``controller``: any object with ``update(t, state, reference)`` returning
    u1..u4 (4 numbers: a tuple, a list or a numpy array) flies instead of the
    scenario's law, in the same loop, so the result has every metric, array
    and check a Rust law's has (the ``design`` and ``surfaces`` are the
    scenario's and zero). ``state`` is the measured state (12, the lab's
    order, with the scenario's noise), ``reference`` 12 numbers: x, y, z, ψ
    references, their velocities, their accelerations; both are fresh
    read-only float64 arrays each call. Its ``reset()``, if it has one, is
    called first. The GIL is held (the law is Python). No ``update`` →
    TypeError; a result that is not 4 numbers → TypeError or ValueError; an
    exception in ``update`` (Ctrl-C's KeyboardInterrupt too) stops the run and
    is raised. ``controller`` may instead name a kind (``"sosmc"``, ``"pid"``,
    ``"super-twisting"``): ``controller.kind``, as ``--controller``.

    The loop's keywords set the scenario's fields as the CLI's flags do:
    ``control_rate`` (Hz, ``mixer.control_period`` = 1/rate), ``delay`` (s,
    ``mixer.delay``), ``motor_tau`` (s, ``mixer.motor.tau``, a lag without
    limits if the scenario has no motor) and ``sliding`` (``"explicit"`` or
    ``"implicit"``, ``controller.gains.sliding``). ``estimator``
    (``"ideal"``: the law on the true state, no ``sensors``; ``"kalman"``: on
    the estimate of the scenario's ``sensors``, or their defaults) is
    ``--estimator``; the result then has ``estimated`` and ``estimation``.
    A bad value raises ValueError naming the keyword.
    """
    kind = None
    if isinstance(controller, str):
        kind, controller = _loop.kind_name(controller), None
    loop = dict(
        control_rate=control_rate, delay=delay, motor_tau=motor_tau, sliding=sliding, estimator=estimator, kind=kind
    )

    def text_of(pretty: bool) -> Optional[str]:
        return _loop.apply(_text(scenario, pretty=pretty), **loop)

    if controller is None:
        return Result(_pretty_on_error(lambda pretty: _sosmc.run(text_of(pretty), checksum)))
    # The scenario is read first, so that a law's own ValueError is not taken
    # for the scenario's (and the run is not flown twice).
    text = text_of(False)
    if text is not None:
        _pretty_on_error(lambda pretty: _sosmc.normalise(text_of(pretty)))
    return Result(_sosmc.run(text, checksum, controller))


def export(
    scenario: ScenarioLike = None, *, format: str = "json", force: bool = False, source: Optional[str] = None
) -> Union[str, Dict[str, Any]]:
    """``sosmc export`` from Python: the gains and parameters a firmware needs.

    ``format`` is ``"json"`` (returned as a dict), ``"c"`` (a ``SosmcFwConfig``
    initialiser for ``sosmc_fw.h``) or ``"rust"`` (a ``sosmc_fw::Config<f32>``),
    both returned as text. The file names the scenario and ``source`` (default:
    "Python"). An unstable design, or one whose run diverges in the lab, raises
    ValueError unless ``force=True``, which flags the export.
    """
    src = "Python" if source is None else str(source)
    text = _pretty_on_error(lambda pretty: _sosmc.export_design(_text(scenario, pretty=pretty), format, src, force))
    return json.loads(text) if format == "json" else text


def realised_poles(scenario: ScenarioLike = None, pose: Optional[Sequence[float]] = None) -> Dict[str, Any]:
    """The realised poles of the whole closed loop linearised at hover, as ``sosmc poles --json``.

    ``pose`` is (x, y, z, ψ), by default the last waypoint. Returns a dict:
    ``poles`` (numpy complex array, slowest first), ``modes`` (a list of
    ``{"name", "poles"}``, the loop split where it separates: x-theta, y-phi,
    z, psi), ``designed`` (the SOSMC's designed poles per channel, or None for
    the PID), ``at_equilibrium`` and ``residual`` (the poles mean something only
    at an equilibrium), ``switching_included``, ``stable``, ``pose``.
    """
    p = None if pose is None else [float(v) for v in pose]
    if p is not None and len(p) != 4:
        raise ValueError(f"pose: expected four numbers (x, y, z, psi), got {len(p)}")
    d = json.loads(_pretty_on_error(lambda pretty: _sosmc.realised_poles(_text(scenario, pretty=pretty), p)))

    def cx(ps: List[Dict[str, float]]) -> np.ndarray:
        return np.array([complex(q["re"], q["im"]) for q in ps], dtype=complex)

    d["poles"] = cx(d["poles"])
    for m in d["modes"]:
        m["poles"] = cx(m["poles"])
    if d["designed"] is not None:
        d["designed"] = {k: cx(v) for k, v in d["designed"].items()}
    return d


def _metric_number(v: Any) -> float:
    if v is None:
        return math.nan
    if v == "never":
        return math.inf
    return float(v)


class Study:
    """A batch's results: one row per run in index order, and the distributions.

    ``rows`` is a list of dicts keyed by the CSV's columns: ``run``, ``group``,
    the parameters (a Monte Carlo draw's plant, a sweep cell's poles),
    ``status`` (ok, diverged, invalid, unstable), ``stopped_at``, every metric
    (a float, ``"never"`` for a step that never settled, None for nothing to
    measure) and ``reason``. ``columns()`` gives the same as numpy arrays.
    ``summary`` is one dict per group (its counts, and each metric's n, never,
    mean, p5, p50, p95, worst over the runs that flew), as ``--json``'s
    "summary". ``to_csv()`` and ``to_json()`` are the bytes ``--csv`` and
    ``--json PATH`` write: the CSV a plain table (``pandas.read_csv`` reads it
    as it is), its header (kind, version, fingerprint, runs, shard) in the
    sidecar ``PATH.json`` beside it (``csv_sidecar()``; ``write_csv(path)``
    writes both), which ``sosmc merge`` reads.
    """

    def __init__(self, part: Part) -> None:
        self.part: Part = part
        self.header: Dict[str, Any] = json.loads(part.header_json())
        self._rows: Optional[List[Dict[str, Any]]] = None
        self._summary: Optional[List[Dict[str, Any]]] = None

    @property
    def kind(self) -> str:
        """``batch``, ``montecarlo`` or ``sweep``."""
        return str(self.header["kind"])

    @property
    def params(self) -> List[str]:
        """The parameter columns of this kind of study."""
        return list(self.header["params"])

    @property
    def rows(self) -> List[Dict[str, Any]]:
        if self._rows is None:
            self._rows = self.part.rows()
        return self._rows

    @property
    def summary(self) -> List[Dict[str, Any]]:
        if self._summary is None:
            self._summary = json.loads(self.part.summary_json())
        return self._summary

    def group(self, name: str) -> Dict[str, Any]:
        """One group's summary, with its metrics as a dict by key."""
        for g in self.summary:
            if g["group"] == name:
                out = dict(g)
                out["metrics"] = {m["key"]: m for m in g["metrics"]}
                return out
        raise KeyError(f"no group `{name}` (groups: {', '.join(g['group'] for g in self.summary)})")

    def columns(self) -> Dict[str, np.ndarray]:
        """The rows as numpy columns: ``run`` (int), ``group``, ``status`` and
        ``reason`` (str), parameters and ``stopped_at`` (float, NaN when none),
        metrics (float; a step that never settled is +inf, nothing to measure NaN)."""
        rows = self.rows
        out: Dict[str, np.ndarray] = {"run": np.array([r["run"] for r in rows], dtype=np.int64)}
        out["group"] = np.array([r["group"] for r in rows], dtype=object)
        for p in self.params:
            out[p] = np.array([r[p] for r in rows], dtype=float)
        out["status"] = np.array([r["status"] for r in rows], dtype=object)
        out["stopped_at"] = np.array([math.nan if r["stopped_at"] is None else r["stopped_at"] for r in rows], dtype=float)
        for k in self.header["metrics"]:
            out[k] = np.array([_metric_number(r[k]) for r in rows], dtype=float)
        out["reason"] = np.array([r["reason"] for r in rows], dtype=object)
        return out

    def grid(self, metric: str = "rmse.x") -> np.ndarray:
        """A sweep's metric as a (y count, x count) array, as ``sosmc sweep``'s grid:
        NaN where the cell did not fly the whole run (unstable, diverged, no pair)."""
        if self.kind != "sweep":
            raise ValueError(f"grid: a {self.kind} is not a sweep")
        if metric not in self.header["metrics"]:
            raise KeyError(f"no metric `{metric}` (one of: {', '.join(self.header['metrics'])})")
        rows = self.rows
        nx = int(max(r["ix"] for r in rows)) + 1 if rows else 0
        ny = int(max(r["iy"] for r in rows)) + 1 if rows else 0
        g = np.full((ny, nx), math.nan)
        for r in rows:
            if r["status"] == "ok":
                g[int(r["iy"]), int(r["ix"])] = _metric_number(r[metric])
        return g

    def to_csv(self) -> str:
        return self.part.to_csv()

    def csv_sidecar(self) -> str:
        """The text of the CSV's sidecar ``PATH.json``: ``{"batch": header}``."""
        return self.part.csv_sidecar()

    def write_csv(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Writes ``to_csv()`` to ``path`` and ``csv_sidecar()`` to ``path + ".json"``,
        as ``--csv PATH`` does (so ``sosmc merge`` takes the part). Each file goes to
        a temporary beside it first and is renamed into place once both are written."""
        p = os.fspath(path)
        files = [(p, self.to_csv()), (p + ".json", self.csv_sidecar())]
        staged = []
        try:
            for dest, text in files:
                tmp = os.path.join(os.path.dirname(dest) or ".", f".{os.path.basename(dest)}.{os.getpid()}.partial")
                staged.append(tmp)
                with open(tmp, "w", encoding="utf-8", newline="") as f:
                    f.write(text)
            for (dest, _), tmp in zip(files, staged):
                os.replace(tmp, dest)
        finally:
            for tmp in staged:
                if os.path.exists(tmp):
                    os.remove(tmp)

    def to_json(self) -> str:
        return self.part.to_json()

    def __len__(self) -> int:
        return len(self.part)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Study) and self.part == other.part

    def __repr__(self) -> str:
        groups = ", ".join(f"{g['group']}: {g['ok']} ok, {g['diverged']} diverged" for g in self.summary)
        return f"<sosmc.Study {self.kind}, {len(self)} of {self.header['runs']} runs ({groups})>"


def _shard(shard: Optional[Tuple[int, int]]) -> Optional[Tuple[int, int]]:
    if shard is None:
        return None
    if isinstance(shard, str):
        i, _, n = shard.partition("/")
        try:
            return int(i), int(n)
        except ValueError:
            raise ValueError(f"shard: `{shard}` is not of the form I/N (e.g. 1/4)") from None
    i, n = shard
    return int(i), int(n)


def _opt_float(v: Optional[float], what: str) -> Optional[float]:
    if v is None:
        return None
    x = float(v)
    if not math.isfinite(x):
        raise ValueError(f"{what}: must be a finite number, got {v}")
    return x


def montecarlo_spec(
    runs: int = 100,
    spread: float = 10.0,
    seed: int = 1,
    presets: Sequence[str] = (),
    controllers: Sequence[str] = (),
    wind: float = 0.0,
    vary_noise: bool = False,
    scenario: ScenarioLike = None,
    phi: Optional[float] = None,
    dt: Optional[float] = None,
    control_rate: Optional[float] = None,
    delay: Optional[float] = None,
    motor_tau: Optional[float] = None,
    sliding: Optional[str] = None,
    motor_tau_spread: float = 0.0,
    delay_spread: float = 0.0,
    sensor_noise_spread: float = 0.0,
    estimator: Optional[str] = None,
    control_rate_spread: float = 0.0,
) -> Spec:
    """The Monte Carlo study ``montecarlo()`` runs, built and validated but not run
    (for ``sosmc.dask`` or a runner of your own: ``spec.run(shard=(i, n))``)."""
    if isinstance(presets, str) or isinstance(controllers, str):
        raise TypeError("presets and controllers are lists of names, e.g. presets=['s33']")
    if int(runs) < 1:
        raise ValueError("runs: must be at least 1")
    if int(seed) < 0:
        raise ValueError("seed: must be 0 or more")
    options = dict(
        runs=int(runs),
        spread=float(spread),
        seed=int(seed),
        presets=[str(p) for p in presets],
        controllers=[str(c) for c in controllers],
        wind=float(wind),
        vary_noise=bool(vary_noise),
        phi=_opt_float(phi, "phi"),
        dt=_opt_float(dt, "dt"),
        motor_tau_spread=float(motor_tau_spread),
        delay_spread=float(delay_spread),
        sensor_noise_spread=float(sensor_noise_spread),
        control_rate_spread=float(control_rate_spread),
    )
    loop = dict(
        dt=options["dt"], control_rate=control_rate, delay=delay, motor_tau=motor_tau, sliding=sliding, estimator=estimator
    )
    return _pretty_on_error(
        lambda pretty: _sosmc.montecarlo_spec(dict(options, scenario=_loop.apply(_text(scenario, pretty=pretty), **loop)))
    )


def montecarlo(
    runs: int = 100,
    spread: float = 10.0,
    seed: int = 1,
    presets: Sequence[str] = (),
    controllers: Sequence[str] = (),
    wind: float = 0.0,
    vary_noise: bool = False,
    scenario: ScenarioLike = None,
    phi: Optional[float] = None,
    dt: Optional[float] = None,
    shard: Optional[Tuple[int, int]] = None,
    threads: int = 0,
    control_rate: Optional[float] = None,
    delay: Optional[float] = None,
    motor_tau: Optional[float] = None,
    sliding: Optional[str] = None,
    motor_tau_spread: float = 0.0,
    delay_spread: float = 0.0,
    sensor_noise_spread: float = 0.0,
    estimator: Optional[str] = None,
    control_rate_spread: float = 0.0,
    controller: Any = None,
) -> Study:
    """``sosmc montecarlo`` from Python: each variant flown on the same ``runs``
    plants drawn within ±``spread`` % of nominal (mass, inertias, drag).

    The variants are each of ``presets`` (the SOSMC with those poles), then each
    of ``controllers`` (``"sosmc"``, ``"pid"``, ``"super-twisting"``, with the scenario's
    own design),
    or the scenario as it is. ``seed`` is the master seed; ``wind`` the radius
    (N) of a constant horizontal wind drawn per plant; ``vary_noise`` gives each
    plant its own noise seed. ``shard=(i, n)`` runs only the i-th (1-based) of n
    interleaved slices (``--shard I/N``); ``threads`` = 0 uses every core.
    ``control_rate``, ``delay``, ``motor_tau``, ``sliding`` and ``estimator``
    set the loop as in ``run()``; ``motor_tau_spread`` (%, ``--motor-tau-spread``) draws each
    rotor's τ within ± that of the scenario's (it needs a motor lag);
    ``delay_spread`` (s, ``--delay-spread``) adds to each plant's delay one
    drawn in [0, that); ``sensor_noise_spread`` (%, ``--sensor-noise-spread``)
    scales each plant's sensor noises by one factor within ± that (it needs
    ``sensors``); ``control_rate_spread`` (%, ``--control-rate-spread``) draws
    each plant's control period within ± that, rounded to whole steps (it
    needs a sampled loop, ``control_rate``).
    ``controller``: see :func:`batch`.
    """
    spec = montecarlo_spec(
        runs, spread, seed, presets, controllers, wind, vary_noise, scenario, phi, dt,
        control_rate, delay, motor_tau, sliding, motor_tau_spread, delay_spread, sensor_noise_spread,
        estimator, control_rate_spread,
    )
    return _run_spec(spec, shard, threads, controller)


def _axis(a: Union[str, Sequence[Any]], what: str) -> str:
    if isinstance(a, str):
        return a
    try:
        name, start, stop, count = a
    except (TypeError, ValueError):
        raise ValueError(f"{what}: give `NAME=FROM:TO:COUNT` or (name, from, to, count), not {a!r}") from None
    return f"{name}={float(start)!r}:{float(stop)!r}:{int(count)}"


def _holds(hold: Union[Mapping[str, float], Sequence[Any], None]) -> List[Tuple[str, float]]:
    if hold is None:
        return []
    if isinstance(hold, Mapping):
        return [(str(k), float(v)) for k, v in hold.items()]
    out = []
    for h in hold:
        if isinstance(h, str):
            name, eq, v = h.partition("=")
            if not eq:
                raise ValueError(f"hold: `{h}` is not NAME=VALUE (e.g. im=2.2)")
            try:
                out.append((name.strip(), float(v)))
            except ValueError:
                raise ValueError(f"hold: `{v.strip()}` is not a number") from None
        else:
            name, v = h
            out.append((str(name), float(v)))
    return out


def sweep_spec(
    x: Union[str, Sequence[Any]],
    y: Union[str, Sequence[Any]],
    hold: Union[Mapping[str, float], Sequence[Any], None] = None,
    preset: Optional[str] = None,
    scenario: ScenarioLike = None,
    phi: Optional[float] = None,
    dt: Optional[float] = None,
    control_rate: Optional[float] = None,
    delay: Optional[float] = None,
    motor_tau: Optional[float] = None,
    sliding: Optional[str] = None,
    estimator: Optional[str] = None,
) -> Spec:
    """The sweep ``sweep()`` runs, built and validated but not run."""
    loop = dict(
        dt=_opt_float(dt, "dt"), control_rate=control_rate, delay=delay, motor_tau=motor_tau, sliding=sliding,
        estimator=estimator,
    )
    return _pretty_on_error(lambda pretty: _sosmc.sweep_spec(
        _loop.apply(_text(scenario, pretty=pretty), **loop),
        _axis(x, "x"),
        _axis(y, "y"),
        _holds(hold),
        preset,
        _opt_float(phi, "phi"),
        _opt_float(dt, "dt"),
    ))


def sweep(
    x: Union[str, Sequence[Any]],
    y: Union[str, Sequence[Any]],
    hold: Union[Mapping[str, float], Sequence[Any], None] = None,
    preset: Optional[str] = None,
    scenario: ScenarioLike = None,
    phi: Optional[float] = None,
    dt: Optional[float] = None,
    shard: Optional[Tuple[int, int]] = None,
    threads: int = 0,
    control_rate: Optional[float] = None,
    delay: Optional[float] = None,
    motor_tau: Optional[float] = None,
    sliding: Optional[str] = None,
    estimator: Optional[str] = None,
    controller: Any = None,
) -> Study:
    """``sosmc sweep`` from Python: one full run per cell of a grid over two
    parameters of the x–θ polynomial (y–φ linked), or of the loop.

    ``x`` and ``y`` are axes ``"NAME=FROM:TO:COUNT"`` (or (name, from, to,
    count)), NAME one of real, re, im, zeta, wn (the poles), omega0, a2, a1
    (speed and shape, λ³ + a2ω0 λ² + a1ω0² λ + ω0³) or control_rate, delay,
    motor_tau, fix_latency, imu_noise (the loop and sensors around the
    scenario's own design; one family per sweep);
    ``hold`` fixes others
    (``{"im": 2.2}`` or ``["im=2.2"]``); what neither gives comes from the base
    design (``preset``, or the scenario's), its im first. Run k is cell
    (k mod nx, k // nx); ``Study.grid(metric)`` gives the grid. ``control_rate``,
    ``delay``, ``motor_tau``, ``sliding`` and ``estimator`` set the base's loop as in ``run()``.
    ``controller``: see :func:`batch` (a pole sweep then sweeps nothing the
    object flies, a loop sweep does).
    """
    spec = sweep_spec(x, y, hold, preset, scenario, phi, dt, control_rate, delay, motor_tau, sliding, estimator)
    return _run_spec(spec, shard, threads, controller)


def batch_spec(
    scenarios: Union[Sequence[ScenarioLike], Mapping[str, ScenarioLike], None] = None,
    *,
    names: Optional[Sequence[str]] = None,
    patches: Optional[Sequence[Any]] = None,
    base: ScenarioLike = None,
    phi: Optional[float] = None,
    dt: Optional[float] = None,
) -> Spec:
    """The batch ``batch()`` runs, built and validated but not run."""
    if (scenarios is None) == (patches is None):
        raise ValueError("give scenarios, or patches (onto base, or the paper's), not both or neither")
    if base is not None and patches is None:
        raise ValueError("base goes with patches (a list of scenarios has no base)")
    if patches is not None:
        items = []
        for i, p in enumerate(patches):
            if isinstance(p, Mapping) and "patch" in p:
                extra = set(p) - {"name", "patch"}
                if extra:
                    raise ValueError(f"patches[{i}]: unknown key `{sorted(extra)[0]}` (expected `name` and `patch`)")
                name = p.get("name", f"patch {i + 1}")
                if not isinstance(name, str):
                    raise ValueError(f"patches[{i}]: `name` must be text, not {name!r}")
                items.append((name, json.dumps(p["patch"])))
            elif isinstance(p, Mapping):
                items.append((f"patch {i + 1}", json.dumps(p)))
            else:
                raise ValueError(f"patches[{i}]: a patch is a dict, not {type(p).__name__}")
        return _pretty_on_error(
            lambda pretty: _sosmc.patches_spec(
                _text(base, "base", pretty=pretty), items, _opt_float(phi, "phi"), _opt_float(dt, "dt")
            )
        )
    assert scenarios is not None
    if isinstance(scenarios, Mapping):
        pairs = [(str(k), v) for k, v in scenarios.items()]
    else:
        seq = list(scenarios)
        if names is not None:
            names = list(names)
            if len(names) != len(seq):
                raise ValueError(f"names: {len(names)} names for {len(seq)} scenarios")
        else:
            names = [f"scenario {i + 1}" for i in range(len(seq))]
        pairs = list(zip(names, seq))
    if not pairs:
        raise ValueError("scenarios: nothing to run")
    phi_, dt_ = _opt_float(phi, "phi"), _opt_float(dt, "dt")

    def build(pretty: bool) -> Spec:
        items = []
        for i, (name, sc) in enumerate(pairs):
            text = _text(sc, f"scenarios[{i}]", pretty=pretty)
            items.append((name, text if text is not None else _sosmc.paper_json()))
        return _sosmc.list_spec(items, phi_, dt_)

    return _pretty_on_error(build)


def batch(
    scenarios: Union[Sequence[ScenarioLike], Mapping[str, ScenarioLike], None] = None,
    *,
    names: Optional[Sequence[str]] = None,
    patches: Optional[Sequence[Any]] = None,
    base: ScenarioLike = None,
    phi: Optional[float] = None,
    dt: Optional[float] = None,
    shard: Optional[Tuple[int, int]] = None,
    threads: int = 0,
    controller: Any = None,
) -> Study:
    """``sosmc batch`` from Python: each scenario once, or each merge patch onto ``base``.

    ``scenarios`` is a list of scenarios (dicts, JSON texts or paths; grouped
    as ``names`` or "scenario 1", "scenario 2", ...) or a dict name → scenario;
    one the core refuses raises ValueError naming it. ``patches`` is a list of
    merge patches (``{...}`` or ``{"name": ..., "patch": {...}}``) onto ``base``
    (the paper's by default); a patch the scenario refuses is an ``invalid`` row.

    ``controller``, any object ``run(sc, controller=obj)`` takes, flies every
    run instead of its scenario's own law: the same plant, loop, checks,
    metrics and rows, the runs one after another on this thread (the law is
    Python; ``threads`` is then unused). Its ``reset()``, if any, starts each
    run; without one, whatever it holds carries over from run to run. No run
    is ``unstable`` (the scenario's design does not fly). The part's
    fingerprint gains ``+python:MODULE.CLASS``, so ``merge`` joins only parts
    flown by the same kind of law. An exception in ``update`` (Ctrl-C too)
    stops the study and is raised.
    """
    spec = batch_spec(scenarios, names=names, patches=patches, base=base, phi=phi, dt=dt)
    return _run_spec(spec, shard, threads, controller)


def _run_spec(spec: Spec, shard: Optional[Tuple[int, int]], threads: int, controller: Any) -> Study:
    if controller is None:
        return Study(spec.run(_shard(shard), int(threads)))
    return Study(spec.run(_shard(shard), int(threads), controller))


def optimize(
    scenario: ScenarioLike = None,
    *,
    cost: Optional[str] = None,
    weights: Optional[Mapping[str, float]] = None,
    start: Optional[Sequence[str]] = None,
    starts: int = 2,
    robust: Optional[int] = None,
    spread: float = 10.0,
    seed: int = 1,
    max_evals: int = 300,
    form: str = "pair",
    max_pole: float = 10.0,
    min_zeta: float = 0.7,
    min_decay: float = 0.4,
    phi: Optional[float] = None,
    dt: Optional[float] = None,
    threads: int = 0,
    control_rate: Optional[float] = None,
    delay: Optional[float] = None,
    motor_tau: Optional[float] = None,
    sliding: Optional[str] = None,
    estimator: Optional[str] = None,
    omega0: Optional[float] = None,
    fastest: bool = False,
    max_tilt: Optional[float] = None,
    realisable: bool = False,
    settled: bool = False,
) -> Dict[str, Any]:
    """``sosmc optimize`` from Python: the x–θ poles (y–φ linked) that minimise a cost,
    or one of the two questions of "optimum", as the CLI's flags ask them.

    Nelder–Mead from the presets (``start``: their names; default all five),
    inside the region every Re p ≤ −``min_decay``, the pair's ζ ≥ ``min_zeta``
    and |p| ≤ ``max_pole``. ``cost`` is a weighted sum of metric keys (default:
    RMSE x + y, 0.001·chattering of u2 and u3, and the peak tilts), and
    ``weights`` sets terms on it by name (``{"chattering": 0.01, "tilt": 0}``;
    0 drops a term). With ``robust=N`` a design's cost is the mean over N
    plants within ±``spread`` % (``seed``), flown on every core.

    Returns the dict of ``sosmc optimize --json``: ``best`` (``design`` in the
    scenario's form, ``poles``, ``polynomial``, ``cost``, ``metrics``,
    ``limits``: the region's limits it sits on), ``region``, ``presets``
    (each one's ``cost`` and ``inside_region``), ``evals``, ``runs``,
    ``seconds`` and the search ``path``. A bad argument raises ValueError
    naming it; Ctrl-C stops the search (KeyboardInterrupt). ``control_rate``,
    ``delay``, ``motor_tau``, ``sliding`` and ``estimator`` set the loop as in ``run()``.

    The two questions (``sosmc optimize --omega0 W`` and ``--fastest``):

    - ``omega0=W``: the optimum *shape* at this fixed speed (rad/s, > 0):
      Nelder–Mead over (a2, a1) from the best prototype or preset shape at
      ω0, priced by ``cost``/``weights`` within ``max_evals``. Returns the dict
      of ``sosmc optimize --omega0 W --json``: ``best`` (``name``, ``a2``,
      ``a1``, ``cost``, ``breaches``), ``polynomial``, ``cubic``, ``poles``,
      ``candidates``, ``evals``, ``constraints``, ``infeasible``.
    - ``fastest=True``: the fastest ω0 of every prototype and preset shape
      within the bounds (bisection over 0.25…8 rad/s; the tilt bound is
      0.1 rad unless ``max_tilt`` says otherwise). Returns the dict of
      ``sosmc optimize --fastest --json``: ``answer`` (the shape's name),
      ``shapes`` (each one's ``omega0``, ``outside``, ``why``, ``rmse``),
      ``max_tilt``, ``realisable``, ``settled``, ``range``, ``steps``, ``infeasible``.

    ``max_tilt`` (peak |φ|, |θ|, rad), ``realisable`` (no step needing ω² < 0)
    and ``settled`` (every x, y step settled to 2 % before the next) are hard
    constraints of either question. When no design meets them the answer is
    the least-violating one with ``infeasible`` True (its ``breaches``, or the
    shapes' ``why``, name the violated constraints). They are refused
    (ValueError naming the keyword) without ``omega0`` or ``fastest``, as
    ``fastest`` is with ``omega0``.
    """
    w = None
    if weights is not None:
        if not isinstance(weights, Mapping):
            raise ValueError(f"weights: a dict name → weight, not {type(weights).__name__}")
        w = ",".join(f"{k}={_opt_float(v, f'weights[{k!r}]')}" for k, v in weights.items())
    names = [start] if isinstance(start, str) else list(start or [])
    options = dict(
        cost=cost,
        weights=w,
        start=names,
        starts=int(starts),
        robust=None if robust is None else int(robust),
        spread=float(spread),
        seed=int(seed),
        max_evals=int(max_evals),
        form=str(form),
        max_pole=float(max_pole),
        min_zeta=float(min_zeta),
        min_decay=float(min_decay),
        phi=_opt_float(phi, "phi"),
        dt=_opt_float(dt, "dt"),
        threads=int(threads),
        omega0=_opt_float(omega0, "omega0"),
        fastest=bool(fastest),
        max_tilt=_opt_float(max_tilt, "max_tilt"),
        realisable=bool(realisable),
        settled=bool(settled),
    )
    loop = dict(
        dt=options["dt"], control_rate=control_rate, delay=delay, motor_tau=motor_tau, sliding=sliding, estimator=estimator
    )
    return json.loads(
        _pretty_on_error(
            lambda pretty: _sosmc.optimize_json(dict(options, scenario=_loop.apply(_text(scenario, pretty=pretty), **loop)))
        )
    )
