"""The autopilot's picture for a viewer (``usv/{mmsi}/picture``): what it sees and what it makes
of it, in one message a page attaching at any time can draw from.

Pure: built from the core's tracks and planner state and the own fix, at the fix's time. The
CPA of each contact is on the own ship's present course and speed over ground, as a chart
plotter or pMarineViewer shows it (the helm judges some encounters on the course it steers for
instead; its decisions say so); whether a contact is risky is the planner's own rule 7 test on
that motion (:meth:`EncounterBook.risky`), and the situation is the one of the encounter the
planner holds with her, if any.
"""

from __future__ import annotations

import math

from autopilot.colregs.contact import Motion, OwnState, contact
from autopilot.colregs.encounters import Encounter, EncounterBook
from autopilot.core import AutopilotCore, OwnFix
from usv_wire.schemas import ContactView, OwnView, Picture


def _book(core: AutopilotCore) -> EncounterBook:
    book = getattr(core.planner, "book", None)
    return book if isinstance(book, EncounterBook) else EncounterBook(core.colav)


def picture(core: AutopilotCore, fix: OwnFix) -> Picture:
    frame, sp = core.frame, core.colav.safe_passing
    north, east = frame.to_local(fix.lat_deg, fix.lon_deg)
    cog = math.radians(fix.course_deg)
    own = OwnState(fix.t_s, north, east, math.radians(fix.heading_deg), cog, fix.speed_m_s)
    motion = Motion(cog, fix.speed_m_s, True)
    book = _book(core)
    in_hand: dict[int, Encounter] = book.active
    contacts = []
    for mmsi, target in sorted(core.targets().items()):
        c = contact(own, motion, target, sp.distance_m, sp.ship_lengths, sp.default_length_m)
        est = c.estimate
        tcpa = max(c.now.tcpa_s, 0.0)
        vn, ve = motion.velocity
        own_at = frame.to_geodetic(north + vn * tcpa, east + ve * tcpa)
        her_at = frame.to_geodetic(est.north_m + est.vn_m_s * tcpa, est.east_m + est.ve_m_s * tcpa)
        lat, lon = frame.to_geodetic(est.north_m, est.east_m)
        (p_nn, p_ne), (_, p_ee) = est.position_cov.tolist()
        encounter = in_hand.get(mmsi)
        contacts.append(
            ContactView(
                mmsi=mmsi,
                lat_deg=lat,
                lon_deg=lon,
                sog_m_s=est.sog_m_s,
                cog_deg=math.degrees(est.cog_rad),
                cov_nn_m2=p_nn,
                cov_ne_m2=p_ne,
                cov_ee_m2=p_ee,
                age_s=core.tracker.tracks[mmsi].age_s(fix.t_s),
                range_m=c.range_m,
                dcpa_m=c.now.dcpa_m,
                tcpa_s=c.now.tcpa_s,
                safe_m=c.safe_m,
                risky=encounter is not None or book.risky(own.ne, motion.velocity, c),
                situation=encounter.situation.label if encounter is not None else None,
                cpa_own_lat_deg=own_at[0],
                cpa_own_lon_deg=own_at[1],
                cpa_lat_deg=her_at[0],
                cpa_lon_deg=her_at[1],
            )
        )
    return Picture(
        t_s=fix.t_s,
        mmsi=core.mmsi,
        mode=core.mode,
        safe_distance_m=sp.distance_m,
        path=[frame.to_geodetic(n, e) for n, e in core.path_ne],
        own=OwnView(fix.lat_deg, fix.lon_deg, fix.heading_deg, fix.course_deg, fix.speed_m_s),
        contacts=contacts,
    )
