"""The supervisor interface's server: a FastAPI JSON API plus the static page that uses only that API.

``create_app`` builds the app (tests pass temporary paths); ``serve`` binds a loopback port, prints
the address and runs uvicorn.
"""

from __future__ import annotations

import gzip
import json
import socket
import sys
import threading
from pathlib import Path
from typing import Annotated, Any

import uvicorn
from fastapi import FastAPI, Query, Request
from fastapi import Path as PathParam
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, Response
from fastapi.staticfiles import StaticFiles
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.middleware.gzip import GZipMiddleware
from starlette.routing import Route

from colav_explain.errors import InputError, Problem, ScenarioError
from colav_explain.explain.api import ask_run, explain_run
from colav_explain.explain.characteristics import CHARACTERISTICS
from colav_explain.present.explanation_json import explanation_dict
from colav_explain.present.web import study
from colav_explain.present.web.hosts import LOOPBACK_HOSTS, HostAllowlistMiddleware, allowed_hosts
from colav_explain.present.web.middleware import BodyLimitMiddleware, CrashGuardMiddleware, problem_dicts
from colav_explain.present.web.models import (
    AskRequest,
    DecisionRequest,
    ErrorResponse,
    ExplainRequest,
    QuestionnaireRequest,
    ScenarioUpload,
    SessionRequest,
    TrialRequest,
)
from colav_explain.present.web.palettes import STATIC_DIR, palettes
from colav_explain.present.web.runs import SCENARIO_ID, CachedRun, RunCache
from colav_explain.present.web.store import ConflictError, NotFoundError, Store, default_db_path
from colav_explain.present.web.workers import OverloadError, WorkerPool
from colav_explain.present.words import WORDS
from colav_explain.scenario.library import library_dir

SHUTDOWN_GRACE_S = 5
"""How long requests still running may finish once the server is asked to stop, s."""

DEFAULT_SCENARIO = "trial-1-head-on"
"""The scenario the page opens on."""
MAX_BODY_BYTES = 1_000_000
"""Largest request body accepted (413 beyond)."""
RETRY_AFTER_S = 5
"""Retry-After of a 503 answer (the worker queue is full)."""
_ERROR_TEXT = {400: "Host header refused (DNS rebinding protection)", 404: "unknown scenario or session",
               409: "conflicts with what is stored", 413: "request body too large",
               422: "invalid request, scenario or time (problems with key paths)", 500: "internal error",
               503: "busy: too many runs at once; retry after the Retry-After seconds"}

ScenarioPath = Annotated[str, PathParam(pattern=SCENARIO_ID)]
SessionPath = Annotated[str, PathParam(pattern=r"^[0-9a-f]{32}$")]


def _json(document: Any, status_code: int = 200) -> Response:
    body = json.dumps(document, separators=(",", ":"), allow_nan=False)
    return Response(body, status_code=status_code, media_type="application/json")


def _problems_response(status_code: int, problems: list[Problem] | tuple[Problem, ...], detail: str) -> Response:
    return _json({"detail": detail, "problems": problem_dicts(problems)}, status_code)


def _status_of(exc: InputError) -> int:
    if isinstance(exc, NotFoundError):
        return 404
    if isinstance(exc, ConflictError):
        return 409
    if isinstance(exc, OverloadError):
        return 503
    return 422


def _errors(*codes: int) -> dict[int | str, dict[str, Any]]:
    """The ``responses=`` of an operation: its error statuses (plus 400 and 500, which any can answer)."""
    return {c: {"model": ErrorResponse, "description": _ERROR_TEXT[c]} for c in sorted({400, 500, *codes})}


_RUN_ERRORS = (404, 413, 422, 503)
"""Statuses of a POST that may compute a run."""


def _key_path(loc: tuple[Any, ...]) -> str:
    parts = [p for p in loc if p not in ("body", "path", "query")]
    return "".join(f"[{p}]" if isinstance(p, int) else (f".{p}" if i else str(p)) for i, p in enumerate(parts))


