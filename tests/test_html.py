"""report.html and ``verify view``: self-contained pages whose data come from the model, and a real
browser stepping through their traces.

The browser tests drive Debian's ``chromium`` with ``chromium-driver`` through selenium (the test
extra); without them they are skipped, saying so (``.ci/run`` installs both).  Each browser test
saves a screenshot into its ``tmp_path``.
"""

from __future__ import annotations

import io
import json
import math
import os
import re
import shutil
import tempfile
from pathlib import Path

import pytest

from model.classes import classify
from model.costs import optimal_polygons
from model.geometry import Ring
from model.symmetry import reflections
from model.verdicts import Verdict
from proofs.registry import LEDGER
from verify import html as vhtml
from verify.cli import main

# The explore cases of tests/test_itf.py, for what their traces hold: three properties with a deadlock,
# a collision (no D* in the last state) and a fair cycle (a lasso).
CASES = {
    "paper": ["--ticks", "16", "0,1,3,5"],
    "collision": ["--ticks", "20", "0,1,2,3,4", "--algorithm", "bug-no-free-path"],
    "lasso": ["--ticks", "16", "0,1,2,3", "--option", "unsolvable=proceed"],
}
DATA_RE = re.compile(r'<script type="application/json" id="minsum-data">(.*?)</script>', re.DOTALL)


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    rc = main([str(a) for a in argv], out, err)
    return rc, out.getvalue(), err.getvalue()


def one_line_exit_2(rc, out, err, fragment):
    assert rc == 2, (rc, out, err)
    assert out == "" and len(err.splitlines()) == 1 and err.startswith("verify view: error: "), err
    assert fragment in err, (fragment, err)


def page_data(path: Path) -> dict:
    found = DATA_RE.findall(path.read_text(encoding="utf-8"))
    assert len(found) == 1
    return json.loads(found[0])


@pytest.fixture(scope="module")
def explored(tmp_path_factory):
    """name -> (--out folder, explore's JSON result, {property: trace}) for every case."""
    root = tmp_path_factory.mktemp("explore")
    out = {}
    for name, argv in CASES.items():
        rc, stdout, err = run("explore", *argv, "--out", root / name, "--json")
        assert rc == 1 and err == "", (name, rc, err)
        result = json.loads(stdout)
        traces = {p: json.loads(Path(info["trace"]).read_text()) for p, info in result["properties"].items() if info["trace"]}
        out[name] = (Path(result["report"]).parent, result, traces)  # the run's own folder inside --out
    return out


@pytest.fixture(scope="module")
def n4(tmp_path_factory):
    """A check with refuted claims, enumeration witnesses and traces (no Z3: its witnesses are tested below)."""
    d = tmp_path_factory.mktemp("n4")
    rc, _, err = run("check", "--n", "4", "--no-proofs", "--quiet", "--out", d)
    assert rc == 1 and "Traceback" not in err, err
    return d, json.loads((d / "report.json").read_text())


def lasso_trace(explored) -> dict:
    return explored["lasso"][2]["terminates"]


# --- the pages, without a browser ----------------------------------------------------------------


def test_explore_writes_report_html_beside_its_traces(explored):
    for name, (d, result, traces) in explored.items():
        page = d / "report.html"
        assert result["report"] == str(page) and page.exists(), name
        data = page_data(page)
        assert sorted(data["traces"]) == sorted(Path(result["properties"][p]["trace"]).name for p in traces)
        for p, tr in traces.items():
            assert data["traces"][Path(result["properties"][p]["trace"]).name]["trace"] == tr, (name, p)
    assert any(t["loop_start"] is not None for _, _, ts in explored.values() for t in ts.values())


