"""``VecEnv``: n quadrotors on the lab's plant, stepped together by a Python law.

The stepping is the core's (``sosmc::stepper``): the run's own loop cut at the
law, with the scenario's reference, measurement noise, mixer (saturation),
sampled loop (control period, delay, rotor lag), disturbances, integrator and
divergence checks. Driven with the lab's own law it gives ``sosmc.run``'s
states bit for bit (tests/test_vecenv.py). It runs in Rust with the GIL
released; arrays cross as bytes that numpy reads in place (one copy per array
and step, no per-element conversion).
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from . import _sosmc

__all__ = ["VecEnv", "Law"]


def _rows(b: bytes, n: int, width: int) -> np.ndarray:
    return np.frombuffer(b, dtype=np.float64).reshape(n, width)


class VecEnv:
    """n quadrotors flying one scenario side by side, the law given from Python.

    ``VecEnv(n, scenario=None, seed=None, action="inputs", threads=1)``: ``scenario`` as
    everywhere in ``sosmc`` (a dict, JSON text, a path; None: the paper's);
    ``action`` ``"inputs"`` (u1..u4: thrust in N and the three moment inputs,
    what the lab's laws output) or ``"omega2"`` (the rotors' ω1²..ω4², turned
    into u by eq. 7's mixer matrix before the scenario's mixer). Vehicle i
    draws its measurement noise from ``seed + i`` (default seed: the
    scenario's ``noise.seed``, so vehicle 0 is ``sosmc.run(scenario)``'s
    noise); every vehicle starts at the scenario's ``initial`` state.
    ``threads`` (default 1; 0: every core): threads a step may use, at least
    512 vehicles each; the results are the same bits whatever the split.

    The interface follows Gymnasium's ``VectorEnv`` (gymnasium is not needed):

    - ``reset(seed=None)`` → ``(obs, info)``; ``step(u)`` → ``(obs, reward,
      terminated, truncated, info)``.
    - ``obs`` (n, 12) float64: what the law measures, the state in the lab's
      order (``STATE_NAMES``: φ, φ̇, θ, θ̇, ψ, ψ̇, x, ẋ, y, ẏ, z, ż) with the
      scenario's noise. ``info["reference"]`` (n, 12): x, y, z, ψ references,
      then their velocities, then their accelerations (``REFERENCE_NAMES``);
      ``info["t"]`` the time, s (also ``self.t``).
    - ``u`` (n, 4) float64. One ``step`` is one control sample: ``control_dt``
      (``dt``, or the scenario's ``mixer.control_period``), its u held over it.
    - ``reward`` (n,) float64: −((x−x_r)² + (y−y_r)² + (z−z_r)² + (ψ−ψ_r)²) of
      the true state after the step; 0 for a vehicle that did not step; −inf
      for a state that is not finite.
    - ``terminated`` (n,) bool: the divergence checks stopped the vehicle
      (``statuses()`` gives the reason); ``truncated`` (n,) bool: it reached the
      scenario's end (t = duration).

    - Spaces, when the ``gymnasium`` package is importable (optional:
      ``pip install sosmc[gym]``): ``single_observation_space`` Box(−∞, ∞,
      (12,), float64), ``single_action_space`` Box(−∞, ∞, (4,), float64), and
      ``observation_space``/``action_space`` those batched to (n, 12) and
      (n, 4) (``gymnasium.vector.utils.batch_space``). Without gymnasium these
      four raise AttributeError saying so (``hasattr`` is False); the shapes
      are always ``observation_shape`` and ``action_shape``.

    Where it differs from Gymnasium: no autoreset (Gymnasium's "disabled"
    mode): a stopped vehicle stays stopped, keeps its last observation and
    flags, and ignores its row of u, until ``reset()``, which restarts all of
    them; ``step`` after every vehicle has stopped raises ValueError. The
    action space is unbounded: the plant takes any finite u (or ω²), and
    limits, if any, are the scenario's mixer's (``mixer.saturate``), applied
    inside the step rather than refused. It is not a subclass of
    ``gymnasium.vector.VectorEnv`` (so that gymnasium stays optional); no
    ``render``, no ``call``/``get_attr``/``set_attr``, no wrappers' ``unwrapped``.
    The arrays returned are fresh each step and read-only (``.copy()`` gives
    one to change).

    Bad input: u of another shape raises ValueError naming the shape expected;
    a numpy array of another dtype raises TypeError (anything else is
    converted with ``np.asarray(u, dtype=float64)``); a row with a NaN or an
    infinity stops that vehicle as diverged ("action u2 = NaN is not finite"),
    the others step on. ``n`` < 1, an unknown ``action``, or a scenario with
    ``control_update: "stage"`` (the law inside each RK4 stage) raise ValueError.
    """

    #: Gymnasium's metadata key: stopped vehicles are not reset automatically.
    metadata: Dict[str, Any] = {"autoreset_mode": "disabled"}

    #: The columns of ``info["reference"]``.
    REFERENCE_NAMES: List[str] = [
        f"{a}_ref{d}" for d in ("", "_dot", "_ddot") for a in ("x", "y", "z", "psi")
    ]

    def __init__(
        self, n: int, scenario: Any = None, seed: Optional[int] = None, action: str = "inputs", threads: int = 1
    ) -> None:
        from . import _pretty_on_error, _text

        if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
            raise TypeError(f"n: expected an int, got {type(n).__name__}")
        if n < 1:
            raise ValueError(f"n: the number of vehicles must be at least 1, got {n}")
        if seed is not None and (not isinstance(seed, (int, np.integer)) or seed < 0):
            raise ValueError(f"seed: expected a non-negative int or None, got {seed!r}")
        if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 0:
            raise ValueError(f"threads: expected an int >= 0 (0: every core), got {threads!r}")
        self._core = _pretty_on_error(
            lambda pretty: _sosmc.VecEnvCore(_text(scenario, pretty=pretty), int(n), seed, action, int(threads))
        )
        self.num_envs: int = int(n)
        self.action: str = action
        self.observation_shape: Tuple[int, int] = (self.num_envs, 12)
        self.action_shape: Tuple[int, int] = (self.num_envs, 4)
        #: Plant step and control sample, s; the scenario's length in plant steps.
        self.dt: float = self._core.dt
        self.control_dt: float = self._core.control_dt
        self.steps: int = self._core.steps
        self.t: float = 0.0

    def _spaces(self, name: str) -> Any:
        """The four Gymnasium spaces, made on first use; AttributeError naming
        the missing package when gymnasium cannot be imported."""
        spaces = self.__dict__.get("_gym_spaces")
        if spaces is None:
            try:
                from gymnasium import spaces as gs
                from gymnasium.vector.utils import batch_space
            except ImportError:
                raise AttributeError(
                    f"VecEnv.{name} needs the gymnasium package, which is not installed "
                    f"(pip install gymnasium, or sosmc[gym]); the shapes are "
                    f"observation_shape {self.observation_shape} and action_shape {self.action_shape}"
                ) from None
            obs = gs.Box(-np.inf, np.inf, shape=(12,), dtype=np.float64)
            act = gs.Box(-np.inf, np.inf, shape=(4,), dtype=np.float64)
            spaces = {
                "single_observation_space": obs,
                "single_action_space": act,
                "observation_space": batch_space(obs, self.num_envs),
                "action_space": batch_space(act, self.num_envs),
            }
            self.__dict__["_gym_spaces"] = spaces
        return spaces[name]

    @property
    def single_observation_space(self) -> Any:
        """One vehicle's observation: gymnasium Box(−∞, ∞, (12,), float64)."""
        return self._spaces("single_observation_space")

    @property
    def single_action_space(self) -> Any:
        """One vehicle's u (or ω²): gymnasium Box(−∞, ∞, (4,), float64)."""
        return self._spaces("single_action_space")

    @property
    def observation_space(self) -> Any:
        """The batch's observations: gymnasium Box of shape (n, 12)."""
        return self._spaces("observation_space")

    @property
    def action_space(self) -> Any:
        """The batch's u: gymnasium Box of shape (n, 4)."""
        return self._spaces("action_space")

    def _info(self, reference: bytes, t: float) -> Dict[str, Any]:
        self.t = t
        return {"reference": _rows(reference, self.num_envs, 12), "t": t}

    def reset(self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None) -> Tuple[np.ndarray, Dict[str, Any]]:
        """Every vehicle back to the initial state at t = 0; ``seed``: vehicle i's
        noise from ``seed + i`` (None: the last seed given). ``options`` is
        accepted for Gymnasium's signature and must be None."""
        if options is not None:
            raise ValueError("options: VecEnv.reset takes none")
        if seed is not None and (not isinstance(seed, (int, np.integer)) or seed < 0):
            raise ValueError(f"seed: expected a non-negative int or None, got {seed!r}")
        obs, ref, t = self._core.reset(None if seed is None else int(seed))
        return _rows(obs, self.num_envs, 12), self._info(ref, t)

    def step(self, u: Any) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
        """Applies ``u`` (n, 4) float64 for one control sample; see the class."""
        if isinstance(u, np.ndarray):
            if u.dtype != np.float64:
                raise TypeError(f"u: dtype {u.dtype}, expected float64 (shape {self.action_shape})")
        else:
            try:
                u = np.asarray(u, dtype=np.float64)
            except (TypeError, ValueError) as e:
                raise TypeError(f"u: cannot be read as float64 numbers of shape {self.action_shape}: {e}") from None
        if u.shape != self.action_shape:
            raise ValueError(f"u: shape {u.shape}, expected {self.action_shape} (a row of 4 per vehicle)")
        obs, ref, reward, term, trunc, t = self._core.step(np.ascontiguousarray(u).tobytes())
        n = self.num_envs
        return (
            _rows(obs, n, 12),
            np.frombuffer(reward, dtype=np.float64),
            np.frombuffer(term, dtype=np.bool_),
            np.frombuffer(trunc, dtype=np.bool_),
            self._info(ref, t),
        )

    def states(self) -> np.ndarray:
        """The true states (n, 12), without the measurement noise."""
        return _rows(self._core.states(), self.num_envs, 12)

    def statuses(self) -> List[Dict[str, Any]]:
        """Each vehicle's ``{"status": "flying" | "ended"}`` or ``{"status":
        "diverged", "t", "step", "reason"}``."""
        return list(self._core.statuses())

    def close(self) -> None:
        """Nothing to release (Gymnasium's signature)."""

    def __repr__(self) -> str:
        return f"<sosmc.VecEnv {self.num_envs} vehicles, t = {self.t:g} s, action {self.action!r}>"


class Law:
    """The scenario's own law (the SOSMC or PID its ``controller`` section
    configures) as a Python controller: ``update(t, state, reference)`` → u1..u4,
    ``reset()``. ``state`` is 12 numbers in the lab's order, ``reference`` the
    12 of ``VecEnv``'s ``info["reference"]`` rows. For driving ``VecEnv`` or
    ``sosmc.run(..., controller=...)`` with the lab's own outputs."""

    def __init__(self, scenario: Any = None) -> None:
        from . import _pretty_on_error, _text

        self._law = _pretty_on_error(lambda pretty: _sosmc.Law(_text(scenario, pretty=pretty)))

    def update(self, t: float, state: Any, reference: Any) -> Tuple[float, float, float, float]:
        return self._law.update(t, state, reference)

    def reset(self) -> None:
        self._law.reset()
