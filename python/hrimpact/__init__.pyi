# Type stubs of the hrimpact package (the compiled module hrimpact._hrimpact).
# Units: SI throughout (m, s, N, kg, rad, m/s, m/s^2) unless a name says otherwise.
from os import PathLike
from typing import Any, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt
from typing_extensions import TypedDict, Unpack

from . import iso as iso

__version__: str

Model = Literal["pmla", "human"]
ContactLaw = Literal["bilateral", "unilateral"]
Motion = Literal["decel", "reactive", "profile"]
PathArg = Union[str, PathLike]
Quantity = Union[float, str]  # a number in SI units, or a string with a unit ("20mm")
ParamsArg = Union[None, PathArg, Mapping[str, Union[float, str]], "FitSummary"]
# A CSV path (columns t [s], s [m], optional v [m/s]), an (n, 2) / (n, 3) array of knots,
# the arrays (t, s[, v]), or a mapping / DataFrame with columns "t", "s"[, "v"].
ProfileArg = Union[None, PathArg, npt.ArrayLike, Sequence[npt.ArrayLike],
                   Mapping[str, npt.ArrayLike]]
After = Literal["hold", "retract"]
TissueLaw = Literal["kelvin-voigt", "hunt-crossley"]
Range = Union[str, float, Tuple[float, float], Tuple[float, float, float], Sequence[float]]

class LimitMotionKwargs(TypedDict, total=False):
    """The robot's motion and contact law, as simulate() takes them (docs/motions.md).

    motion "decel" (default): decel [m/s^2]; "reactive": speed [m/s], detect_force [N],
    brake [m/s^2], latency [s] (default 0), after "hold" (default) | "retract" with
    retract_speed [m/s]; "profile": profile (a CSV path or arrays of knots t [s], s [m]
    [, v [m/s]]). contact "bilateral" (default) | "unilateral". robot_mass [kg] (decel,
    reactive hold; None: prescribed) with drive_force [N]; contact_law "kelvin-voigt" |
    "hunt-crossley" (None: the params'). Quantities may be strings
    with a unit ("20mm", "10ms"). Arguments of another motion are refused.
    """
    decel: Quantity  # [m/s^2]
    motion: Motion
    detect_force: Quantity  # [N]
    latency: Quantity  # [s]
    brake: Quantity  # [m/s^2]
    after: After
    retract_speed: Quantity  # [m/s]
    profile: ProfileArg
    contact: ContactLaw
    robot_mass: Optional[Quantity]  # [kg]; None: a prescribed motion (docs/model.md §11)
    drive_force: Quantity  # [N], with robot_mass
    contact_law: Optional[TissueLaw]  # None: the params' (docs/model.md §12)

class MotionKwargs(LimitMotionKwargs, total=False):
    """The motion keywords with decel's depth [m] (or contact speed [m/s], h = v^2/(2a))
    and reactive's approach speed [m/s]."""
    depth: Quantity  # [m]
    speed: Quantity  # [m/s]

class InputError(ValueError):
    """Bad input; the message is the library's one line naming the place."""

class SimulationError(RuntimeError):
    """A numerical failure; `status` is the library's status name."""
    status: str

class Result:
    """One simulated impact."""
    @property
    def metrics(self) -> Dict[str, Any]:
        """The keys of `hrimpact simulate --metrics-json` (events and status included)."""
    @property
    def samples(self) -> Dict[str, np.ndarray]:
        """Column -> array (the CSV columns): float64, modes int32."""
    @property
    def events(self) -> List[Dict[str, Any]]:
        """Every located mode switch: {'t' [s], 'kind', 'joint'}."""
    @property
    def status(self) -> str: ...
    @property
    def model(self) -> str: ...
    def to_pandas(self) -> Any:
        """The samples as a pandas.DataFrame."""