def test_pages_need_nothing_from_outside(explored, n4):
    for page in [d / "report.html" for d, _, _ in explored.values()] + [n4[0] / "report.html"]:
        text = page.read_text(encoding="utf-8")
        assert "Content-Security-Policy" in text and "default-src 'none'" in text
        assert not re.search(r"<script[^>]*\bsrc=|<link\b|<img\b|@import|url\(", text), page
        # the one URL is the SVG namespace that the script names elements by
        assert set(re.findall(r"https?://[^\s\"'<>]+", text)) <= {"http://www.w3.org/2000/svg"}, page
        assert vhtml.asset("viewer.js") in text and vhtml.asset("viewer.css") in text
        assert "</script" not in DATA_RE.findall(text)[0]


def test_trace_data_come_from_the_model(explored):
    for name, (_, _, traces) in explored.items():
        for prop, tr in traces.items():
            d = vhtml.trace_data(tr)
            m = tr["ticks"]
            assert d["optimal_polygons"] == [list(p) for p in optimal_polygons(Ring(m, tuple(tr["initial"])))]
            assert len(d["axes"]) == len(d["classes"]) == len(tr["states"]) == len(d["narration"])
            for k, state in enumerate(tr["states"]):
                pos = [r["pos"] for r in state]
                if len(set(pos)) < len(pos):
                    assert d["axes"][k] == [] and d["classes"][k] is None
                    continue
                ring = Ring(m, tuple(pos))
                assert [2 * a for a, _ in d["axes"][k]] == list(reflections(ring)), (name, prop, k)
                assert all(b - a == m / 2 for a, b in d["axes"][k])
                assert d["classes"][k] == classify(ring).subclass  # I1' / I1'', not I1
                assert d["state_optimal_polygons"][k] == [list(p) for p in optimal_polygons(ring)]
                for i, r in enumerate(state):
                    assert (d["directions"][k][i] is None) == (r["target"] is None), (name, prop, k, i)
            for k, st in enumerate(tr["steps"], 1):
                if st["action"] == "look" and st["target"] is not None:
                    assert d["directions"][k][st["robot"]] == st["direction"]


def test_a_z3_witness_is_drawn_with_its_symmetry_polygon_and_assignment():
    # proofs/recheck.py's shape: positions in ticks, the polygon and the assignment under "detail"
    w = {"ticks": 16, "positions": [0, 1, 5, 6], "fractions": ["0", "1/16", "5/16", "3/8"], "moves": {},
         "detail": {"polygon": [2, 6, 10, 14], "assignment": [[0, 14], [1, 2], [5, 6], [6, 10]], "cost": 12, "d_star": 12}}
    v = vhtml.witness_view("r-2", "z3", w, "an optimal assignment", "circle")
    ring = Ring(16, (0, 1, 5, 6))
    assert [2 * a for a, _ in v["axes"]] == list(reflections(ring)) and len(v["axes"]) == 1
    assert v["optimal_polygons"] == [list(p) for p in optimal_polygons(ring)]
    assert v["polygon"] == [2, 6, 10, 14] and v["class"] == classify(ring).subclass
    assert [(a["from"], a["to"], a["direction"]) for a in v["arrows"]] == [(0, 14, -1), (1, 2, 1), (5, 6, 1), (6, 10, 1)]
    assert v["facts"] == {"fractions": w["fractions"], "cost": 12, "d_star": 12}  # what the picture does not show
    assert vhtml.witness_view("x", "z3", {"detail": {}}, "", "circle") is None


def test_check_writes_report_html_with_the_ledger(n4):
    d, report = n4
    page = d / "report.html"
    text = page.read_text(encoding="utf-8")
    rows = re.findall(r'<tr data-claim="([^"]+)" data-verdict="([^"]+)">', text)
    assert rows == [(c["id"], c["verdict"]) for c in report["claims"]]
    assert [cid for cid, _ in rows] == [c.id for c in LEDGER]
    for c in LEDGER:  # statements as the registry words them (escaped for HTML)
        assert vhtml._e(c.statement) in text
    data = page_data(page)
    files = {f for c in report["claims"] for f in c["counterexamples"]}
    assert set(data["traces"]) == files
    for f in files:
        assert data["traces"][f]["trace"] == json.loads((d / f).read_text())
    refuted = [c for c in report["claims"] if c["verdict"] == Verdict.REFUTED.word]
    assert refuted and all(f'id="claim-{c["id"]}"' in text for c in refuted)
    assert any(v["kind"] == "config" and v["arrows"] for v in data["views"])  # r-02's assignment


