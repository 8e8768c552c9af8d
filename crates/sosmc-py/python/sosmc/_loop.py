"""The loop's keywords (``control_rate=``, ``delay=``, ``motor_tau=``,
``sliding=``, a controller kind by name), set on a scenario as the CLI's
``--control-rate``, ``--delay``, ``--motor-tau``, ``--sliding`` and
``--controller`` set them:

    control_rate = f   ->  mixer.control_period = 1/f
    delay = D          ->  mixer.delay = D
    motor_tau = tau    ->  mixer.motor.tau = tau (a lag without limits if none)
    sliding = form     ->  controller.gains.sliding
    estimator = name   ->  sensors ("ideal": none; "kalman": the scenario's, or the defaults)
    kind               ->  controller.kind

Without any of them the scenario's text goes to the core untouched (the same
bits as before they existed). With them, the scenario is read by the core,
changed as a dict and written back: JSON numbers round-trip exactly both ways,
so a keyword flies what the scenario field would. A value the core refuses
raises ValueError naming the keyword.
"""

from __future__ import annotations

import json
import math
from typing import Any, Callable, Dict, Optional

from . import _sosmc

SLIDING = ("explicit", "implicit")
ESTIMATORS = ("ideal", "kalman")
KINDS = ("sosmc", "pid", "super-twisting")

# The core's field of each keyword, to name the keyword in its refusal.
_FIELDS = (
    ("mixer.control_period", "control_rate"),
    ("mixer.delay", "delay"),
    ("mixer.motor", "motor_tau"),
    ("controller.gains.sliding", "sliding"),
    ("sensors", "estimator"),
    ("controller.kind", "controller"),
)


def _number(v: Any, what: str, ok: Callable[[float], bool], need: str) -> float:
    if isinstance(v, bool):
        raise ValueError(f"{what}: must be {need}, got {v!r}")
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{what}: must be {need}, got {v!r}") from None
    if not (math.isfinite(x) and ok(x)):
        raise ValueError(f"{what}: must be {need}, got {v!r}")
    return x


def kind_name(v: Any) -> str:
    """A controller kind by name, or ValueError naming ``controller``."""
    if v not in KINDS:
        raise ValueError(f"controller: unknown kind {v!r} (one of: {', '.join(KINDS)})")
    return str(v)


def apply(
    text: Optional[str],
    *,
    dt: Optional[float] = None,
    control_rate: Any = None,
    delay: Any = None,
    motor_tau: Any = None,
    sliding: Any = None,
    estimator: Any = None,
    kind: Optional[str] = None,
) -> Optional[str]:
    """The scenario text (None: the paper's) with the given keywords set."""
    given: Dict[str, Any] = {
        k: v
        for k, v in (
            ("control_rate", control_rate),
            ("delay", delay),
            ("motor_tau", motor_tau),
            ("sliding", sliding),
            ("estimator", estimator),
            ("controller", kind),
        )
        if v is not None
    }
    if not given:
        return text
    # Each keyword's own check first, so a bad value is named before the file is read.
    hz = None if control_rate is None else _number(control_rate, "control_rate", lambda x: x > 0, "a rate > 0 Hz")
    d_s = None if delay is None else _number(delay, "delay", lambda x: x >= 0, "a delay >= 0 s")
    tau = None if motor_tau is None else _number(motor_tau, "motor_tau", lambda x: x > 0, "a time constant > 0 s")
    if sliding is not None and sliding not in SLIDING:
        raise ValueError(f"sliding: must be one of {', '.join(SLIDING)}, got {sliding!r}")
    if estimator is not None and estimator not in ESTIMATORS:
        raise ValueError(f"estimator: must be one of {', '.join(ESTIMATORS)}, got {estimator!r}")
    if kind is not None:
        kind_name(kind)
    sc = json.loads(_sosmc.normalise(_sosmc.paper_json() if text is None else text))
    if dt is not None:
        sc["dt"] = float(dt)
    mixer = sc.setdefault("mixer", {})
    if hz is not None:
        mixer["control_period"] = 1.0 / hz
    if d_s is not None:
        mixer["delay"] = d_s
    if tau is not None:
        motor = mixer.get("motor") or {}
        motor["tau"] = tau
        mixer["motor"] = motor
    if sliding is not None:
        sc["controller"]["gains"]["sliding"] = sliding
    if estimator == "ideal":
        sc.pop("sensors", None)
    elif estimator == "kalman" and sc.get("sensors") is None:
        sc["sensors"] = {}
    if kind is not None:
        sc["controller"]["kind"] = kind
    out = json.dumps(sc)
    try:
        _sosmc.normalise(out)
    except ValueError as e:
        msg = str(e)
        for field, kw in _FIELDS:
            if msg.startswith(field) and kw in given:
                raise ValueError(f"{kw}={given[kw]!r}: {msg}") from None
        raise
    return out