def _install_error_handlers(app: FastAPI) -> None:
    async def on_input_error(_: Request, exc: Exception) -> Response:
        assert isinstance(exc, InputError)
        response = _problems_response(_status_of(exc), exc.problems, str(exc)[:2000])
        if response.status_code == 503:
            response.headers["Retry-After"] = str(RETRY_AFTER_S)
        return response

    async def on_validation_error(_: Request, exc: Exception) -> Response:
        assert isinstance(exc, RequestValidationError)
        problems = [Problem("<request>", _key_path(tuple(e["loc"])), e["msg"]) for e in exc.errors()]
        return _problems_response(422, problems, "invalid request")

    async def on_http_error(request: Request, exc: Exception) -> Response:
        assert isinstance(exc, StarletteHTTPException)
        response = _problems_response(exc.status_code, [Problem("<request>", "", str(exc.detail))], str(exc.detail))
        response.headers.update(exc.headers or {})
        if exc.status_code == 405:
            response.headers["Allow"] = ", ".join(_allowed_methods(app, request.url.path))
        return response

    app.add_exception_handler(InputError, on_input_error)
    app.add_exception_handler(RequestValidationError, on_validation_error)
    app.add_exception_handler(StarletteHTTPException, on_http_error)


def _allowed_methods(app: FastAPI, path: str) -> list[str]:
    """Every method the routes at ``path`` accept (Starlette names only the first route's).

    A literal path (``/api/scenarios/validate``) takes precedence over a templated one that also matches it.
    """
    routes = [r for r in app.routes if isinstance(r, Route) and r.path_regex.match(path)]
    literal = [r for r in routes if "{" not in r.path]
    return sorted(set().union(*((r.methods or set()) for r in (literal or routes))))


def _run_response(cached: CachedRun, request: Request, status_code: int = 200) -> Response:
    """The run document, sent gzipped as stored when the client accepts it."""
    if "gzip" in request.headers.get("accept-encoding", ""):
        return Response(cached.document_gzip, status_code=status_code, media_type="application/json",
                        headers={"Content-Encoding": "gzip", "Vary": "Accept-Encoding"})
    return Response(gzip.decompress(cached.document_gzip), status_code=status_code, media_type="application/json")


def _config(default_scenario: str) -> dict[str, Any]:
    return {"default_scenario": default_scenario, "characteristics": [
        {"id": c, "label": WORDS["characteristics"][c]} for c in CHARACTERISTICS], "palettes": palettes(),
        "study": {"trials": list(study.DEFAULT_TRIALS), **study.questionnaire()},
        "max_body_bytes": MAX_BODY_BYTES}


