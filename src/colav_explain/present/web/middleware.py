"""Plain ASGI middleware: a request-body size limit (413 before any handler runs) and a crash guard.

The crash guard turns an unexpected exception into a 500 JSON answer and logs it, without letting it
reach the ASGI server, so the connection stays usable and the server keeps serving.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Iterable
from typing import Any

from starlette.datastructures import Headers
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from colav_explain.errors import Problem

_log = logging.getLogger("colav_explain.web")


async def send_json(send: Send, status: int, document: dict[str, Any]) -> None:
    """Send a whole JSON response (status, content type, length, body)."""
    body = json.dumps(document).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]})
    await send({"type": "http.response.body", "body": body})


def problem_dicts(problems: Iterable[Problem]) -> list[dict[str, str]]:
    """Problems as JSON: where (source, key path), what, and the line the CLI would print."""
    return [{"source": p.source, "key_path": p.key_path, "message": p.message, "text": str(p)} for p in problems]


async def _too_large(send: Send, max_bytes: int) -> None:
    problem = Problem("<request>", "", f"expected a body of at most {max_bytes} bytes")
    await send_json(send, 413, {"detail": f"request body larger than {max_bytes} bytes",
                                 "problems": problem_dicts([problem])})


class BodyLimitMiddleware:
    """Read at most ``max_bytes`` of body (declared or streamed), then hand the buffered body to the app."""

    def __init__(self, app: ASGIApp, max_bytes: int) -> None:
        self.app = app
        self.max_bytes = max_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Pass non-body requests through; buffer a bounded body and replay it to the app."""
        if scope["type"] != "http" or scope["method"] in ("GET", "HEAD", "OPTIONS"):
            await self.app(scope, receive, send)
            return
        declared = Headers(scope=scope).get("content-length")
        if declared is not None and (not declared.isdigit() or int(declared) > self.max_bytes):
            await _too_large(send, self.max_bytes)
            return
        body = bytearray()
        while True:
            message = await receive()
            if message["type"] == "http.disconnect":
                return
            body += message.get("body", b"")
            if len(body) > self.max_bytes:
                await _too_large(send, self.max_bytes)
                return
            if not message.get("more_body", False):
                break
        buffered: list[Message] = [{"type": "http.request", "body": bytes(body), "more_body": False}]

        async def replay() -> Message:
            return buffered.pop() if buffered else await receive()

        await self.app(scope, replay, send)


class CrashGuardMiddleware:
    """Answer 500 with a JSON body when the app raises before responding; log the traceback."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Run the app; an exception before the response started becomes a 500 answer."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        started = False

        async def tracking_send(message: Message) -> None:
            nonlocal started
            started = started or message["type"] == "http.response.start"
            await send(message)

        try:
            await self.app(scope, receive, tracking_send)
        except Exception as exc:
            _log.exception("internal error in %s %s", scope["method"], scope["path"])
            if started:
                raise
            await send_json(send, 500, {"detail": f"internal error: {type(exc).__name__}", "problems": []})