def test_view_writes_the_viewer_of_one_trace(explored, tmp_path):
    src = Path(explored["paper"][1]["properties"]["terminates"]["trace"])
    trace = tmp_path / src.name
    shutil.copy(src, trace)
    rc, out, err = run("view", trace)
    page = trace.with_suffix(".html")
    assert rc == 0 and err == "" and out == f"wrote {page}\n"
    data = page_data(page)
    assert [v["kind"] for v in data["views"]] == ["trace"]
    assert data["traces"][src.name]["trace"] == json.loads(src.read_text())
    rc, out, _ = run("view", trace, "--out", tmp_path / "sub" / "t.html")
    assert rc == 0 and (tmp_path / "sub" / "t.html").exists()


def test_view_bad_input_is_one_line_and_exit_2(explored, tmp_path):
    good = json.loads(Path(explored["paper"][1]["properties"]["terminates"]["trace"]).read_text())
    afile = tmp_path / "afile"
    afile.write_text("x")
    # the output is checked first: the trace does not exist, yet the message is about --out
    one_line_exit_2(*run("view", tmp_path / "missing.json", "--out", afile / "p.html"), "is a file, not a folder")
    one_line_exit_2(*run("view", tmp_path / "missing.json", "--out", tmp_path), "is a folder, not a file")
    one_line_exit_2(*run("view", tmp_path / "missing.json"), "cannot read")
    one_line_exit_2(*run("view", afile, "--out", afile), "is the trace itself")
    cases = {
        "notjson": ("{", "is not JSON"),
        "format": (json.dumps(dict(good, format="x")), "not a minsum-verify/trace@1 trace"),
        "robot": (json.dumps(dict(good, steps=[dict(good["steps"][0], robot=9)] + good["steps"][1:])), "steps[0].robot is 9"),
        "outside": (json.dumps(dict(good, states=[[dict(r, pos=99) for r in good["states"][0]]] + good["states"][1:])),
                    "states[0][0].pos is 99, outside the ring [0, 16)"),
    }
    for name, (text, fragment) in cases.items():
        f = tmp_path / f"{name}.json"
        f.write_text(text)
        one_line_exit_2(*run("view", f), fragment)
        assert not f.with_suffix(".html").exists(), name


# --- in a real browser -------------------------------------------------------------------------------


def _browser_missing() -> str | None:
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed (python3 -m pip install '.[test]')"
    if not (shutil.which("chromium") and shutil.which("chromedriver")):
        return "needs Debian's chromium and chromium-driver (apt-get install chromium chromium-driver; .ci/run does)"
    return None


# CI installs the browser and sets MINSUM_REQUIRE_BROWSER=1: there a missing browser fails the run
# instead of skipping its tests.
if os.environ.get("MINSUM_REQUIRE_BROWSER") == "1" and _browser_missing() is not None:
    raise RuntimeError(f"MINSUM_REQUIRE_BROWSER=1, but the browser tests cannot run: {_browser_missing()}")
browser_test = pytest.mark.skipif(_browser_missing() is not None, reason=str(_browser_missing()))

# No network on the test machines: without these Chromium keeps trying to reach Google's services.
CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--no-first-run", "--window-size=1400,1600")


