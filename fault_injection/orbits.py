"""Per-bit upset rates for a few orbits, each with its source and its assumptions.

A FIT figure is only as good as the upset rate per bit behind it, and that
rate depends on the device technology, the orbit, the shielding and the
solar cycle.  The defaults here are published in-flight measurements,
quoted with the conditions they were measured under.  They are placeholders
until a CREME96 / SPENVIS / OMERE run for the actual device (NG-Ultra or
Kintex-7), orbit and shielding exists; pass that figure to
``stats.summary`` instead.

Not used, on purpose: the NanoXplore NG-Medium/NG-Large datasheet figures
for embedded RAM *with EDAC* (quoted in the project notes as below
2.2e-11 /bit/day in GEO and 2.2e-12 in LEO).  They could not be found in
the stored sources, and even as quoted they are residual error rates of
RAM protected by EDAC and scrubbing, not raw cell upset rates.  The AVF of
a campaign that injects into the raw bits already measures what the
protection does; multiplying it by a post-EDAC rate would count the
protection twice.
"""

from __future__ import annotations

from dataclasses import dataclass

from siftqual.ground.errors import SiftqualError


@dataclass(frozen=True)
class Orbit:
    """A per-bit upset rate and the conditions it holds for."""

    name: str
    upset_rate_per_bit_day: float
    """Raw single-event upsets per bit per day (not after EDAC or scrubbing)."""
    altitude_km: float
    inclination_deg: float | None
    """None where the source does not give it."""
    shielding: str
    solar_condition: str
    device: str
    source: str
    assumptions: str
    """What was not in the source and was assumed or derived here."""


LEO_UPSET_RATE_PER_BIT_DAY = 4.04e-7
# Y. Bentoutou, E.-H. Bensikaddour, "A Review of in-orbit Observations of
# Radiation-Induced Effects in Commercial Memories onboard Alsat-1"
# (abstract at scholarly.org): an 8-year study of the commercial SRAMs of
# the OBC386 on-board computer; "the typical SEU rate at Alsat-1's orbit is
# 4.04 x 10^-7 SEU/bit/day".  An earlier paper on the same satellite
# (Bentoutou, Djaifri, IEEE NSS 2008, doi 10.1109/NSSMIC.2008.4774882)
# gives "one error bit in one million bits per day" (1e-6) over its shorter
# period.  Orbit: AlSAT-1, 700 km sun-synchronous, 98 deg (SpaceNews launch
# report; Wikipedia), launched Nov 2002, deactivated Aug 2010.

GEO_UPSET_RATE_PER_BIT_DAY = 5.12e-8
# Wei Xinrong et al., "Research on Detection of SEU Rates of XQR2V3000 FPGA
# in Orbit", Journal of Astronautics 40(6):719-724, 2019,
# doi 10.3873/j.issn.1000-1328.2019.06.013 (abstract): configuration-memory
# upsets of a Xilinx XQR2V3000 (SRAM FPGA) measured on an IGSO satellite
# (geosynchronous altitude) in the quiet solar periods of 2016, 6 mm
# equivalent aluminium shielding: 0.491 upsets/(device day).  Per bit here:
# 0.491 / 9,589,408 bits, the XC2V3000 configuration image size in U-Boot's
# include/virtex2.h.  The image holds a little more than the configuration
# cells, so this per-bit figure is a little low.  The division is ours.

GEO_CREME96_UPSET_RATE_PER_BIT_DAY = 3.03e-7
# The same paper: the measured IGSO rate was "about 16.9 % of the prediction
# ... based on the CREME96 model", so the CREME96 prediction was about
# 0.491 / 0.169 = 2.91 upsets/(device day), 3.03e-7 per bit.  Derived here,
# not quoted; the pessimistic choice when a bound, not a typical value, is
# wanted.

LEO = Orbit(
    name="leo",
    upset_rate_per_bit_day=LEO_UPSET_RATE_PER_BIT_DAY,
    altitude_km=700.0,
    inclination_deg=98.0,
    shielding="not stated in the stored source (a microsatellite's on-board computer enclosure)",
    solar_condition="average over 2002-2010: declining phase of cycle 23 and its 2008-09 minimum",
    device="commercial SRAM chips of the Alsat-1 OBC386 (not FPGA cells)",
    source="Bentoutou & Bensikaddour, in-orbit SEU review of Alsat-1 memories (4.04e-7 /bit/day)",
    assumptions=(
        "an SRAM chip's cell stands in for an FPGA BRAM/flip-flop cell; the shielding is unknown; "
        "the South Atlantic Anomaly dominates LEO upsets, so other inclinations differ"
    ),
)
"""Sun-synchronous LEO, measured on commercial SRAM (default for LEO)."""

GEO = Orbit(
    name="geo",
    upset_rate_per_bit_day=GEO_UPSET_RATE_PER_BIT_DAY,
    altitude_km=35786.0,
    inclination_deg=None,
    shielding="6 mm equivalent aluminium",
    solar_condition="quiet periods of solar activity in 2016 (declining phase of cycle 24)",
    device="Xilinx XQR2V3000 configuration memory (SRAM FPGA cells)",
    source="Wei et al., J. Astronautics 40(6) 2019 (0.491 upsets/device/day in IGSO)",
    assumptions=(
        "IGSO (inclined geosynchronous) taken for GEO: same altitude, where geomagnetic shielding "
        "is negligible, so inclination matters little; inclination not in the abstract; per-bit "
        "figure divides by the XC2V3000 image size; during the 6 Sep 2017 flare the same paper "
        "saw about 10x (5 upsets/device/day)"
    ),
)
"""Geosynchronous altitude, measured on SRAM-FPGA configuration cells (default for GEO)."""

GEO_CREME96 = Orbit(
    name="geo-creme96",
    upset_rate_per_bit_day=GEO_CREME96_UPSET_RATE_PER_BIT_DAY,
    altitude_km=35786.0,
    inclination_deg=None,
    shielding="6 mm equivalent aluminium",
    solar_condition="as modelled by CREME96 in the source (model options not in the abstract)",
    device="Xilinx XQR2V3000 configuration memory (SRAM FPGA cells)",
    source="Wei et al., J. Astronautics 40(6) 2019 (measured = 16.9 % of the CREME96 prediction)",
    assumptions="prediction back-computed from the measured rate and the quoted 16.9 % ratio",
)
"""The CREME96 prediction behind :data:`GEO`, about 6x higher (a pessimistic GEO rate)."""

ORBITS: dict[str, Orbit] = {o.name: o for o in (LEO, GEO, GEO_CREME96)}
"""The orbits above by name."""


def orbit(name: str) -> Orbit:
    """The :class:`Orbit` called ``name``; a :class:`SiftqualError` names the known ones."""
    try:
        return ORBITS[name]
    except KeyError:
        raise SiftqualError(f"unknown orbit {name!r} (known: {', '.join(ORBITS)})") from None
