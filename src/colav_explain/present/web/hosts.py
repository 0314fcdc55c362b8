"""A Host-header allowlist, against DNS rebinding: a page on ``evil.example`` resolved to 127.0.0.1 is refused.

A browser sends the name it resolved in ``Host:``; only loopback names, the bound address and the
names given with ``serve --allow-host`` are answered (400 otherwise, before any handler runs).
"""

from __future__ import annotations

from collections.abc import Iterable

from starlette.datastructures import Headers
from starlette.types import ASGIApp, Receive, Scope, Send

from colav_explain.errors import Problem
from colav_explain.present.web.middleware import problem_dicts, send_json

LOOPBACK_HOSTS = frozenset({"127.0.0.1", "localhost", "::1"})
"""Names that always reach this machine only."""


def host_name(header: str) -> str:
    """The host part of a ``Host`` header, lower case, without port or IPv6 brackets (``[::1]:80`` → ``::1``)."""
    header = header.strip().lower()
    if header.startswith("["):
        return header[1:header.find("]")] if "]" in header else ""
    return header.rsplit(":", 1)[0] if header.count(":") == 1 else header


def allowed_hosts(bound_host: str, extra: Iterable[str] = ()) -> frozenset[str]:
    """Loopback names, the address the server is bound to (unless a wildcard) and ``extra`` names."""
    names = {host_name(h) if h.startswith("[") else h.lower() for h in (bound_host, *extra)}
    return LOOPBACK_HOSTS | (names - {"0.0.0.0", "::", ""})


class HostAllowlistMiddleware:
    """Answer 400 to a request whose ``Host`` header names a host not in ``allowed``."""

    def __init__(self, app: ASGIApp, allowed: Iterable[str]) -> None:
        self.app = app
        self.allowed = frozenset(allowed)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Check the Host header of HTTP requests, then pass them on."""
        if scope["type"] == "http":
            header = Headers(scope=scope).get("host", "")
            if host_name(header) not in self.allowed:
                shown = header[:60]
                problem = Problem("<request>", "Host", f"host {shown!r} is not served here; expected one of "
                                                       f"{', '.join(sorted(self.allowed))}")
                await send_json(send, 400, {"detail": "Host header refused (DNS rebinding protection)",
                                            "problems": problem_dicts([problem])})
                return
        await self.app(scope, receive, send)