def create_app(db_path: str | Path | None = None, scenario_dir: str | Path | None = None,
               default_scenario: str = DEFAULT_SCENARIO, max_runs: int = 6,
               hosts: frozenset[str] = LOOPBACK_HOSTS, pool: WorkerPool | None = None) -> FastAPI:
    """The app: the page at ``/``, its files at ``/static``, the JSON API under ``/api``.

    ``hosts``: the names answered in the Host header; ``pool``: the worker processes that run scenarios.
    """
    store = Store(db_path if db_path is not None else default_db_path())
    runs = RunCache(Path(scenario_dir) if scenario_dir is not None else library_dir(), store,
                    pool if pool is not None else WorkerPool(), max_runs=max_runs)
    if default_scenario not in runs.library_ids():
        raise ScenarioError(Problem(default_scenario, "", f"no library scenario with this id in {runs.scenario_dir}"))
    app = FastAPI(title="colav-explain supervisor interface", version="1", docs_url=None, redoc_url=None,
                  description="JSON API of the contrastive-explanation supervisor interface (docs/interface.md).")
    app.state.store, app.state.runs = store, runs
    app.add_middleware(GZipMiddleware, minimum_size=1000)
    app.add_middleware(BodyLimitMiddleware, max_bytes=MAX_BODY_BYTES)
    app.add_middleware(CrashGuardMiddleware)
    app.add_middleware(HostAllowlistMiddleware, allowed=hosts)
    _install_error_handlers(app)
    app.mount("/static", StaticFiles(directory=STATIC_DIR), name="static")

    @app.get("/", include_in_schema=False)
    def index() -> FileResponse:
        return FileResponse(STATIC_DIR / "index.html", headers={"Cache-Control": "no-cache"})

    @app.get("/api/config", summary="Defaults, characteristics, palettes and the study questionnaire",
             responses=_errors())
    def config() -> Response:
        return _json(_config(default_scenario))

    @app.get("/api/scenarios", summary="Library and uploaded scenarios", responses=_errors())
    def scenarios() -> Response:
        return _json({"scenarios": runs.listing()})

    @app.get("/api/scenarios/{scenario_id}", summary="The run document of a scenario (computed once, gzipped)",
             responses={200: {"content": {"application/json": {}}, "description": "docs/run-format.md"},
                        **_errors(404, 422, 503)})
    def scenario_run(scenario_id: ScenarioPath, request: Request) -> Response:
        return _run_response(runs.get(scenario_id), request)

    @app.post("/api/scenarios/validate", summary="Check scenario text as `colav-explain validate` does",
              responses=_errors(413, 422, 503))
    def validate(body: ScenarioUpload) -> Response:
        try:
            scenario_id, title = runs.validate(body.filename, body.text)
        except ScenarioError as exc:
            return _json({"ok": False, "problems": problem_dicts(exc.problems)})
        return _json({"ok": True, "scenario_id": scenario_id, "title": title, "problems": [],
                      "text": f"{body.filename}: ok"})

    @app.post("/api/runs", status_code=201, summary="Upload a scenario: validate, run, keep, return its run",
              responses={201: {"content": {"application/json": {}}, "description": "the run document"},
                         **_errors(409, 413, 422, 503)})
    def upload(body: ScenarioUpload, request: Request) -> Response:
        scenario_id, cached = runs.add_upload(body.filename, body.text)
        response = _run_response(cached, request, 201)
        response.headers["Location"] = f"/api/scenarios/{scenario_id}"
        return response

    @app.post("/api/explain", summary="Explain the next decision point against the nominal and foils",
              responses=_errors(*_RUN_ERRORS))
    def explain(body: ExplainRequest) -> Response:
        foil = body.foil.model_dump() if body.foil is not None else None
        run = runs.get(body.scenario_id).run
        return _json(explanation_dict(explain_run(run, body.at_time_s, foil, body.limit_s,
                                                  alternative=body.alternative)))

    @app.post("/api/ask", summary="Answer a question in words, e.g. 'why not turn to port?'",
              responses=_errors(*_RUN_ERRORS))
    def ask(body: AskRequest) -> Response:
        return _json(explanation_dict(ask_run(runs.get(body.scenario_id).run, body.question, body.at_time_s)))

    @app.get("/api/words", summary="The wording and rounding table shared by the texts, the page and the images")
    def words() -> Response:
        return _json(WORDS)

    @app.post("/api/decisions", status_code=201, summary="Store an accept/decline decision",
              responses=_errors(*_RUN_ERRORS))
    def add_decision(body: DecisionRequest) -> Response:
        runs.require(body.scenario_id)
        return _json(store.add_decision(body.model_dump()), 201)

    @app.get("/api/decisions", summary="Stored decisions, optionally for one scenario and client",
             responses=_errors(422))
    def list_decisions(scenario_id: Annotated[str | None, Query(pattern=SCENARIO_ID)] = None,
                       client_id: Annotated[str | None, Query(max_length=64)] = None) -> Response:
        return _json({"decisions": store.decisions(scenario_id, client_id)})

    @app.post("/api/study/sessions", status_code=201, summary="Start a study session",
              responses=_errors(*_RUN_ERRORS))
    def create_session(body: SessionRequest) -> Response:
        for sid in body.trials:
            runs.require(sid)
        return _json(store.create_session(body.participant, body.trials), 201)

    @app.get("/api/study/sessions/{session_id}", summary="A session's progress and answers",
             responses=_errors(404, 422))
    def get_session(session_id: SessionPath) -> Response:
        return _json(store.session(session_id))

    @app.post("/api/study/sessions/{session_id}/trials", status_code=201,
              summary="Record the decision of the session's next trial", responses=_errors(404, 409, 413, 422))
    def add_trial(session_id: SessionPath, body: TrialRequest) -> Response:
        return _json(store.add_trial(session_id, body.model_dump()), 201)

    @app.post("/api/study/sessions/{session_id}/questionnaire", status_code=201,
              summary="Store the ratings Q1-Q6 and the free-text answers", responses=_errors(404, 409, 413, 422))
    def questionnaire(session_id: SessionPath, body: QuestionnaireRequest) -> Response:
        return _json(store.set_questionnaire(session_id, body.model_dump()), 201)

    @app.get("/api/study/export.csv", summary="Every session as CSV, one row per session",
             responses={200: {"content": {"text/csv": {}}}, **_errors()})
    def export() -> Response:
        return Response(study.export_csv(store.sessions()), media_type="text/csv; charset=utf-8",
                        headers={"Content-Disposition": 'attachment; filename="colav-explain-study.csv"'})

    return app