@pytest.fixture(scope="module")
def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="minsum-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium")
    for flag in CHROMIUM_FLAGS:
        options.add_argument(flag)
    options.add_argument(f"--user-data-dir={profile}")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(executable_path=shutil.which("chromedriver")), options=options)
    try:
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def open_page(driver, page: Path) -> None:
    from selenium.common.exceptions import TimeoutException
    from selenium.webdriver.support.ui import WebDriverWait

    driver.get(page.resolve().as_uri())
    try:
        WebDriverWait(driver, 10).until(lambda d: d.execute_script("return document.documentElement.dataset.ready"))
    except TimeoutException:
        raise AssertionError(f"the page's script did not finish: {driver.get_log('browser')}") from None
    errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, errors
    assert driver.execute_script("return performance.getEntriesByType('resource').length") == 0


DRAWN = """
const v = arguments[0], stage = v.querySelector('svg.stage'), track = stage.querySelector('.track');
const attr = (e, a) => e.getAttribute(a);
return {
  state: attr(v, 'data-state'),
  track: [attr(track, 'cx'), attr(track, 'cy'), attr(track, 'r')],
  robots: [...stage.querySelectorAll('circle.robot')].map(c => [attr(c, 'data-robot'), attr(c, 'data-tick'), attr(c, 'cx'), attr(c, 'cy')]),
  arrows: [...stage.querySelectorAll('g.arrow')].map(a => [attr(a, 'data-robot'), attr(a, 'data-target'), attr(a, 'data-direction')]),
  axes: stage.querySelectorAll('line.axis').length,
  slider: v.querySelector('input.step-slider').value,
  text: v.querySelector('.step-text').textContent,
};
"""


def assert_drawn(driver, viewer, trace: dict, k: int) -> dict:
    """The viewer shows state k: every robot at its tick of state k, on the circle where that tick is."""
    got = driver.execute_script(DRAWN, viewer)
    assert got["state"] == str(k) and got["slider"] == str(k)
    state, m = trace["states"][k], trace["ticks"]
    assert sorted((int(i), int(t)) for i, t, _, _ in got["robots"]) == [(i, r["pos"]) for i, r in enumerate(state)]
    cx, cy, radius = (float(x) for x in got["track"])
    for i, t, x, y in got["robots"]:
        a = 2 * math.pi * int(t) / m
        assert abs(float(x) - (cx + radius * math.sin(a))) < 0.6 and abs(float(y) - (cy - radius * math.cos(a))) < 0.6, (k, i)
    want = sorted((i, r["target"]) for i, r in enumerate(state) if r["target"] is not None)
    assert sorted((int(i), int(t)) for i, t, _ in got["arrows"]) == want, k
    return got


@browser_test
def test_browser_steps_through_a_trace_by_clicks_keys_and_slider(browser, explored, tmp_path):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    src = Path(explored["paper"][1]["properties"]["terminates"]["trace"])
    trace = json.loads(src.read_text())
    page = tmp_path / "view.html"
    assert run("view", src, "--out", page)[0] == 0
    open_page(browser, page)
    viewer = browser.find_element(By.CSS_SELECTOR, ".trace-viewer")
    K = len(trace["steps"])
    assert K >= 3 and int(viewer.get_attribute("data-steps")) == K
    assert_drawn(browser, viewer, trace, 0)
    forward = viewer.find_element(By.CSS_SELECTOR, "button.step-forward")
    for k in range(1, K + 1):
        forward.click()
        got = assert_drawn(browser, viewer, trace, k)
        assert got["text"].startswith(f"{k}. r{trace['steps'][k - 1]['robot']} ")  # the step in words
    forward.click()  # past the end: stays
    assert_drawn(browser, viewer, trace, K)
    assert "at-end" in viewer.get_attribute("class").split()
    assert viewer.find_element(By.CSS_SELECTOR, "p.violation").text.endswith(trace["violation"]["text"])
    viewer.find_element(By.CSS_SELECTOR, "button.step-back").click()
    assert_drawn(browser, viewer, trace, K - 1)
    body = browser.find_element(By.TAG_NAME, "body")
    body.send_keys(Keys.ARROW_LEFT)
    assert_drawn(browser, viewer, trace, K - 2)
    body.send_keys(Keys.ARROW_RIGHT, Keys.ARROW_RIGHT)
    assert_drawn(browser, viewer, trace, K)
    body.send_keys(Keys.HOME)
    assert_drawn(browser, viewer, trace, 0)
    slider = viewer.find_element(By.CSS_SELECTOR, "input.step-slider")
    slider.send_keys(Keys.ARROW_RIGHT)  # the range input's own key, through its input event
    assert_drawn(browser, viewer, trace, 1)
    lane = viewer.find_element(By.CSS_SELECTOR, f'rect.lane-cell[data-step="{K - 1}"]')
    assert lane.get_attribute("data-robot") == str(trace["steps"][K - 2]["robot"])
    lane.click()
    assert_drawn(browser, viewer, trace, K - 1)
    cells = browser.execute_script(
        "return [...arguments[0].querySelectorAll('rect.lane-cell')].map(c => [+c.dataset.step, +c.dataset.robot, c.dataset.action])", viewer)
    assert cells == [[k, st["robot"], st["action"]] for k, st in enumerate(trace["steps"], 1)]
    if trace["polygon"] is not None:
        fixed = viewer.find_element(By.CSS_SELECTOR, "polygon.polygon.fixed").get_attribute("data-vertices")
        assert fixed == " ".join(map(str, trace["polygon"]))
    viewer.screenshot(str(tmp_path / "view.png"))


