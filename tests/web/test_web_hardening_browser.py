"""D10 in Debian's chromium: a target id with quotes and markup breaks no selector of the page."""

from __future__ import annotations

from typing import Any

import httpx
import pytest
import yaml
from webtools import LiveServer, seek_and_wait, wait_until

from variants import doc_with, set_key

pytestmark = pytest.mark.browser

ODD_ID = 'T"1\'<b>]'


def test_a_target_id_with_quotes_keeps_the_focused_row_across_updates(page: Any, live: LiveServer) -> None:
    doc = doc_with("odd-target-id", set_key("targets.0.id", ODD_ID))
    r = httpx.post(live.url + "/api/runs", json={"filename": "odd-target-id.yaml", "text": yaml.safe_dump(doc)},
                   timeout=600.0)
    assert r.status_code == 201, r.text
    page.goto(live.url + "/?scenario=odd-target-id")
    wait_until(page, "document.body.dataset.ready === 'true'")
    seek_and_wait(page, 30)
    page.evaluate("document.querySelector('tr[data-target]').focus()")
    for t in (60, 90, 120):
        seek_and_wait(page, t)
        assert page.evaluate("document.activeElement.dataset.testid") == f"target-row-{ODD_ID}"
    # the page fixture fails the test on any uncaught page error (the unescaped selector threw)
