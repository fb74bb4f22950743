from typing import Any, Dict, Optional, Sequence

def mass(urdf: str, *, tip: str, q: Sequence[float], direction: Sequence[float],
         offset: Sequence[float] = (0.0, 0.0, 0.0), payload: float = 0.0,
         region: str = "lower-arm", site: str = "",
         area: Optional[float] = None) -> Dict[str, Any]:
    """m_u [kg] at the contact point (tip link + offset [m]) in `direction`, at q (file
    order, rad or m), ISO's M/2 + m_L beside it and the permissible speeds [m/s]."""

def map(urdf: str, *, tip: str, seed: Sequence[float], lower: Sequence[float],
        upper: Sequence[float], steps: Sequence[int], direction: Sequence[float],
        offset: Sequence[float] = (0.0, 0.0, 0.0), payload: float = 0.0,
        keep_orientation: bool = True, region: str = "lower-arm", site: str = "",
        area: Optional[float] = None, threads: int = 0, model: Optional[str] = None,
        **limit_args: Any) -> Any:
    """x, y, z [m], reachable, effective_mass [kg], iso_speed [m/s] per grid point (with
    model and limit()'s motion arguments also model_speed [m/s] and model_bound): a
    pandas DataFrame (a dict of numpy arrays without pandas)."""
