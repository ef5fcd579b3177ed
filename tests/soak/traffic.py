"""The soak's scenario: the own ship northbound for over an hour among 200 ships in lanes of
their own, most beyond the helm's 8 km detection range, twenty passing 3-7 km abeam (tracked and
weighed by the helm every tick, never a risk), a tenth of them Class B."""

from __future__ import annotations

OWN = 999000001
SHIPS = 200
FIRST_TARGET = 211000001
NEAR = 20  # ships passing 3-7 km abeam; the rest 10-60 km off


def scenario(duration_s: float, ships: int = SHIPS) -> str:
    lines = [
        'name = "soak"',
        f"duration_s = {duration_s:.0f}",
        "seed = 18",
        "datum = { lat_deg = 38.0, lon_deg = 121.0 }",
        "[own_ship]",
        f"mmsi = {OWN}",
        "position_m = [0.0, 0.0]",
        "heading_deg = 0.0",
        "speed_m_s = 5.0",
        f"waypoints_m = [[0.0, 0.0], [{5.0 * duration_s + 5000.0:.0f}, 0.0]]",
    ]
    for i in range(ships):
        side = 1.0 if i % 2 == 0 else -1.0
        lane = i // 2
        if i < NEAR:
            east = side * (3000.0 + 400.0 * lane)  # 3.0 to 6.6 km abeam
        else:
            east = side * (10000.0 + 500.0 * (lane - NEAR // 2))
        northbound = (i // 4) % 2 == 0
        north = -8000.0 + (i * 397.0) % 30000.0 if northbound else 30000.0 - (i * 613.0) % 30000.0
        lines += [
            "[[targets]]",
            f"mmsi = {FIRST_TARGET + i}",
            f"position_m = [{north:.1f}, {east:.1f}]",
            f"heading_deg = {0.0 if northbound else 180.0}",
            f"speed_m_s = {2.0 + (i % 9) * 0.5:.1f}",
            f'ais_class = "{"B" if i % 10 == 9 else "A"}"',
        ]
    return "\n".join(lines) + "\n"
