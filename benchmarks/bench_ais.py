"""Sentences per second through the gateway's decode + publish (a real Zenoh session, one core),
beside pyais's bare ``decode`` of the same sentences in the same run (the practical limit)."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

from pyais import decode

from ais_gateway.gateway import Gateway
from usv_sitl.processes import free_port
from usv_wire.session import ZenohOptions

AIS_DATA = Path(__file__).resolve().parent.parent / "tests" / "data" / "ais"
REPEAT = 40


def sentences() -> list[str]:
    """The single-sentence AIS lines of the real recordings that pyais decodes without error."""
    out = []
    for name in ("pyais_nmea_data_sample.txt", "gpsd_ais-nmea.log"):
        for line in (AIS_DATA / name).read_text(errors="replace").splitlines():
            if line.startswith("!AIVDM,1,1,"):
                try:
                    decode(line)
                except Exception:
                    continue
                out.append(line)
    return out


def best_of(repeats: int, run: Callable[[], None]) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - start)
    return best


def measure(repeat: int = REPEAT) -> dict[str, float]:
    """Sentences per second of pyais's bare decode and of the gateway, best of 3."""
    lines = sentences() * repeat
    n = len(lines)

    def bare() -> None:
        for line in lines:
            decode(line)

    endpoint = f"tcp/127.0.0.1:{free_port()}"
    with ZenohOptions(listen=(endpoint,)).open() as session:
        gateway = Gateway("bench", session, status_period_s=1e12)

        def ours() -> None:
            for i, line in enumerate(lines):
                gateway.line(line, float(i))

        bare_s = best_of(3, bare)
        ours_s = best_of(3, ours)
    return {
        "sentences_per_s": n / ours_s,
        "pyais_sentences_per_s": n / bare_s,
        "sentences": n,
        "published": gateway.published,
    }


def main() -> None:
    r = measure()
    print(f"ais: {r['sentences']:.0f} real single-sentence reports, best of 3, one core")
    print(f"  {'':44s}{'sentences/s':>14s}")
    print(f"  {'pyais.decode alone (baseline)':44s}{r['pyais_sentences_per_s']:14,.0f}")
    print(f"  {'gateway: checksum, decode, validate, publish':44s}{r['sentences_per_s']:14,.0f}")
    print(f"  ratio to the bare decode: {r['sentences_per_s'] / r['pyais_sentences_per_s']:.2f}")
    print(f"  published {r['published']:,.0f} Zenoh samples (ais/nmea + positions + statics)")


if __name__ == "__main__":
    main()