@browser_test
def test_browser_shows_the_lasso_d_star_and_the_start(browser, explored, tmp_path):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    d, result, traces = explored["lasso"]
    open_page(browser, d / "report.html")
    trace = lasso_trace(explored)
    viewers = browser.find_elements(By.CSS_SELECTOR, ".trace-viewer")
    assert len(viewers) == len(traces)
    viewer = next(v for v in viewers if v.get_attribute("data-trace") == Path(result["properties"]["terminates"]["trace"]).name)
    assert_drawn(browser, viewer, trace, 0)
    browser.execute_script("arguments[0].focus()", viewer)  # the arrow keys now step this viewer, not the first
    K, loop = len(trace["steps"]), trace["loop_start"]
    band = viewer.find_element(By.CSS_SELECTOR, "rect.loop-band")
    assert (band.get_attribute("data-from"), band.get_attribute("data-to")) == (str(loop), str(K))
    points = browser.execute_script(
        "return [...arguments[0].querySelectorAll('circle.dstar-point')].map(p => [+p.dataset.state, +p.dataset.value])", viewer)
    assert points == [[k, v] for k, v in enumerate(trace["d_star"]) if v is not None]
    body = browser.find_element(By.TAG_NAME, "body")
    for k in range(1, loop + 1):
        body.send_keys(Keys.ARROW_RIGHT)
        assert_drawn(browser, viewer, trace, k)
    assert "the cycle starts here" in viewer.find_element(By.CSS_SELECTOR, ".step-text").text
    body.send_keys(Keys.END)
    got = assert_drawn(browser, viewer, trace, K)
    assert "the cycle repeats" in got["text"]
    current = viewer.find_elements(By.CSS_SELECTOR, "circle.dstar-point.current")
    assert [c.get_attribute("data-state") for c in current] == ([str(K)] if trace["d_star"][K] is not None else [])
    axes = vhtml.trace_data(trace)["axes"][K]
    assert got["axes"] == len(axes)
    verdicts = {r.get_attribute("data-property"): r.find_element(By.CSS_SELECTOR, ".verdict").text
                for r in browser.find_elements(By.CSS_SELECTOR, "#property-table tbody tr")}
    assert verdicts == {p: info["verdict"] for p, info in result["properties"].items()}  # JSON holds the word
    start = browser.find_element(By.CSS_SELECTOR, ".config-view")
    ring = Ring(result["ticks"], tuple(result["positions"]))
    assert len(start.find_elements(By.CSS_SELECTOR, "line.axis")) == len(reflections(ring))
    assert len(start.find_elements(By.CSS_SELECTOR, "polygon.polygon.optimal")) == len(optimal_polygons(ring))
    viewer.screenshot(str(tmp_path / "lasso.png"))


