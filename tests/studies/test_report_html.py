r"""REPORT.html in a real headless browser (Debian's ``chromium``).

A small report is built here (the exam, the comparison with one timing repeat, the
animation and one sweep of 2 x 2 points) and opened in Chromium with a check script
injected into a copy of the page: every image (figures and the animation) must load
(natural width > 0), every internal link must resolve to an id, no paragraph may hold
raw Markdown table syntax, every figure must have a caption. A screenshot is saved as
``REPORT.png`` in the output folder. Skipped, with the reason, when chromium is absent
(``.ci/run`` installs it).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--allow-file-access-from-files"]

CHECK = r"""<script>
window.addEventListener('load', () => {
  const r = {images: document.images.length, broken: [], links: 0, bad_links: [],
             raw_markdown: [], figures: 0, uncaptioned: [], loose_images: []};
  for (const img of document.images)
    if (!(img.complete && img.naturalWidth > 0)) r.broken.push(img.getAttribute('src'));
  for (const a of document.querySelectorAll('a[href^="#"]')) {
    r.links++;
    const id = decodeURIComponent(a.getAttribute('href').slice(1));
    if (!document.getElementById(id)) r.bad_links.push(a.getAttribute('href'));
  }
  for (const p of document.querySelectorAll('p'))
    if (/\|\s*:?-{3,}|^\s*\|.*\|\s*$/m.test(p.textContent))
      r.raw_markdown.push(p.textContent.slice(0, 100));
  for (const f of document.querySelectorAll('figure')) {
    r.figures++;
    const c = f.querySelector('figcaption');
    if (!c || !c.textContent.trim()) r.uncaptioned.push(f.querySelector('img').src);
  }
  for (const img of document.images)
    if (!img.closest('figure')) r.loose_images.push(img.getAttribute('src'));
  const pre = document.createElement('pre');
  pre.id = 'check-result';
  pre.textContent = JSON.stringify(r);
  document.body.appendChild(pre);
});
</script>"""


def _chromium(args, timeout=60):
    with tempfile.TemporaryDirectory() as profile:
        return subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={profile}", *args],
                              capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def report(tmp_path_factory, request):
    r"""REPORT.html to check: ``REPORT_HTML=path`` checks a full report (e.g. the one of
    ``python -m studies report``); otherwise a small one is built here."""
    import os

    given = os.environ.get("REPORT_HTML")
    if given:
        return Path(given)
    return _small_report(tmp_path_factory, request.getfixturevalue("exam_comparison"))


def _small_report(tmp_path_factory, exam_comparison):
    from studies.animation import arm_animation
    from studies.compare.run import write_outputs
    from studies.exam.run import run as run_exam
    from studies.report import Stages, report_markdown, write_report
    from studies.sweeps.run import run_named

    out = tmp_path_factory.mktemp("report")
    t0 = time.perf_counter()
    exam = run_exam(out)
    comparison = exam_comparison
    compare = write_outputs(comparison, out)
    motion = arm_animation(comparison, out / "figures")
    sweeps = {"velocity-bounds": run_named("velocity-bounds", out, points=2, workers=1,
                                           progress=False)}
    st = Stages(exam=exam, comparison=comparison, compare=compare, motion=motion,
                sweeps=sweeps)
    path = write_report(out, report_markdown(st, time.perf_counter() - t0))
    return path.with_suffix(".html")


def test_links_to_files_stay_in_the_output_folder(report):
    html = report.read_text()
    for ref in re.findall(r'(?:src|href)="([^"#][^"]*)"', html):
        assert not urlparse(ref).scheme and not ref.startswith(("/", "..")), ref
        assert (report.parent / unquote(ref)).exists(), ref
    assert "np.float64" not in html and "np.int64" not in html


@pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (apt-get install -y "
                    "chromium; .ci/run installs it)")
def test_report_renders_in_a_headless_browser(report):
    page = report.with_name("_check.html")
    page.write_text(report.read_text().replace("</body>", CHECK + "</body>"))
    try:
        dom = _chromium(["--virtual-time-budget=20000", "--dump-dom", page.as_uri()]).stdout
    finally:
        page.unlink()
    m = re.search(r'<pre id="check-result">(.*?)</pre>', dom, re.S)
    assert m, "the check script did not run:\n" + dom[-2000:]
    r = json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&")
                   .replace("&lt;", "<").replace("&gt;", ">"))
    assert r["images"] >= 8 and r["broken"] == [], r
    assert any(s.endswith(".gif") for s in re.findall(r'src="([^"]+)"', report.read_text()))
    assert r["links"] > 10 and r["bad_links"] == [], r
    assert r["raw_markdown"] == [], r
    assert r["figures"] == r["images"] and r["uncaptioned"] == [] and r["loose_images"] == []
    shot = report.with_name("REPORT.png")
    _chromium(["--window-size=1200,3000", "--hide-scrollbars", f"--screenshot={shot}",
               report.as_uri()])
    assert shot.exists() and shot.stat().st_size > 10_000