def simulate(
    model: Model,
    *,
    t_end: Optional[Quantity] = None,
    dt: Quantity = 1e-3,
    params: ParamsArg = None,
    rtol: float = 1e-8,
    method: Literal["dopri5", "dop853"] = "dopri5",
    samples: bool = True,
    **motion: Unpack[MotionKwargs],
) -> Result:
    """Simulates one impact (`hrimpact simulate`).

    motion "decel": depth [m] (or speed [m/s], h = v^2/(2a)) and decel [m/s^2];
    "reactive": speed [m/s], detect_force [N], brake [m/s^2], latency [s] (default 0),
    after "hold" | "retract" with retract_speed [m/s]; "profile": profile (a CSV path or
    arrays of knots t [s], s [m][, v [m/s]]). Quantities may be strings with a unit
    ("20mm", "10ms"). t_end [s] (None: the robot's stop + 0.5 s settling, the CLI's and
    the page's window), dt [s]. method: the integrator (docs/numerics.md). samples=False:
    metrics only (fastest). Raises TypeError
    (a wrong type or an unknown keyword, named), InputError (a bad value: the library's
    one-line message naming the argument) or SimulationError.
    """

def simulate_at(
    model: Model,
    *,
    times: npt.ArrayLike,
    t_end: Optional[Quantity] = None,
    params: ParamsArg = None,
    rtol: float = 1e-8,
    method: Literal["dopri5", "dop853"] = "dopri5",
    **motion: Unpack[MotionKwargs],
) -> Result:
    """Like simulate(), sampled at `times` [s] (finite, sorted, <= t_end; < 0: rest before
    contact)."""

def params(model: Model) -> Dict[str, float]:
    """Default parameters, name -> value in the unit of param_info()."""

def param_info(model: Model) -> List[Dict[str, Any]]:
    """name, unit, meaning, fitted, lower, upper of each parameter."""

def sweep(
    model: Model,
    *,
    depth: Optional[Range] = None,
    decel: Optional[Range] = None,
    motion: Literal["decel", "reactive"] = "decel",
    speed: Optional[Range] = None,
    detect_force: Optional[Range] = None,
    latency: Optional[Range] = None,
    brake: Optional[Range] = None,
    after: After = "hold",
    retract_speed: Optional[Range] = None,
    params: ParamsArg = None,
    axes: Optional[Mapping[str, Range]] = None,
    contact: ContactLaw = "bilateral",
    t_end: Optional[Quantity] = None,
    rtol: float = 1e-6,
    random: int = 0,
    seed: int = 1,
    threads: int = 0,
    raise_on_failure: bool = True,
    robot_mass: Optional[Range] = None,
    drive_force: Optional[Range] = None,
    contact_law: Optional[TissueLaw] = None,
) -> Dict[str, np.ndarray]:
    """Grid / Monte Carlo sweep on all cores (`hrimpact sweep`), GIL released, Ctrl-C
    stops it (KeyboardInterrupt). t_end [s] for every row; None: each row its settled
    window.

    decel: depth [m] and decel [m/s^2] ranges; reactive: speed [m/s], detect_force [N],
    brake [m/s^2] (required), latency [s], retract_speed [m/s] ranges. Columns of the
    CLI's CSV: index (uint64), the axes and metrics (float64, SI), switches/steps/
    rhs_evals (int64), status (str); reactive: t_detect [s] (NaN: not detected),
    stop_depth [m]; valid (float64: 1 the run can carry a verdict, 0 not, NaN failed);
    in_domain (float64: 1 inside the validated domain, 0 outside, NaN failed).
    """

def assess(
    model: Model,
    *,
    region: str,
    area: Optional[Quantity] = None,
    site: str = "",
    params: ParamsArg = None,
    t_end: Optional[Quantity] = None,
    iso_data: Optional[PathArg] = None,
    allow_other_region: bool = False,
    **motion: Unpack[MotionKwargs],
) -> Dict[str, Any]:
    """ISO/TS 15066 verdict of one impact (`hrimpact assess --json`), any motion.

    The motion keywords of simulate(); area [cm^2], t_end [s] (None: settled window).
    Keys: verdict ('PASS' | 'FAIL' | 'INVALID'), reasons, criteria (value, limit, margin
    [%], pass, informative, source), governing, warnings, metrics, ...
    Raises InputError or SimulationError.
    """

