"""The :class:`DriveCycle` component: a speed schedule v(t), SI units inside.

A drive cycle is a sampled speed trace (time in s, speed in m/s) and an optional road
grade (rise over run, dimensionless) at the same samples. Distance is the trapezoidal
integral of speed, which is what the published cycle statistics use.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from toroidal.columns import columns
from toroidal.columns import unit as _unit
from toroidal.display import ResultDisplay
from toroidal.errors import InputError, ValidityWarning, check_positive

__all__ = ["CycleStatistics", "DriveCycle"]

#: Relative tolerance on the time steps for a cycle to count as uniformly sampled. [-]
UNIFORM_STEP_RTOL = 1e-9


@dataclass(frozen=True)
class CycleStatistics:
    """Summary statistics of a drive cycle (SI units).

    Attributes
    ----------
    name : str
        Cycle name.
    n_samples : int
        Number of speed samples. [-]
    duration : float
        Last minus first sample time. [s]
    distance : float
        Trapezoidal integral of speed over time. [m]
    mean_speed : float
        Distance divided by duration, idle included. [m/s]
    max_speed : float
        Largest sampled speed. [m/s]
    """

    name: str
    n_samples: int
    duration: float
    distance: float
    mean_speed: float
    max_speed: float


def _frozen(values, field_name: str) -> np.ndarray:
    try:
        arr = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise InputError(field_name, values, "a 1-D sequence of numbers") from None
    if arr.ndim != 1:
        raise InputError(field_name, f"array of shape {arr.shape}", "a 1-D sequence of numbers")
    arr.setflags(write=False)
    return arr


#: Plausible limits of a road-vehicle speed schedule (the shipped regulatory cycles reach
#: 36.6 m/s and 3.8 m/s^2 (US06) and 41.7 m/s (Artemis motorway 150)); a cycle beyond
#: them is used with a ValidityWarning: the vehicle model is not checked there.
PLAUSIBLE_MAX_SPEED = 70.0  # [m/s] 252 km/h
PLAUSIBLE_MAX_ACCELERATION = 10.0  # [m/s^2] about 1 g, the tyre-road limit
PLAUSIBLE_MAX_GRADE = 0.3  # [-] 30 %, steeper than public roads


def _warn_if_implausible(cycle) -> None:
    accel = np.abs(np.diff(cycle.speed) / np.diff(cycle.time))
    checks = (
        ("speed", float(np.max(cycle.speed)), PLAUSIBLE_MAX_SPEED, "m/s"),
        ("acceleration", float(np.max(accel)), PLAUSIBLE_MAX_ACCELERATION, "m/s^2"),
        ("grade", float(np.max(np.abs(cycle.grade))), PLAUSIBLE_MAX_GRADE, "(-)"),
    )
    for name, value, limit, unit in checks:
        if value > limit:
            warnings.warn(
                f"cycle {cycle.name!r}: {name} reaches {value:.4g} {unit}, beyond the plausible "
                f"{limit:g} {unit} of a road vehicle: computed, but the model is not checked there",
                ValidityWarning,
                stacklevel=4,
            )


@dataclass(frozen=True, eq=False, repr=False)
class DriveCycle(ResultDisplay):
    """A speed schedule sampled at increasing times.

    Parameters
    ----------
    name : str
        Short name of the cycle (for tables and results).
    time : array_like
        Sample times, strictly increasing. [s]
    speed : array_like
        Vehicle speed at each sample, finite and >= 0. [m/s]
    grade : array_like, optional
        Road grade (rise / run) at each sample; zero (flat road) when omitted. [-]
    source : str, optional
        Where the data come from (citation, file, licence).

    Notes
    -----
    The arrays are copied and made read-only, so a cycle can be cached and shared.
    """

    name: str
    time: np.ndarray = field(metadata=_unit("s"))
    speed: np.ndarray = field(metadata=_unit("m/s"))
    grade: np.ndarray | None = field(default=None, metadata=_unit("-"))
    source: str = ""

    def __post_init__(self):
        time = _frozen(self.time, "time")
        speed = _frozen(self.speed, "speed")
        grade = _frozen(np.zeros_like(speed) if self.grade is None else self.grade, "grade")
        if time.size < 2:
            raise InputError("time", f"{time.size} sample(s)", "at least two samples")
        if speed.shape != time.shape:
            raise InputError(
                "speed", f"{speed.size} samples", f"as many samples as time ({time.size})"
            )
        if grade.shape != time.shape:
            raise InputError(
                "grade", f"{grade.size} samples", f"as many samples as time ({time.size})"
            )
        for name, arr in (("time", time), ("speed", speed), ("grade", grade)):
            bad = ~np.isfinite(arr)
            if bad.any():
                i = int(np.argmax(bad))
                raise InputError(f"{name}[{i}]", float(arr[i]), "a finite number")
        if (speed < 0).any():
            i = int(np.argmax(speed < 0))
            raise InputError(f"speed[{i}]", float(speed[i]), "a speed >= 0")
        steps = np.diff(time)
        if (steps <= 0).any():
            i = int(np.argmax(steps <= 0)) + 1
            raise InputError(
                f"time[{i}]", float(time[i]), f"a time > {time[i - 1]:g} (strictly increasing)"
            )
        object.__setattr__(self, "time", time)
        object.__setattr__(self, "speed", speed)
        object.__setattr__(self, "grade", grade)
        _warn_if_implausible(self)

    # -- derived quantities -------------------------------------------------------------
    @property
    def n_samples(self) -> int:
        """Number of samples. [-]"""
        return int(self.time.size)

    @property
    def duration(self) -> float:
        """Last minus first sample time. [s]"""
        return float(self.time[-1] - self.time[0])

    @property
    def distance(self) -> float:
        """Trapezoidal integral of speed. [m]"""
        return float(np.sum(0.5 * (self.speed[1:] + self.speed[:-1]) * np.diff(self.time)))

    @property
    def mean_speed(self) -> float:
        """Distance over duration, idle included. [m/s]"""
        return self.distance / self.duration

    @property
    def max_speed(self) -> float:
        """Largest sampled speed. [m/s]"""
        return float(self.speed.max())

    @property
    def time_step(self) -> float | None:
        """The common sample interval if the cycle is uniformly sampled, else ``None``. [s]"""
        steps = np.diff(self.time)
        if np.allclose(steps, steps[0], rtol=UNIFORM_STEP_RTOL, atol=0.0):
            return float(steps[0])
        return None

    def statistics(self) -> CycleStatistics:
        """Duration, distance, mean and maximum speed (SI units)."""
        return CycleStatistics(
            name=self.name,
            n_samples=self.n_samples,
            duration=self.duration,
            distance=self.distance,
            mean_speed=self.mean_speed,
            max_speed=self.max_speed,
        )

    def to_dataframe(self):
        """The samples as a :class:`pandas.DataFrame` with the columns of the cycle CSV format.

        Columns ``time_s`` [s], ``speed_mps`` [m/s] and ``grade`` [-], so that
        ``cycle.to_dataframe().to_csv(path, index=False)`` writes a file that
        :func:`~toroidal.cycles.read_cycle_csv` reads back.
        """
        import pandas as pd

        return pd.DataFrame(columns(self))  # time_s, speed_mps, grade (toroidal.columns)

    # -- transformations (return new cycles) --------------------------------------------
    def resampled(self, time_step: float) -> DriveCycle:
        """Linear interpolation of speed and grade onto ``t0 + k * time_step``.

        Parameters
        ----------
        time_step : float
            New sample interval, > 0. [s]

        Returns
        -------
        DriveCycle
            Samples at ``t0, t0 + dt, ...`` up to the last one not after the original end
            (a final partial step, if any, is dropped).
        """
        dt = float(check_positive("time_step", time_step))
        n_steps = int(np.floor(self.duration / dt * (1.0 + 1e-12)))
        if n_steps < 1:
            raise InputError(
                "time_step", time_step, f"a step <= the cycle duration ({self.duration:g} s)"
            )
        new_time = self.time[0] + dt * np.arange(n_steps + 1)
        return DriveCycle(
            name=self.name,
            time=new_time,
            speed=np.interp(new_time, self.time, self.speed),
            grade=np.interp(new_time, self.time, self.grade),
            source=self.source
            + (f"; resampled to {dt:g} s" if self.source else f"resampled to {dt:g} s"),
        )

    def followed_by(self, other: DriveCycle, name: str | None = None) -> DriveCycle:
        """This cycle, then ``other`` shifted in time to start where this one ends.

        The first sample of ``other`` is dropped (it coincides with the last sample of this
        cycle), so both must have the same speed there.
        """
        if not np.isclose(other.speed[0], self.speed[-1], rtol=0.0, atol=1e-9):
            raise InputError(
                "other.speed[0]",
                float(other.speed[0]),
                f"the last speed of {self.name!r} ({self.speed[-1]:g} m/s)",
            )
        shift = self.time[-1] - other.time[0]
        return DriveCycle(
            name=name or f"{self.name}+{other.name}",
            time=np.concatenate([self.time, other.time[1:] + shift]),
            speed=np.concatenate([self.speed, other.speed[1:]]),
            grade=np.concatenate([self.grade, other.grade[1:]]),
            source=f"{self.name} followed by {other.name}",
        )