@browser_test
def test_browser_ledger_sorts_and_filters_and_each_viewer_steps_alone(browser, n4, tmp_path):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import Select

    d, report = n4
    open_page(browser, d / "report.html")

    def visible():
        return browser.execute_script(
            "return [...document.querySelectorAll('#ledger-table tbody tr')].filter(r => !r.hidden).map(r => r.dataset.claim)")

    every = [c["id"] for c in report["claims"]]
    assert visible() == every
    refuted = [c["id"] for c in report["claims"] if c["verdict"] == Verdict.REFUTED.word]
    Select(browser.find_element(By.ID, "ledger-verdict")).select_by_value(Verdict.REFUTED.word)
    assert visible() == refuted and browser.find_element(By.ID, "ledger-count").text == f"{len(refuted)} of {len(every)} claims"
    box = browser.find_element(By.ID, "ledger-filter")
    box.send_keys("thm-main")
    assert visible() == [c for c in refuted if "thm-main" in c]
    box.clear()
    box.send_keys(Keys.SPACE, Keys.BACKSPACE)  # clear() fires no input event
    Select(browser.find_element(By.ID, "ledger-verdict")).select_by_value("")
    assert visible() == every
    head = browser.find_element(By.XPATH, "//table[@id='ledger-table']//th[normalize-space()='counterexample starts']")
    head.click()
    starts = {c["id"]: c["counterexample_starts"] for c in report["claims"]}
    assert [starts[c] for c in visible()] == sorted(starts.values())
    head.click()
    assert [starts[c] for c in visible()] == sorted(starts.values(), reverse=True)
    browser.find_element(By.XPATH, "//table[@id='ledger-table']//th[normalize-space()='#']").click()
    assert visible() == every

    viewers = browser.find_elements(By.CSS_SELECTOR, ".trace-viewer")
    data = page_data(d / "report.html")
    assert len(viewers) == sum(len(c["counterexamples"]) for c in report["claims"] if c["verdict"] == Verdict.REFUTED.word)
    shown = [v for v in viewers if v.is_displayed()]
    first, second = shown[0], shown[1]
    second.find_element(By.CSS_SELECTOR, "button.step-forward").click()
    browser.find_element(By.TAG_NAME, "body").send_keys(Keys.ARROW_RIGHT)
    assert_drawn(browser, second, data["traces"][second.get_attribute("data-trace")]["trace"], 2)
    assert_drawn(browser, first, data["traces"][first.get_attribute("data-trace")]["trace"], 0)
    configs = browser.find_elements(By.CSS_SELECTOR, ".config-view")
    assert configs
    for el in configs:
        view = data["views"][int(el.get_attribute("data-view"))]
        assert len(el.find_elements(By.CSS_SELECTOR, "line.axis")) == len(view.get("axes", []))
        assert len(el.find_elements(By.CSS_SELECTOR, "g.arrow")) == len(view["arrows"])
        assert sorted(int(c.get_attribute("data-tick")) for c in el.find_elements(By.CSS_SELECTOR, "circle.robot")) == \
            sorted(view["positions"])
    browser.execute_script("window.scrollTo(0, 0)")
    browser.save_screenshot(str(tmp_path / "report-top.png"))
    browser.execute_script("arguments[0].scrollIntoView()", configs[0])
    configs[0].screenshot(str(tmp_path / "witness.png"))


# --- issue 28, item 17 (and the null Looks of item 7) ---------------------------------------------


