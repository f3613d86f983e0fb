r"""``python -m studies exam``'s outputs: JSON, Markdown, errata copy, links inside the folder."""

import json
import re

from studies.exam.run import ERRATA, run


def test_run_writes_json_markdown_and_the_errata_copy(tmp_path):
    out = run(tmp_path, figures=False, ledger=False)   # the ledger has its own meta-test
    assert json.loads((tmp_path / "exam.json").read_text()).keys() == out.json.keys()
    assert (tmp_path / "exam.md").read_text() == out.markdown
    assert (tmp_path / "errata.md").read_text() == ERRATA.read_text() == out.errata
    links = re.findall(r"\]\(([^)]+)\)", out.markdown)
    assert links and all(not (ln.startswith("..") or "://" in ln) for ln in links)
    # compare.md is written by `python -m studies compare` into the same folder
    assert all((tmp_path / ln).exists() for ln in links if ln != "compare.md")
    assert "errata.md" in links
