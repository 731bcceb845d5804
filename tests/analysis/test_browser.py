"""The reports in a real browser: Debian's headless chromium (docker/install-deps.sh).

Each report page is loaded from disk with a checker script added before its content (the
page's own HTML is otherwise unchanged). After the load event the checker records, into the
DOM that ``--dump-dom`` prints: whether the page rendered (a title, sections, a non-zero
height), every <img> that failed to decode (naturalWidth 0 after load), every internal link
(href="#id") whose target id does not exist, and every error event or console.error /
console.warn call. Chromium's own console log (--enable-logging=stderr) must hold no error
either, and a screenshot of the page must not be blank.
"""
import json
import os
import re
import shutil
import subprocess
import tempfile

import numpy as np
import pytest

from uamc_analysis import report

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]

CHECKER = r"""<script>
window.__uamc = {errors: [], console: []};
window.addEventListener('error', function (e) {
  window.__uamc.errors.push(String(e.message || (e.target && (e.target.src || e.target.href))
                                   || 'error event'));
}, true);
['error', 'warn'].forEach(function (k) {
  var orig = console[k];
  console[k] = function () {
    window.__uamc.console.push(k + ': ' + Array.prototype.join.call(arguments, ' '));
    orig.apply(console, arguments);
  };
});
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var bad = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); })
                .map(function (i) { return i.alt || i.src.slice(0, 60); });
  var links = Array.prototype.slice.call(document.querySelectorAll('a[href^="#"]'));
  var dead = links.map(function (a) { return a.getAttribute('href').slice(1); })
                  .filter(function (id) { return !document.getElementById(id); });
  var r = {title: document.title, h2: document.querySelectorAll('h2').length,
           height: document.body.scrollHeight, images: imgs.length, undecoded: bad,
           links: links.length, dead_links: dead, errors: window.__uamc.errors,
           console: window.__uamc.console};
  var pre = document.createElement('pre');
  pre.id = 'uamc-browser-check';
  pre.textContent = 'UAMC-' + 'CHECK' + JSON.stringify(r) + 'UAMC-' + 'END';
  document.body.appendChild(pre);
});
</script>"""


def chromium(args, profile, timeout=240):
    assert os.access(CHROMIUM, os.X_OK), (
        "Debian's chromium is needed for the browser test (docker/install-deps.sh installs "
        "it)")
    cmd = [CHROMIUM, *FLAGS, f"--user-data-dir={profile}", "--enable-logging=stderr",
           "--v=0", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def open_in_browser(page: str):
    """Loads ``page`` (an index.html) with the checker; returns (check dict, stderr)."""
    html = open(page, encoding="utf-8").read()
    assert "<head>" in html
    d = tempfile.mkdtemp(prefix="uamc_browser_")
    try:
        checked = os.path.join(os.path.dirname(page), "index.checked.html")
        with open(checked, "w", encoding="utf-8") as fh:
            fh.write(html.replace("<head>", "<head>" + CHECKER, 1))
        r = chromium(["--dump-dom", "file://" + checked], os.path.join(d, "profile"))
        m = re.search(r"UAMC-CHECK(.*?)UAMC-END", r.stdout, re.S)
        assert m, f"the checker did not run (exit {r.returncode}):\n{r.stderr[-3000:]}"
        res = json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&")
                         .replace("&lt;", "<").replace("&gt;", ">"))
        shot = os.path.join(d, "shot.png")
        r2 = chromium([f"--screenshot={shot}", "--window-size=1280,2000",
                       "--hide-scrollbars", "file://" + page], os.path.join(d, "profile2"))
        assert os.path.exists(shot), f"no screenshot (exit {r2.returncode}):\n{r2.stderr[-2000:]}"
        import matplotlib.image as mpimg
        img = mpimg.imread(shot)
        res["screenshot_std"] = float(np.std(img[..., :3]))
        return res, r.stderr + r2.stderr
    finally:
        shutil.rmtree(d, ignore_errors=True)


def console_messages(stderr: str):
    """Chromium's log lines of page console messages (a report has no script, so any
    message, an uncaught exception included, is a fault)."""
    return [ln for ln in stderr.splitlines() if ":CONSOLE" in ln]


def build(tmp_path_factory, *args):
    out = tmp_path_factory.mktemp("browser")
    assert report.main([*args, "-o", str(out), "--n-boot", "100", "--sobol-boot", "100"]) == 0
    return str(out / "index.html"), json.load(open(out / "summary.json"))


@pytest.mark.parametrize("kind", ["campaign", "tune"])
def test_report_renders_in_chromium_with_every_image_decoded_and_every_link_resolved(
        kind, files, tmp_path_factory):
    args = [files["campaign"], "--compare", files["campaign_other"]] if kind == "campaign" \
        else [files["tune"]]
    page, summary = build(tmp_path_factory, *args)
    res, stderr = open_in_browser(page)
    assert res["title"].startswith("Campaign report" if kind == "campaign" else
                                   "Tuning report")
    assert res["h2"] >= 3 and res["height"] > 2000          # it rendered, and is long
    assert res["images"] == len(summary["figures"]) > 0     # every figure is an <img>
    assert res["undecoded"] == [], f"images that did not decode: {res['undecoded']}"
    assert res["links"] >= res["h2"] and res["dead_links"] == [], res["dead_links"]
    assert res["errors"] == [] and res["console"] == [], (res["errors"], res["console"])
    assert console_messages(stderr) == []
    assert res["screenshot_std"] > 0.02                      # not a blank page


def test_the_checker_catches_a_broken_image_a_dead_link_and_a_script_error(tmp_path):
    # The same checks on a page with each fault planted: they must all be reported.
    page = tmp_path / "index.html"
    page.write_text(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>bad</title></head><body>"
        "<h2 id=\"a\">a</h2><a href=\"#a\">ok</a><a href=\"#nowhere\">dead</a>"
        "<img alt=\"broken\" src=\"data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAA\">"
        "<script>undefined_function();</script></body></html>", encoding="utf-8")
    res, stderr = open_in_browser(str(page))
    assert res["undecoded"] == ["broken"]
    assert res["dead_links"] == ["nowhere"]
    assert any("undefined_function" in e for e in res["errors"])
    assert any("undefined_function" in ln for ln in console_messages(stderr))