def test_the_ledger_marks_a_method_not_reached_as_the_text_ledger_does():
    from types import SimpleNamespace

    from proofs.enumeration import not_reached
    from proofs.verdict import EXPLORATION, ClaimResult
    from verify.report import _how

    spec = LEDGER[0]
    reached = ClaimResult(spec.id, EXPLORATION, 4, Verdict.HOLDS, scope="72 starts")
    missed = ClaimResult(spec.id, EXPLORATION, 4, Verdict.UNKNOWN, reason=not_reached("interrupted"))
    for m, marked in ((reached, False), (missed, True)):
        row = SimpleNamespace(spec=spec, verdict=m.verdict, methods=[m], real_circle=None, counterexamples=0)
        html = vhtml.ledger_table(SimpleNamespace(claims=[row]))
        assert ("(not reached)" in html) == marked == ("(not reached)" in _how(row))


@pytest.fixture(scope="module")
def item17(tmp_path_factory):
    """Pages of the traces item 17 is about: the issue's lasso (null Looks, I1''), an SSYNC lasso, a collision."""
    root = tmp_path_factory.mktemp("item17")
    argv = {"lasso": ["--ticks", "16", "0,1,2,3", "--option", "unsolvable=proceed", "--option", "i5=proceed"],
            "ssync": ["--ticks", "16", "0,1,2,3", "--option", "unsolvable=proceed", "--option", "i5=proceed",
                      "--scheduler", "ssync"],
            "collision": CASES["collision"]}
    out = {}
    for name, args in argv.items():
        rc, stdout, err = run("explore", *args, "--out", root / name, "--json")
        assert rc == 1 and err == "", (name, err)
        props = json.loads(stdout)["properties"]
        prop = "collision_free" if name == "collision" else "terminates"
        src = Path(props[prop]["trace"])
        page = root / f"{name}.html"
        rc, _, err = run("view", src, "--out", page)
        assert rc == 0 and err == "", err
        out[name] = (page, json.loads(src.read_text()))
    return out


STAGE = """
const v = arguments[0], stage = v.querySelector('svg.stage');
return {
  state: +v.dataset.state, round: v.dataset.round === undefined ? null : +v.dataset.round,
  robots: [...stage.querySelectorAll('circle.robot')].map(c => [+c.dataset.robot, +c.dataset.tick, +c.getAttribute('r')]),
  arrows: [...stage.querySelectorAll('g.arrow')].map(a => [+a.dataset.robot, +a.dataset.from, +a.dataset.target]),
  collisions: [...stage.querySelectorAll('circle.collision')].map(c => c.dataset.robots),
  nulls: [...stage.querySelectorAll('circle.null-look-mark')].map(c => +c.dataset.robot),
  now: [...stage.querySelectorAll('polygon.polygon.optimal-now')].map(p => p.dataset.vertices),
  text: v.querySelector('.step-text').textContent,
  dstar: [...v.querySelectorAll('text.dstar-label')].map(t => +t.dataset.value),
};
"""


@browser_test
def test_browser_draws_null_looks_state_polygons_and_subclasses(browser, item17):
    from selenium.webdriver.common.by import By

    page, trace = item17["lasso"]
    open_page(browser, page)
    viewer = browser.find_element(By.CSS_SELECTOR, ".trace-viewer")
    data = page_data(page)["traces"]
    d = next(iter(data.values()))
    nulls = {k for k, st in enumerate(trace["steps"], 1) if st["action"] == "look" and st["target"] is None}
    assert nulls and min(nulls) > trace["loop_start"]  # the cycle's null Looks (item 7)
    cells = browser.execute_script("return [...arguments[0].querySelectorAll('rect.lane-cell.null-look')].map(c => +c.dataset.step)", viewer)
    assert set(cells) == nulls
    forward = viewer.find_element(By.CSS_SELECTOR, "button.step-forward")
    for k in range(1, len(trace["steps"]) + 1):
        forward.click()
        got = browser.execute_script(STAGE, viewer)
        assert got["state"] == k
        assert got["nulls"] == ([trace["steps"][k - 1]["robot"]] if k in nulls else [])
        assert got["now"] == [" ".join(map(str, p)) for p in d["state_optimal_polygons"][k]]
        if d["classes"][k]:
            assert f"class {d['classes'][k]} " in got["text"]
    assert any(c in ("I1'", "I1''") for c in d["classes"]) and "I1" not in d["classes"]
    ds = [v for v in trace["d_star"] if v is not None]
    labels = browser.execute_script(STAGE, viewer)["dstar"]
    assert labels[0] == min(ds) and labels[-1] == max(ds) and len(labels) > 2
    assert labels == sorted(labels) and all(min(ds) <= v <= max(ds) for v in labels)
    viewer.screenshot(str(Path(page).with_suffix(".png")))


