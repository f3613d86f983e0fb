r"""The libraries know nothing of the exam: it is data for them, and lives in studies/."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_no_library_file_mentions_the_exam():
    hits = []
    for pkg in ("planning", "kinematics"):
        for f in sorted((ROOT / pkg).rglob("*.py")):
            for k, line in enumerate(f.read_text().splitlines(), 1):
                if re.search(r"\bexam(?!ple)", line, flags=re.I):
                    hits.append(f"{f.relative_to(ROOT)}:{k}: {line.strip()}")
    assert not hits, "\n".join(hits)


def test_modules_stay_short():
    long = [f"{f.relative_to(ROOT)} ({n} lines)" for pkg in ("planning", "kinematics", "studies")
            for f in (ROOT / pkg).rglob("*.py")
            if (n := len(f.read_text().splitlines())) > 650]
    assert not long, long