def limit(
    model: Model,
    *,
    region: str,
    area: Optional[Quantity] = None,
    site: str = "",
    max_depth: Optional[Quantity] = None,
    max_speed: Optional[Quantity] = None,
    min_speed: Optional[Quantity] = None,
    params: ParamsArg = None,
    t_end: Optional[Quantity] = None,
    iso_data: Optional[PathArg] = None,
    allow_other_region: bool = False,
    **motion: Unpack[LimitMotionKwargs],
) -> Dict[str, Any]:
    """Largest stop depth [m] (decel) or contact speed [m/s] (reactive) whose full verdict
    is PASS (`hrimpact limit --json`).

    decel: max_depth [m] or max_speed [m/s] bound the search; reactive: min_speed and
    max_speed [m/s] (None: the validated domain's). t_end None: each candidate its
    settled window. Keys: depth [m], speed [m/s] (every smaller value passes too; None
    when nothing passes), bound, assessment, beyond, simulations, force_limit, ... A
    profile has nothing to search (InputError).
    """

Status = Literal["ok", "first", "late", "non_finite", "bad_start", "wrong_mode",
                 "over_budget", "failed"]

class Tick:
    """The result of one tick (docs/model.md §10), at the tick's time t_k."""
    t: float  # [s]
    s: float  # robot position [m]
    force: float  # F(t_k) [N]
    render_force: float  # min(force_max, max(0, haptic_scale F)) [N]
    peak_force: float  # max F inside the tick [N]
    x: float  # tissue compression [m]
    disp: float  # impact point displacement [m]
    vel: float  # its velocity [m/s]
    phi1: float  # PMLA elbow / human shoulder angle [rad]
    omega1: float  # [rad/s]
    phi2: float  # human elbow angle [rad]
    omega2: float  # [rad/s]
    mode1: int  # 0 stick, +1/-1 slip
    mode2: int
    steps: int
    events_truncated: bool
    @property
    def events(self) -> List[Dict[str, Any]]: """{'t' [s], 'kind', 'joint'} in the tick."""
    @property
    def status(self) -> Status:
        """'ok'/'first'; refused (state unchanged): 'late', 'non_finite', 'bad_start',
        'wrong_mode'; 'over_budget'; 'failed' (see sim_status; reset() to continue)."""
    @property
    def sim_status(self) -> str: ...

class RealtimeSession:
    """One model driven tick by tick (`hrimpact rt`); not thread-safe."""
    def __init__(
        self,
        model: Model,
        *,
        params: ParamsArg = None,
        haptic_scale: float = 1.0,
        force_max: Optional[Quantity] = None,
        rtol: float = 1e-8,
        max_steps_per_tick: int = 2000,
        **motion: Unpack[MotionKwargs],
    ) -> None:
        """haptic_scale in (0, 1], force_max [N] (None: no limit); contact as simulate()'s
        (default "bilateral"); motion (default None: step() only) and its arguments, as
        simulate()'s: the built-in motion of advance_to()."""
    def step(self, t: float, s: float, v: float) -> Tick:
        """Driven tick: robot at t [s], s [m], v [m/s]."""
    def advance_to(self, t: float) -> Tick:
        """Built-in motion advanced to t [s]."""
    def reset(self) -> None: ...
    @property
    def time(self) -> float: """Latest tick's t [s] (NaN before the first)."""
    @property
    def model(self) -> str: ...
    def get_state(self) -> bytes: ...
    def set_state(self, state: bytes) -> bool: ...

class Experiment:
    name: str
    file: str
    subject: str
    onset: int
    dt: float  # [s]
    @property
    def depth(self) -> float: """[m]"""
    @property
    def decel(self) -> float: """[m/s^2]"""
    @property
    def t(self) -> np.ndarray: """Aligned time [s], a read-only view (no copy)."""
    @property
    def channels(self) -> Dict[str, np.ndarray]:
        """force [N], omega [rad/s], vel [m/s], disp [m] that are present (views)."""