@browser_test
def test_browser_shows_a_collision_with_both_robots_visible(browser, item17):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    page, trace = item17["collision"]
    open_page(browser, page)
    viewer = browser.find_element(By.CSS_SELECTOR, ".trace-viewer")
    browser.find_element(By.TAG_NAME, "body").send_keys(Keys.END)
    got = browser.execute_script(STAGE, viewer)
    a, b = trace["violation"]["robots"]
    final = trace["states"][-1]
    assert final[a]["pos"] == final[b]["pos"]
    assert got["collisions"] == [f"{min(a, b)} {max(a, b)}"]
    shared = [(i, r) for i, t, r in got["robots"] if t == final[a]["pos"]]
    assert sorted(i for i, _ in shared) == sorted((a, b))
    # concentric: the later dot in the drawing is the smaller one, so neither hides the other
    assert shared[0][1] > shared[1][1]
    assert "a collision" in got["text"]
    viewer.screenshot(str(Path(page).with_suffix(".png")))


@browser_test
def test_browser_steps_an_ssync_trace_a_round_at_a_time(browser, item17):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    page, trace = item17["ssync"]
    open_page(browser, page)
    viewer = browser.find_element(By.CSS_SELECTOR, ".trace-viewer")
    steps, K = trace["steps"], len(trace["steps"])
    rounds = [k for k in range(1, K) if steps[k]["action"] == "look" and steps[k - 1]["action"] != "look"] + [K]
    assert len(rounds) < K  # rounds of several steps
    body = browser.find_element(By.TAG_NAME, "body")
    prev = 0
    for j, k in enumerate(rounds, 1):
        body.send_keys(Keys.ARROW_RIGHT)
        got = browser.execute_script(STAGE, viewer)
        assert (got["state"], got["round"]) == (k, j)
        looks = [st for st in steps[prev:k] if st["action"] == "look"]
        want = sorted((st["robot"], trace["states"][prev][st["robot"]]["pos"], st["target"]) for st in looks if st["target"] is not None)
        assert sorted(map(tuple, got["arrows"])) == want
        assert sorted(got["nulls"]) == sorted(st["robot"] for st in looks if st["target"] is None)
        assert sorted((i, t) for i, t, _ in got["robots"]) == [(i, r["pos"]) for i, r in enumerate(trace["states"][k])]
        assert got["text"].startswith(f"round {j}: ")
        prev = k
    body.send_keys(Keys.ARROW_LEFT)
    assert browser.execute_script(STAGE, viewer)["state"] == rounds[-2]
    cell = viewer.find_element(By.CSS_SELECTOR, f'rect.lane-cell[data-step="{rounds[0] + 1}"]')
    cell.click()  # a step of the second round shows that round
    assert browser.execute_script(STAGE, viewer)["state"] == rounds[1]
    viewer.screenshot(str(Path(page).with_suffix(".png")))


@browser_test
def test_browser_witness_tables_show_values_not_json(browser, n4):
    from selenium.webdriver.common.by import By

    d, _ = n4
    open_page(browser, d / "report.html")
    cells = [td.get_attribute("textContent") for td in browser.find_elements(By.CSS_SELECTOR, "table.facts td:nth-child(2)")]
    assert cells and not [c for c in cells if '"' in c or "{" in c]