def bind_socket(host: str, port: int) -> socket.socket:
    """A TCP socket bound to host:port (port 0: any free port); InputError if the address is unavailable."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)  # a TCP proto: asyncio sets TCP_NODELAY
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host, port))
    except OSError as exc:
        sock.close()
        raise InputError(Problem(f"{host}:{port}", "", f"cannot listen here: {exc.strerror}")) from None
    return sock


def serve(host: str = "127.0.0.1", port: int = 8765, db_path: str | None = None,
          scenario: str = DEFAULT_SCENARIO, allow_hosts: tuple[str, ...] = (),
          nmea_udp: tuple[str, int] | None = None, nmea_own_mmsi: int | None = None,
          live_period_s: float = 5.0) -> None:
    """Serve the interface until interrupted; prints the address it listens on.

    Requests are answered only for loopback names, ``host`` and the names in ``allow_hosts``. With ``nmea_udp``
    (host, port) it also keeps a live picture from the NMEA arriving there (``live.py``).
    """
    app = create_app(db_path=db_path, default_scenario=scenario, hosts=allowed_hosts(host, allow_hosts))
    if nmea_udp is not None:
        from colav_explain.present.web.live import LiveFeed, install_live, listen_udp

        feed, stop = LiveFeed(own_mmsi=nmea_own_mmsi), threading.Event()
        udp = listen_udp(feed, nmea_udp[0], nmea_udp[1], stop)
        install_live(app, feed)
        threading.Thread(target=feed.run, args=(stop, live_period_s), daemon=True, name="live-planner").start()
        print(f"colav-explain: live picture from NMEA on udp://{nmea_udp[0]}:{udp.getsockname()[1]}", flush=True)
    sock = bind_socket(host, port)
    shown = f"[{host}]" if ":" in host else host
    if host not in LOOPBACK_HOSTS:
        print(f"warning: listening on {host}, reachable from other machines; the API has no authentication",
              file=sys.stderr)
    threading.Thread(target=app.state.runs.get, args=(scenario,), daemon=True).start()
    print(f"colav-explain: serving http://{shown}:{sock.getsockname()[1]} (opens on {scenario}; database "
          f"{app.state.store.path}; Ctrl+C to stop)", flush=True)
    # On Ctrl+C or SIGTERM, requests still running (a page's poll, a run in a worker) get 5 s, then the server
    # exits: uvicorn's default waits for them without limit.
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning", timeout_graceful_shutdown=SHUTDOWN_GRACE_S))
    server.run(sockets=[sock])
