"""Lubricant parameter sets: a validated dataclass and the article's Table 1 fluid."""

from __future__ import annotations

from dataclasses import dataclass

from toroidal.errors import InputError, check_choice, check_non_negative, check_positive
from toroidal.rheology.shear import bair_winer_shear_stress, limiting_shear_stress
from toroidal.rheology.viscosity import roelands_pressure_viscosity_coefficient, roelands_viscosity

__all__ = ["LUBRICANTS", "TABLE1_FLUID", "Lubricant", "get_lubricant"]


@dataclass(frozen=True)
class Lubricant:
    """Isothermal traction fluid: Roelands viscosity and Bair–Winer limiting shear stress.

    Parameters
    ----------
    name : str
        Identifier.
    viscosity_ambient : float
        :math:`\\eta_0`, viscosity at ambient pressure. [Pa s]
    roelands_index : float
        :math:`Z_1`. [-]
    pressure_viscosity_coefficient : float
        :math:`\\zeta` (or :math:`\\alpha`), used in the film-thickness groups ``G = zeta E'``. [1/Pa]
    limiting_shear_stress_ambient : float
        :math:`\\tau_{L0}`. [Pa]
    limiting_shear_stress_slope : float
        :math:`a` in :math:`\\tau_L = \\tau_{L0} + a p`. [-]
    pole_pressure : float
        Roelands :math:`c_p`. [Pa]
    pole_viscosity : float
        Roelands :math:`\\eta_\\infty`. [Pa s]
    source : str
        Where the numbers come from.
    """

    name: str
    viscosity_ambient: float
    roelands_index: float
    pressure_viscosity_coefficient: float
    limiting_shear_stress_ambient: float
    limiting_shear_stress_slope: float
    pole_pressure: float
    pole_viscosity: float
    source: str = ""

    def __post_init__(self):
        for field in (
            "viscosity_ambient",
            "roelands_index",
            "pressure_viscosity_coefficient",
            "limiting_shear_stress_ambient",
            "pole_pressure",
            "pole_viscosity",
        ):
            check_positive(f"lubricant.{field}", getattr(self, field))
        check_non_negative("lubricant.limiting_shear_stress_slope", self.limiting_shear_stress_slope)
        if self.pole_viscosity >= self.viscosity_ambient:
            raise InputError(
                "lubricant.pole_viscosity",
                self.pole_viscosity,
                f"a value below viscosity_ambient = {self.viscosity_ambient!r} Pa s",
            )

    def viscosity(self, pressure):
        """Roelands viscosity at ``pressure`` [Pa]. [Pa s]"""
        return roelands_viscosity(
            pressure, self.viscosity_ambient, self.pole_viscosity, self.pole_pressure, self.roelands_index
        )

    def limiting_shear_stress(self, pressure):
        """Limiting shear stress at ``pressure`` [Pa]. [Pa]"""
        return limiting_shear_stress(
            pressure, self.limiting_shear_stress_ambient, self.limiting_shear_stress_slope
        )

    def shear_stress(self, shear_rate, pressure):
        """Bair–Winer shear stress at ``shear_rate`` [1/s] and ``pressure`` [Pa]. [Pa]"""
        return bair_winer_shear_stress(
            shear_rate, self.viscosity(pressure), self.limiting_shear_stress(pressure)
        )

    @property
    def roelands_slope(self) -> float:
        """Low-pressure slope of the Roelands law, d ln(eta)/dp at p = 0. [1/Pa]"""
        return float(
            roelands_pressure_viscosity_coefficient(
                self.viscosity_ambient, self.pole_viscosity, self.pole_pressure, self.roelands_index
            )
        )


#: Table 1 of Bottiglione et al. (2013). Temperature not stated (isothermal).
TABLE1_FLUID = Lubricant(
    name="bottiglione2013_table1",
    viscosity_ambient=3.25e-3,
    roelands_index=0.85,
    pressure_viscosity_coefficient=1.71e-8,
    limiting_shear_stress_ambient=0.02e9,
    limiting_shear_stress_slope=0.085,
    pole_pressure=1.96e8,
    pole_viscosity=6.31e-5,
    source="Bottiglione et al., Adv. Tribol. 2013, Table 1, doi:10.1155/2013/918387",
)

LUBRICANTS = {TABLE1_FLUID.name: TABLE1_FLUID, "table1": TABLE1_FLUID}


def get_lubricant(name: str) -> Lubricant:
    """Named lubricant parameter set (``"table1"`` or ``"bottiglione2013_table1"``)."""
    check_choice("lubricant", name, LUBRICANTS)
    return LUBRICANTS[name]

