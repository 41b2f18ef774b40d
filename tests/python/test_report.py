"""The HTML reports in a real browser: headless Chromium (Debian's chromium, no display, WebGL on
SwiftShader) opens the pages that tpdm writes and the tests read what it shows."""

import json
import re

import pytest

from browser import Browser, chromium_path
from conftest import BIMBA, run_tpdm, tpdm_json

BACKGROUND = (245, 246, 248)  # the viewers' clear colour (src/report/pair.js)


@pytest.fixture(scope="module")
def browser():
    assert chromium_path(), "chromium is not installed (./scripts/setup installs Debian's chromium)"
    b = Browser(timeout=120)
    yield b
    b.close()


@pytest.fixture(scope="module")
def noisy(tmp_path_factory):
    path = tmp_path_factory.mktemp("meshes") / "bimba-noise.off"
    run_tpdm("degrade", BIMBA, path, "--noise", "0.002", "--region", "smooth")
    return path


def load(browser, page):
    browser.open(page)
    state = browser.wait_for("(() => { const s = document.getElementById('status').dataset.state;"
                             " return s === 'loading' ? null : s; })()")
    errors = browser.evaluate("[...document.querySelectorAll('#errors li')].map((e) => e.textContent)")
    assert state == "ready", (state, errors, browser.console_errors())
    assert browser.console_errors() == []
    assert browser.requests_outside_page(page) == []


def colours(image):
    """Distinct colours, and the share of pixels that differ from the background."""
    width, height, rows = image
    seen, foreground = set(), 0
    for row in rows:
        for i in range(0, len(row), 3):
            px = row[i:i + 3]
            seen.add(px)
            foreground += sum(abs(a - b) for a, b in zip(px, BACKGROUND)) > 3
    return len(seen), foreground / (width * height)


def difference(a, b):
    """Share of pixels that differ between two images of the same size."""
    assert a[:2] == b[:2]
    changed = sum(ra[i:i + 3] != rb[i:i + 3] for ra, rb in zip(a[2], b[2]) for i in range(0, len(ra), 3))
    return changed / (a[0] * a[1])


def test_pair_report_shows_the_meshes_and_the_numbers_of_json(browser, noisy, tmp_path):
    page = tmp_path / "report.html"
    expected = tpdm_json("compare", BIMBA, noisy, "--metrics", "tpdm,hausdorff,rms", "--report", page, "--json")
    assert page.stat().st_size > 0
    load(browser, page)

    # The WebGL canvases are not blank: as the page reads them, and as a screenshot shows them.
    for side in ("reference", "distorted"):
        assert float(browser.evaluate(f"document.getElementById('pixels').dataset.{side}Foreground")) > 0.05
        assert int(browser.evaluate(f"document.getElementById('pixels').dataset.{side}Colours")) > 1
        n, foreground = colours(browser.screenshot(f"#view-{side}"))
        assert foreground > 0.05 and n > 10, (side, n, foreground)

    # Every number shown is the JSON's number, exactly.
    shown = browser.evaluate("Object.fromEntries([...document.querySelectorAll('#numbers tr[data-field]')]"
                             ".map((r) => [r.dataset.field, r.dataset.value]))")
    fields = {"tpdm", "score", "ltpdm_p95", "ltpdm_max", "distances.hausdorff", "distances.rms"}
    assert fields <= set(shown), shown.keys()
    for field, text in shown.items():
        value = expected
        for key in field.split("."):
            value = value[key]
        assert (float(text) if isinstance(value, (int, float)) else text) == value, field
    assert float(browser.evaluate("document.getElementById('range-hi-value').textContent")) == pytest.approx(
        expected["ltpdm_max"], rel=1e-3)

    # The plots: a histogram bar per bin, the pair's point on the psychometric curve.
    bins = len(expected["statistics"]["ltpdm"]["histogram"]["counts"])
    assert browser.evaluate("document.querySelectorAll('#histogram rect.bar').length") == bins
    assert browser.evaluate("!!document.getElementById('pair-point')")
    assert not browser.evaluate("!!document.getElementById('display-note')")  # bimba is below the display limit


def test_pair_report_controls_change_the_picture(browser, noisy, tmp_path):
    page = tmp_path / "report.html"
    run_tpdm("report", BIMBA, noisy, "-o", page)
    load(browser, page)
    mapped = browser.screenshot("#view-reference")
    # The map off: the reference is shaded gray, fewer colours.
    browser.evaluate("document.getElementById('map-toggle').click()")
    browser.next_frames()
    plain = browser.screenshot("#view-reference")
    assert difference(mapped, plain) > 0.05
    assert colours(plain)[0] < colours(mapped)[0]
    # The map on again, its range narrowed: the colours move.
    browser.evaluate("document.getElementById('map-toggle').click()")
    browser.evaluate("(() => { const s = document.getElementById('range-hi'); s.value = '200';"
                     " s.dispatchEvent(new Event('input')); })()")
    browser.next_frames()
    narrowed = browser.screenshot("#view-reference")
    assert difference(mapped, narrowed) > 0.05
    # A drag on one view turns both cameras.
    distorted = browser.screenshot("#view-distorted")
    browser.evaluate("""(() => { const c = document.getElementById('view-reference'), r = c.getBoundingClientRect();
        const at = (type, dx) => c.dispatchEvent(new PointerEvent(type, { clientX: r.x + r.width / 2 + dx,
            clientY: r.y + r.height / 2, pointerId: 1, bubbles: true }));
        at('pointerdown', 0); at('pointermove', 120); at('pointerup', 120); })()""")
    browser.next_frames()
    assert difference(distorted, browser.screenshot("#view-distorted")) > 0.05
    assert browser.console_errors() == []


