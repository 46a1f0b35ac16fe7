"""The paper study's outputs are unchanged by speed work: every CSV byte for byte.

The checksums in ``data/paper_csv_sha256.json`` were recorded before the
speed work of issue 13 with the study's defaults; this test runs the same
study (about a minute on 2 workers) and compares.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from dualarm_opt.study import run_paper_study

RECORDED = Path(__file__).parent / "data" / "paper_csv_sha256.json"


def test_the_paper_study_writes_the_recorded_csv_files(tmp_path) -> None:
    recorded = json.loads(RECORDED.read_text())["files"]
    study = run_paper_study(tmp_path / "paper", workers=2)
    written = {p.name: hashlib.sha256(p.read_bytes()).hexdigest()
               for p in study.out_dir.glob("*.csv")}
    assert sorted(written) == sorted(recorded)
    changed = sorted(name for name in recorded if written[name] != recorded[name])
    assert not changed, f"these outputs changed: {', '.join(changed)}"