class Campaign:
    dir: str
    synthetic: bool
    @staticmethod
    def load(dir: PathArg, *, filter_hz: float = 0.0, onset_threshold: float = 0.0,
             zero_baseline: bool = True) -> "Campaign": ...
    @property
    def model(self) -> str: ...
    @property
    def experiments(self) -> List[Experiment]: ...
    @property
    def names(self) -> List[str]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, name: str) -> Experiment: ...

class Identifiability:
    """Local identifiability from the Jacobian of the residuals at the optimum."""
    class Combination:
        params: List[str]
        direction: List[float]
        singular_value: float
    class Pair:
        a: str
        b: str
        r: float
    class Determined:
        name: str
        unit: str
        value: float
        ci_low: float
        ci_high: float
    names: List[str]
    log_space: bool
    value: List[float]
    unit: List[str]
    at_bound: List[bool]
    sensitivity: List[float]
    singular_values: List[float]
    correlation: List[List[float]]
    unidentifiable: List[Combination]
    correlated: List[Pair]
    flagged: List[str]
    weak: List[str]
    identifiable: List[str]
    std_error: List[float]
    ci_low: List[float]
    ci_high: List[float]
    residual_sigma: float
    combinations: List[Determined]
    note: str
    def summary(self) -> List[str]:
        """The report as text lines, as `hrimpact fit` prints it."""

class FitSummary:
    """The outcome of fit() (read-only attributes)."""
    params: Dict[str, float]
    model: str
    estimates: List[Dict[str, Any]]
    method: str
    criterion: str
    criterion_start: float
    criterion_value: float
    iterations: int
    evaluations: int
    simulations: int
    seconds: float
    converged: bool
    termination: Literal["convergence", "no_convergence", "failure"]
    message: str
    train: List[str]
    time_shifts: List[float]  # [s]
    identifiability: Identifiability
    def brief_report(self) -> str:
        """One line: method, criterion start -> final, costs, termination."""
    def full_report(self, budget: str = "max_evals") -> str:
        """The text `hrimpact fit` prints (`budget` names the knob that raises the budget)."""
    def save(self, path: PathArg) -> None:
        """Writes the fitted parameter file (TOML), atomically."""

def fit(
    campaign: Campaign,
    *,
    train: Union[str, Sequence[str]],
    fit: Optional[Sequence[str]] = None,
    start: ParamsArg = None,
    bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
    method: Literal["robust", "fminsearch", "sbplx", "mlsl"] = "robust",
    criterion: Literal["normalized", "paper"] = "normalized",
    weights: Optional[Sequence[float]] = None,
    log_space: bool = True,
    contact: ContactLaw = "bilateral",
    max_evals: int = 0,
    seed: int = 1,
    threads: int = 0,
    identifiability: bool = True,
) -> FitSummary: ...

class ValidationRow:
    name: str
    train: bool
    depth: float  # [m]
    decel: float  # [m/s^2]
    peak_force_meas: float  # [N]
    peak_force_model: float  # [N]
    err_peak_force_pct: float
    has_vel: bool
    vel_channel: str
    peak_vel_meas: float
    peak_vel_model: float
    err_peak_vel_pct: float
    has_disp: bool
    max_disp_meas: float  # [m]
    max_disp_model: float  # [m]
    err_max_disp_pct: float
    rmse: Dict[str, float]
    failure: str

class ValidationStats:
    """Mean and max |error| [%] of a group (NaN when no experiment has the channel)."""
    count: int
    count_vel: int
    count_disp: int
    mean_force: float
    max_force: float
    mean_vel: float
    max_vel: float
    mean_disp: float
    max_disp: float

class ValidationReport:
    rows: List[ValidationRow]
    held_out: ValidationStats
    train: ValidationStats
    all: ValidationStats
    failed: int

def validate(campaign: Campaign, params: ParamsArg, *,
             train: Optional[Union[str, Sequence[str]]] = None,
             contact: ContactLaw = "bilateral") -> ValidationReport: ...