def test_pair_report_says_when_it_simplified_for_display(browser, noisy, tmp_path):
    page = tmp_path / "report.html"
    run_tpdm("report", BIMBA, noisy, "-o", page, "--display-triangles", "2000")
    load(browser, page)
    note = browser.evaluate("document.getElementById('display-note').textContent")
    assert "Simplified for display only" in note and "2,000" in note
    assert float(browser.evaluate("document.getElementById('pixels').dataset.referenceForeground")) > 0.05


def test_table_report_sorts_and_plots_each_metric_against_the_mos(browser, noisy, tmp_path):
    rows = ["model,reference,distorted,mos"]
    for k, amplitude in enumerate(("0.0005", "0.001", "0.002", "0.004")):
        path = tmp_path / f"noise{k}.off"
        run_tpdm("degrade", BIMBA, path, "--noise", amplitude)
        rows.append(f"noise,{BIMBA},{path.name},{k + 1}")
    rows.append(f"smooth,{BIMBA},{noisy},2.5")
    rows.append(f"broken,{BIMBA},missing.off,3")
    manifest = tmp_path / "manifest.csv"
    manifest.write_text("\n".join(rows) + "\n")
    page = tmp_path / "eval.html"
    code, out, err = run_tpdm("eval", manifest, "--metrics", "tpdm,hausdorff", "--report", page, "--json", check=False)
    assert code == 0, err
    result = json.loads(out)
    load(browser, page)

    assert browser.evaluate("document.querySelectorAll('#rows tbody tr').length") == 6
    assert browser.evaluate("document.querySelectorAll('#rows tbody tr.failed').length") == 1
    for column in ("tpdm", "hausdorff_relative"):
        # one point per computed row, and the fitted curve
        assert browser.evaluate(f"document.querySelectorAll('#scatter-{column} circle.point').length") == 5
        assert browser.evaluate(f"!!document.querySelector('#scatter-{column} .curve')")
    caption = browser.evaluate("document.querySelector('figure[data-column=tpdm] figcaption').textContent")
    shown = re.search(r"PLCC (\S+), SROCC (\S+),", caption)
    assert shown, caption
    for k, name in enumerate(("plcc", "srocc")):
        assert float(shown.group(k + 1)) == pytest.approx(result["table"]["all models"]["tpdm"][name], rel=1e-5)

    # A click on the heading sorts by TPDM, ascending; again, descending; the failed row last.
    def column(name):
        return browser.evaluate(f"(() => {{ const i = [...document.querySelectorAll('#rows th')]"
                                f".findIndex((h) => h.dataset.column === '{name}');"
                                " return [...document.querySelectorAll('#rows tbody tr')]"
                                ".map((r) => r.children[i].dataset.value || null); })()")
    values = sorted(r["tpdm"] for r in result["rows"] if r.get("tpdm") is not None)
    browser.evaluate("document.querySelector('#rows th[data-column=tpdm]').click()")
    assert [float(v) for v in column("tpdm")[:5]] == values and column("tpdm")[5] is None
    browser.evaluate("document.querySelector('#rows th[data-column=tpdm]').click()")
    assert [float(v) for v in column("tpdm")[:5]] == values[::-1]
    assert browser.evaluate("document.querySelector('#rows th[data-column=tpdm]').getAttribute('aria-sort')") == \
        "descending"


def test_batch_report_without_mos_has_the_table_only(browser, noisy, tmp_path):
    table = tmp_path / "pairs.csv"
    # Two vertices that no face uses and two edges between faces of opposite orientation: its row's
    # three warnings, as in CSV.
    odd = tmp_path / "odd.off"
    odd.write_text("OFF\n6 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n5 5 5\n6 6 6\n3 0 1 2\n3 0 2 3\n3 1 2 3\n")
    table.write_text(f"reference,distorted,codec\n{BIMBA},{noisy},draco\n{BIMBA},{BIMBA},none\n{odd},{odd},odd\n")
    page = tmp_path / "batch.html"
    run_tpdm("batch", table, "--report", page, "--csv", tmp_path / "rows.csv")
    load(browser, page)
    assert browser.evaluate("document.querySelectorAll('#rows tbody tr').length") == 3
    cells = browser.evaluate("(() => { const i = [...document.querySelectorAll('#rows th')]"
                             ".findIndex((h) => h.dataset.column === 'warnings');"
                             " return [...document.querySelectorAll('#rows tbody tr')].map((r) => r.children[i].textContent); })()")
    import csv
    rows = list(csv.DictReader((tmp_path / "rows.csv").read_text().splitlines()))
    assert cells == [r["warnings"] for r in rows]
    assert cells[0] == "" and cells[2].count(" | ") == 2, cells  # three warnings
    assert cells[2].endswith("odd.off: ignoring 2 vertices that no face uses"), cells
    assert browser.evaluate("document.querySelectorAll('svg circle.point').length") == 0
    assert browser.evaluate("[...document.querySelectorAll('#rows th')].map((h) => h.dataset.column)")[:3] == \
        ["reference", "distorted", "codec"]
