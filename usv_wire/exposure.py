"""Which addresses stay on this machine, and the one warning for those that do not.

Every socket a process of ours opens by itself is on loopback. An address the user gives that
reaches beyond the machine is honoured (a receiver on the boat's LAN is a real need), with a
warning that says what is exposed.
"""

from __future__ import annotations

import ipaddress
import logging

log = logging.getLogger(__name__)

LOOPBACK_NAMES = frozenset({"localhost", "ip6-localhost", "ip6-loopback"})


def is_loopback(host: str) -> bool:
    """True for 127.0.0.0/8, ::1 and the loopback names; False for everything else, including
    the wildcard addresses ("", 0.0.0.0, ::) that mean every interface."""
    host = host.strip().strip("[]").lower()
    if host in LOOPBACK_NAMES:
        return True
    try:
        return ipaddress.ip_address(host.split("%")[0]).is_loopback
    except ValueError:
        return False


def url_host(url: str) -> str | None:
    """The host of a pymavlink URL (``udpin:H:P``, ``tcp:H:P``, ...); None for a serial device
    or a file, which reach no network."""
    scheme, sep, rest = url.partition(":")
    if not sep or scheme not in ("udp", "udpin", "udpout", "udpbcast", "tcp", "tcpin"):
        return None
    host, _, _port = rest.rpartition(":")
    return host


def zenoh_locator_host(locator: str) -> str | None:
    """The host of a Zenoh locator (``tcp/127.0.0.1:7447``, ``tls/[::1]:7447#iface=lo``)."""
    proto, sep, rest = locator.partition("/")
    if not sep or proto in ("unixsock-stream", "unixpipe", "vsock", "serial"):
        return None
    address = rest.split("#")[0].split("?")[0]
    host, _, _port = address.rpartition(":")
    return host


def warn_if_exposed(what: str, host: str | None) -> bool:
    """Log a warning when ``host`` reaches beyond this machine; returns whether it does."""
    if host is None or is_loopback(host):
        return False
    log.warning(
        "%s reaches beyond this machine (%s): anyone who can reach it can talk to it",
        what,
        host or "every interface",
    )
    return True
