"""Materials in physical units and their non-dimensional numbers.

For an impact speed u (m/s) and the projectile's density rho_ref (kg/m3):
rho0* = rho / rho_ref and Ca = rho u^2 / K (paper eq. 6); c* = Ca^-1/2,
impedance Z* = rho0* c* (PHYSICS.md, "Scales").
"""

from dataclasses import dataclass

from .errors import ConfigError


@dataclass(frozen=True)
class Material:
    key: str
    label: str
    density: float  # kg/m3
    bulk_modulus: float  # GPa
    source: str

    def cauchy(self, impact_speed_kms):
        """Ca = rho u^2 / K (eq. 6) at the given impact speed in km/s."""
        if not impact_speed_kms > 0:
            raise ConfigError(f"impact speed must be > 0 km/s, got {impact_speed_kms}")
        u = impact_speed_kms * 1e3
        return self.density * u * u / (self.bulk_modulus * 1e9)

    def nondim(self, impact_speed_kms, reference_density):
        """(rho0*, Ca) of this material for the given impact speed (km/s) and
        reference density (kg/m3, the projectile's)."""
        if not reference_density > 0:
            raise ConfigError(f"reference density must be > 0 kg/m3, got {reference_density}")
        return self.density / reference_density, self.cauchy(impact_speed_kms)


def _paper(key, label, density, ca):
    # The paper (Table 3) gives density and Ca at 10 km/s; K follows from eq. 6.
    return Material(key, label, density, density * 1e8 / ca / 1e9,
                    f"paper Table 3: {density:,} kg/m3, Ca = {ca} at 10 km/s")


MATERIALS = {
    m.key: m
    for m in (
        # Aluminium: the paper quotes K = 73 GPa directly (Ca = 3.70).
        Material("aluminium", "Aluminium 2045-T4", 2700.0, 73.0,
                 "paper, Mathematical model: 2,700 kg/m3, K = 73 GPa"),
        _paper("glass_epoxy", "Glass-filled epoxy (35%)", 1900.0, 7.6),
        _paper("carbon_epoxy", "Carbon epoxy (61%)", 1900.0, 1.1),
        _paper("steel", "Steel AISI 1045", 8000.0, 3.9),
        # Common shield materials; isothermal bulk moduli at room temperature:
        # Ti-6Al-4V: ASM Aerospace Specification Metals datasheet, 4,430 kg/m3;
        # K = E/(3(1-2nu)) with E = 113.8 GPa, nu = 0.342 -> 120 GPa.
        Material("titanium", "Titanium Ti-6Al-4V", 4430.0, 120.0,
                 "ASM datasheet: E = 113.8 GPa, nu = 0.342"),
        # Copper (pure, annealed): Kaye & Laby, Tables of Physical and Chemical
        # Constants, 2.2.2: 8,960 kg/m3, K = 137 GPa.
        Material("copper", "Copper", 8960.0, 137.0, "Kaye & Laby 2.2.2"),
        # PMMA: Kaye & Laby 2.2.2 (polymers): 1,190 kg/m3, K = 5.1 GPa
        # (E = 3.0 GPa, nu = 0.40).
        Material("pmma", "PMMA (acrylic)", 1190.0, 5.1, "Kaye & Laby 2.2.2"),
        # Tungsten: Kaye & Laby 2.2.2: 19,300 kg/m3, K = 311 GPa.
        Material("tungsten", "Tungsten", 19300.0, 311.0, "Kaye & Laby 2.2.2"),
    )
}


def material(key):
    """The library entry named ``key``; a ConfigError listing the names if unknown."""
    try:
        return MATERIALS[key]
    except (KeyError, TypeError):
        raise ConfigError(f"unknown material {key!r}; known: {', '.join(MATERIALS)}") from None
