"""The documentation says what the files say: case counts, no machine paths."""
import re
import sys
from pathlib import Path

TOOLS = Path(__file__).resolve().parent.parent
REPO = TOOLS.parent
sys.path.insert(0, str(TOOLS))

import validation_table  # noqa: E402


def test_validation_md_matches_the_cases():
    assert validation_table.check(REPO / "VALIDATION.md") == []


def test_readme_case_count():
    n = len(list((REPO / "inputs" / "validation").glob("*.in")))
    text = (REPO / "README.md").read_text()
    m = re.search(r"Every case in `inputs/validation/` \((\d+) short runs", text)
    assert m and int(m.group(1)) == n, f"README.md must say ({n} short runs"


def test_no_machine_paths_in_docs():
    for name in ("README.md", "STUDY.md", "VALIDATION.md", "tools/README.md", "inputs/in.percolate",
                 "inputs/in.excited", "tools/sweeps.toml"):
        text = (REPO / name).read_text()
        # (`/work/shared` is the documented last fallback of the shared-files lookup)
        hits = [l for l in text.splitlines()
                if re.search(r"(^|[\s`(\"'])/(work|home|root|tmp)/", l.replace("/work/shared", ""))]
        assert not hits, f"{name}: machine paths: {hits[:3]}"


def test_readme_thread_claim_matches_the_code():
    src = (REPO / "src" / "force" / "pair.rs").read_text()
    m = re.search(r"\.unwrap_or\((\d+)\)\s*\}\)\s*\}", src)
    assert m, "parallel_min_pairs default not found in src/force/pair.rs"
    n = int(m.group(1))
    assert f"{n:,}" in (REPO / "README.md").read_text(), f"README.md must give the serial threshold {n:,}"
