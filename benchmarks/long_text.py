"""PDF layout time of long text from campaign.toml (issue 14: one 10,000-character word took
WeasyPrint 226 s; 1 MB over 36 min).

Run: ``python3 benchmarks/long_text.py``

The six clean abdomen trials of ``sample_logs`` are analysed once; the PDF is then rendered
with no notes (the baseline of this run) and with 4000 characters of notes (campaign.toml's
bound) as one word and as 800 short words. Printed: seconds each and the ratio to the baseline.
The title page's table has a fixed layout and long words get break opportunities
(``report/text.py``); before, the same 4000 characters took about 60 s (about 12x).
"""

from __future__ import annotations

import dataclasses
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT))

from campaign_fuzz import BASE_TRIALS, copy_trial, sample_config  # noqa: E402

from iso15066_report.assessment.campaign.pipeline import analyze  # noqa: E402
from iso15066_report.report.render import render_pdf  # noqa: E402


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="iso15066-longtext-") as tmp:
        folder = Path(tmp) / "campaign"
        folder.mkdir()
        config = sample_config()
        for name in BASE_TRIALS:
            copy_trial(folder, name, config)
        analysis = analyze(folder)
        cases = [("no notes (baseline)", ""), ("one 4000-character word", "N" * 4000),
                 ("800 words, 4000 characters", "word " * 800)]
        render_pdf(analysis, Path(tmp) / "warm-up.pdf")  # imports and fonts, not timed
        baseline = None
        for label, notes in cases:
            campaign = dataclasses.replace(analysis.campaign,
                                           fields=analysis.campaign.fields + (("notes", notes),))
            start = time.perf_counter()
            render_pdf(dataclasses.replace(analysis, campaign=campaign), Path(tmp) / "r.pdf")
            seconds = time.perf_counter() - start
            baseline = baseline or seconds
            print(f"{label:<28} {seconds:6.2f} s   x {seconds / baseline:.2f} of the baseline")


if __name__ == "__main__":
    main()
