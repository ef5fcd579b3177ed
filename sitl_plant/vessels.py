"""Default hulls, with where every number comes from.

USV: the Telemetron parameters of NTNU's COLAV simulator (``TelemetronParams``: rigid-body mass
matrix diag(3980 kg, 3980 kg, 19703 kg m^2), linear damping diag(50, 200, 1281), quadratic damping
diag(135, 2000, 0), cubic yaw damping 3224, surge force limits -6550 / 13100 N, sway force limits
+-645 N at the rudder lever l_r = 4 m, r_max = 15 deg/s; L = 8 m, B = 3 m). Mapping onto eq. 1:

* ``m11 = m22 = 3980``, ``m33 = 19703`` (the source models no added mass);
* ``d_u = 50, d_|u|u = 135, d_v = 200, d_|v|v = 2000, d_r = 1281``;
* eq. 1 has quadratic, not cubic, yaw damping: ``d_|r|r`` is the least-squares fit of
  ``3224 r^3`` by ``d |r| r`` over ``[0, r_max]``: ``d = 3224 * 5/6 * r_max = 703``;
* yaw moment limit ``645 N * 4 m = 2580 N m``;
* the published ahead limit of 13.1 kN gives only ``(-50 + sqrt(50^2 + 4*135*13100)) / 270 =
  9.7 m/s`` with these damping terms, below the source's own ``U_max = 15 m/s``. We raise it to
  24 kN: the root of ``50 u + 135 u^2 = 24000`` is 13.15 m/s (25.6 kn), what a 8-10 m patrol
  USV with two outboards makes. Astern limit as published.

Traffic ship: the same hull Froude-scaled by ``lambda = 10`` (an 80 m coaster). Masses scale with
``lambda^3``, yaw inertia ``lambda^5``, linear damping ``lambda^2.5`` (force per speed), quadratic
damping ``lambda^2``, linear yaw damping ``lambda^4.5``, quadratic yaw damping ``lambda^5``, moments
``lambda^4``, times ``lambda^0.5``. Propulsion is not scaled (it would give 42 m/s): the ahead
force is set for an 8.5 m/s (16.5 kn) service speed, ``15811*8.5 + 13500*8.5^2 = 1.11 MN``. The
ship turns at most 1 deg/s, the rate of turn a laden coaster's master would use.
"""

from __future__ import annotations

import math
from dataclasses import replace

from sitl_plant.dynamics import VesselParams

_CUBIC_YAW = 3224.0
_R_MAX = math.radians(15.0)

TELEMETRON_USV = VesselParams(
    name="telemetron-usv",
    length_m=8.0,
    beam_m=3.0,
    m11=3980.0,
    m22=3980.0,
    m33=19703.0,
    d_u=50.0,
    d_uu=135.0,
    d_v=200.0,
    d_vv=2000.0,
    d_r=1281.0,
    d_rr=round(_CUBIC_YAW * 5.0 / 6.0 * _R_MAX),
    tau_u_max=24000.0,
    tau_u_min=-6550.0,
    tau_r_max=645.0 * 4.0,
    tau_u_rate=12000.0,  # full ahead from idle in 2 s
    tau_r_rate=2580.0,  # full yaw moment either way in 1 s
    max_turn_rate_deg_s=15.0,
    max_speed_m_s=13.0,
)


def froude_scaled(base: VesselParams, lam: float, name: str) -> VesselParams:
    """``base`` scaled geometrically by ``lam`` with Froude similarity (same g, same water)."""
    return VesselParams(
        name=name,
        length_m=base.length_m * lam,
        beam_m=base.beam_m * lam,
        m11=base.m11 * lam**3,
        m22=base.m22 * lam**3,
        m33=base.m33 * lam**5,
        d_u=base.d_u * lam**2.5,
        d_uu=base.d_uu * lam**2,
        d_v=base.d_v * lam**2.5,
        d_vv=base.d_vv * lam**2,
        d_r=base.d_r * lam**4.5,
        d_rr=base.d_rr * lam**5,
        tau_u_max=base.tau_u_max * lam**3,
        tau_u_min=base.tau_u_min * lam**3,
        tau_r_max=base.tau_r_max * lam**4,
        tau_u_rate=base.tau_u_rate * lam**2.5,
        tau_r_rate=base.tau_r_rate * lam**3.5,
        max_turn_rate_deg_s=base.max_turn_rate_deg_s / math.sqrt(lam),
        max_speed_m_s=base.max_speed_m_s * math.sqrt(lam),
    )


def _coaster() -> VesselParams:
    scaled = froude_scaled(TELEMETRON_USV, 10.0, "coaster-80m")
    service_speed = 8.5
    ahead = scaled.surge_force_for(service_speed)
    return replace(
        scaled,
        tau_u_max=ahead,
        tau_u_min=-0.5 * ahead,
        tau_u_rate=ahead / 20.0,  # engine from idle to full in 20 s
        tau_r_rate=scaled.tau_r_max / 10.0,  # rudder hard over in about 10 s
        max_turn_rate_deg_s=1.0,
        max_speed_m_s=service_speed,
    )


TRAFFIC_SHIP = _coaster()

HULLS: dict[str, VesselParams] = {p.name: p for p in (TELEMETRON_USV, TRAFFIC_SHIP)}
