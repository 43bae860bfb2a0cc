"""The offline report in a real browser: headless Chromium with every network request blocked.

Uses Debian's ``/usr/bin/chromium`` through playwright's Python API (no ``playwright install``).
Checks each page: no console error, no network request, every image decoded, and that moving a
precomputed-frames slider swaps the image and updates its labels. A screenshot of each page goes
to ``<report>/screenshots/``. Without Chromium the tests skip (``apt-get install chromium``),
except under ``CI=...``, where they fail.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

pytestmark = pytest.mark.browser

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]
#: The built report checked by test_repo_report_in_browser (``RIDELIB_REPORT_DIR`` overrides).
REPO_REPORT = Path(os.environ.get("RIDELIB_REPORT_DIR")
                   or Path(__file__).resolve().parent.parent / "reports")
LOCAL_SCHEMES = ("file:", "data:", "blob:", "about:")


def _need(condition: bool, why: str) -> None:
    if condition:
        return
    msg = f"{why}; enable with `apt-get install chromium` (Debian) and the playwright package"
    if os.environ.get("CI"):
        pytest.fail(f"CI is set but the browser test cannot run: {msg}")
    pytest.skip(msg)


@pytest.fixture(scope="module")
def browser():
    _need(CHROMIUM.exists() or shutil.which("chromium") is not None,
          f"{CHROMIUM} not found")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _need(False, "the playwright Python package is not installed")
    exe = str(CHROMIUM) if CHROMIUM.exists() else shutil.which("chromium")
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=exe, headless=True, args=CHROMIUM_ARGS)
        yield b
        b.close()


def _open(browser, page_path: Path):
    """Load ``page_path``; return (page, console errors, network requests)."""
    context = browser.new_context(viewport={"width": 1100, "height": 900})
    network, errors = [], []

    def route(r):
        if r.request.url.startswith(LOCAL_SCHEMES):
            r.continue_()
        else:
            network.append(r.request.url)
            r.abort()

    context.route("**/*", route)
    page = context.new_page()
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda exc: errors.append(f"page error: {exc}"))
    page.on("request", lambda req: None if req.url.startswith(LOCAL_SCHEMES)
            else network.append(req.url))
    page.on("requestfailed", lambda req: None if req.url.startswith(LOCAL_SCHEMES[1:])
            else errors.append(f"request failed: {req.url}"))
    page.goto(page_path.as_uri(), wait_until="load")
    return page, errors, network


def _broken_images(page) -> list:
    imgs = page.evaluate(
        "Array.from(document.images).map(i => [i.getAttribute('src').slice(0, 80),"
        " i.complete, i.naturalWidth])")
    return [i for i in imgs if not (i[1] and i[2] > 0)]


def _frames_state(page, k: int) -> dict:
    return page.evaluate(
        """k => { const r = document.querySelectorAll('.rl-frames')[k];
        return { src: r.querySelector('img.rl-frame').src,
                 status: r.querySelector('.rl-status').textContent,
                 values: Array.from(r.querySelectorAll('output.rl-value')).map(o => o.textContent),
                 max: Array.from(r.querySelectorAll('input.rl-slider')).map(i => +i.max),
                 at: Array.from(r.querySelectorAll('input.rl-slider')).map(i => +i.value) }; }""",
        k)


def check_page(browser, page_path: Path, shots: Path, *, every_position=True) -> dict:
    """Open one page and run every check; return what was seen (for extra assertions).

    Each slider is moved through every position (``every_position``) or, to keep big reports
    quick, to its ends and next to its start.
    """
    page, errors, network = _open(browser, page_path)
    try:
        assert not network, f"{page_path.name} made network requests: {network}"
        assert not errors, f"{page_path.name} console errors: {errors}"
        assert not _broken_images(page), f"{page_path.name}: {_broken_images(page)}"
        # the shared style sheet (static/page-*.css) applied: the lab theme's variables and
        # our page width
        style = page.evaluate("""() => [
            !!document.querySelector('link[rel=stylesheet][href^="static/page-"]'),
            getComputedStyle(document.body).getPropertyValue('--jp-ui-font-size1').trim(),
            getComputedStyle(document.querySelector('main') || document.body).maxWidth]""")
        assert not style[0] or (style[1] and style[2] == "992px"), \
            f"{page_path.name}: the shared style sheet is not applied ({style})"
        seen = {"sliders": []}
        n_frames = page.locator(".rl-frames").count()
        for k in range(n_frames):
            before = _frames_state(page, k)
            sliders = page.locator(".rl-frames").nth(k).locator("input.rl-slider")
            srcs, values, statuses = {before["src"]}, {tuple(before["values"])}, set()
            for j in range(sliders.count()):
                if before["max"][j] == 0:
                    continue
                start, top = before["at"][j], before["max"][j]
                positions = (range(top + 1) if every_position
                             else sorted({0, top, max(start - 1, 0), min(start + 1, top)}))
                for pos in positions:
                    sliders.nth(j).fill(str(pos))
                    now = _frames_state(page, k)
                    srcs.add(now["src"])
                    values.add(tuple(now["values"]))
                    statuses.add(now["status"])
                    assert now["at"][j] == pos
                sliders.nth(j).fill(str(before["at"][j]))
            if any(m > 0 for m in before["max"]):
                assert len(srcs) > 1, f"{page_path.name}: moving a slider never changed the image"
                assert len(values) > 1, f"{page_path.name}: a slider never changed its label"
            assert not _broken_images(page)
            seen["sliders"].append({"srcs": len(srcs), "statuses": statuses, "before": before})
        assert not errors, f"{page_path.name} console errors after sliding: {errors}"
        assert not network, f"{page_path.name} made network requests: {network}"
        shots.mkdir(exist_ok=True)
        page.screenshot(path=str(shots / f"{page_path.stem}.png"), full_page=True)
        return seen
    finally:
        page.context.close()


def test_synthetic_report_in_browser(browser, synthetic_report):
    out, _, _ = synthetic_report
    pages = sorted(out.glob("*.html"))
    assert {p.name for p in pages} == {"index.html", "01_alpha.html", "02_beta.html"}
    seen = {p.name: check_page(browser, p, out / "screenshots") for p in pages}
    (slider,) = seen["01_alpha.html"]["sliders"]
    assert slider["srcs"] == 6  # each slider swept from the default: 5 + 2 - 1 frames
    assert {"period 1 s (sin)", "period 0.2 s (sin)", "period 0.5 s (cos)"} <= slider["statuses"]
    assert slider["before"]["values"] == ["2", "sin"]  # starts at the sliders' default values
    assert not seen["02_beta.html"]["sliders"]
    assert (out / "screenshots" / "01_alpha.png").stat().st_size > 10_000


def test_frames_work_without_javascript(browser, synthetic_report):
    """With scripts off the default frame, its values and status are still on the page."""
    out, _, _ = synthetic_report
    context = browser.new_context(java_script_enabled=False)
    try:
        page = context.new_page()
        page.goto((out / "01_alpha.html").as_uri())
        assert not _broken_images(page)
        assert page.locator(".rl-frames .rl-status").inner_text() == "period 0.5 s (sin)"
    finally:
        context.close()


def _repo_pages():
    if not (REPO_REPORT / "index.html").is_file():
        return []
    return sorted(REPO_REPORT.glob("*.html"))


@pytest.mark.parametrize("page_path", _repo_pages() or [None],
                         ids=lambda p: p.name if p else "no-report")
def test_repo_report_in_browser(browser, page_path):
    """The pages of ``reports/`` (after ``make report``), if built."""
    if page_path is None:
        pytest.skip(f"no {REPO_REPORT}/index.html: run `make report` first")
    check_page(browser, page_path, REPO_REPORT / "screenshots", every_position=False)


def test_missing_browser_skips_locally_and_fails_on_ci(monkeypatch):
    monkeypatch.delenv("CI", raising=False)
    with pytest.raises(pytest.skip.Exception, match="apt-get install chromium"):
        _need(False, "no chromium")
    monkeypatch.setenv("CI", "1")
    with pytest.raises(pytest.fail.Exception, match="CI is set"):
        _need(False, "no chromium")
    _need(True, "present")  # no-op
