"""The certificate (report.pdf) speaks a safety engineer's words, issue 23.

On the sample's PDF (``pdftotext``, the text a reader copies out of it): no campaign.toml key
and no section name, no "the paper", no observer, gamma or actuator-bandwidth content; page 1
carries the verdict, the maximum permissible speed with its basis, the SIMULATED DATA mark (the
sample is the virtual twin's) and ISO 10218-2:2025 with its relation to ISO/TS 15066; the
approval block prints blank lines where the campaign names nobody, never a name. The
engineering report carries what the certificate dropped and cites the source paper by title.
"""

from __future__ import annotations

import contextlib
import io
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from pydantic import BaseModel

from iso15066_report.cli import main
from iso15066_report.io.campaign import campaign as campaign_module  # noqa: F401  (every section)
from iso15066_report.io.recordings.mapping import StrictModel

REPO = Path(__file__).resolve().parents[2]
SAMPLE = REPO / "sample_logs"
#: campaign.toml's sections, as a reader would see one quoted ("[analysis]", "[device.pad]").
SECTIONS = ("campaign", "actuator", "actuators", "controller", "observer", "analysis",
            "validation", "device", "contact", "application", "mapping", "trials")
#: Words of the research report that a certificate must not carry.
RESEARCH = ("the paper", "observer", "gamma", "\u03b3", "HOSM", "Levant", "bandwidth", "Eq. ",
            "twin's", "J_hat", "J_d")


def _models(base: type[BaseModel]) -> set[type[BaseModel]]:
    found = set()
    for sub in base.__subclasses__():
        found |= {sub} | _models(sub)
    return found


def toml_keys() -> set[str]:
    """Every key of every campaign.toml section that is not an ordinary English word (keys
    with an underscore: ``head_transient_limit``, ``force_uncertainty_N``, ...)."""
    keys = {alias or name for model in _models(StrictModel)
            for name, field in model.model_fields.items() for alias in (field.alias,)}
    return {k for k in keys if "_" in k}


def _pdftotext(path: Path) -> str:
    done = subprocess.run(["pdftotext", "-layout", str(path), "-"], capture_output=True,
                          text=True, check=True)
    return done.stdout


@pytest.fixture(scope="module")
def sample(tmp_path_factory: pytest.TempPathFactory) -> dict[str, object]:
    """The sample with an approval block half filled in, both reports as PDF."""
    folder = tmp_path_factory.mktemp("campaign") / "sample"
    shutil.copytree(SAMPLE, folder)
    toml = folder / "campaign.toml"
    text = toml.read_text(encoding="utf-8").replace(
        "simulated = true\n", 'simulated = true\ntested_by = "A. Tester"\n'
                              'tested_date = "2026-01-02"\n', 1)
    toml.write_text(text, encoding="utf-8")
    out = folder.parent / "out"
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        code = main(["analyze", str(folder), "-o", str(out), "--jobs", "2", "-q"])
    return {"code": code, "out": out, "certificate": _pdftotext(out / "report.pdf"),
            "pages": _pdftotext(out / "report.pdf").split("\f"),
            "engineering": _pdftotext(out / "engineering.pdf")}


def test_the_toml_key_list_is_the_real_one() -> None:
    # The check below is only as good as its list: it holds the keys a reader meets.
    keys = toml_keys()
    assert {"head_transient_limit", "force_uncertainty_N", "operating_speed_rpm",
            "force_threshold_fraction", "tested_by", "control_topic"} <= keys


def test_certificate_text_has_no_toml_key_and_no_research_words(sample: dict) -> None:
    text = " ".join(str(sample["certificate"]).split())
    found = sorted(k for k in toml_keys() if re.search(rf"(?<![\w-]){re.escape(k)}(?![\w-])",
                                                       text))
    assert found == []
    sections = re.findall(r"\[(?:%s)[\].]" % "|".join(SECTIONS), text)
    assert sections == []
    assert [w for w in RESEARCH if w.lower() in text.lower()] == []


def test_page_one_has_verdict_speed_basis_mark_and_editions(sample: dict) -> None:
    first = " ".join(str(sample["pages"][0]).split())
    assert "SIMULATED DATA, not a measurement" in first
    assert "Verdict PASS" in first and sample["code"] == 0
    # the speed and its basis in one sentence (issue 22: the skull is for information, the
    # chest's cap at its tested speed sets the maximum; 2450 rpm x 0.168 m/s / 2450 rpm: the
    # lever arm 0.145 m over the 222:1 gear, 2450 / 222 = 11.04 rpm at the joint)
    assert re.search(r"Maximum permissible speed 2450 rpm motor speed \(11\.04 rpm at the joint, "
                     r"0\.168 m/s at the contact point\), set by Chest: capped at the tested "
                     r"speed 2450 rpm \(all trials pass; one-sample tolerance bound 228\.2 N "
                     r"<= 275 N\), because the highest peaks", first)
    # where it holds, and what the head contact point is
    assert "It holds at the tested contact radius (lever arm 0.145 m) and contact direction " \
           "only" in first
    assert ("All 3 assessed contact points pass. For information only (head contact prevented "
            "by design): Skull and forehead.") in first
    # the regions not assessed with the limit of the table used (Face: 65 N, quasi-static,
    # ISO/TS 15066 Table A.2; the head has no transient value)
    assert "Face (65 N), Neck (300 N)" in first
    assert "ISO/TS 15066:2016" in first
    assert "ISO 10218-2:2025" in first and "took in the collaborative-operation content" in first
    # the mark on every page, not only the first
    pages = [p for p in sample["pages"] if p.strip()]
    assert all("SIMULATED DATA, not a measurement" in p for p in pages)
    # one date, with its source
    assert "Date of testing 2026-01-01 (from the recordings" in first
    assert "campaign.toml" not in first


def test_approval_block_prints_blank_lines_never_invented_names(sample: dict) -> None:
    text = " ".join(str(sample["certificate"]).split())
    block = text[text.index("Approval Name Date Signature"):]
    assert block.startswith("Approval Name Date Signature Tested by A. Tester 2026-01-02 "
                            "Reviewed by Approved by")


def test_certificate_has_contents_and_one_page_per_contact_point(sample: dict) -> None:
    pages = [" ".join(p.split()) for p in sample["pages"] if p.strip()]
    contents = next(p for p in pages if p.startswith("Contents") or " Contents " in p)
    for name, verdict in (("Skull and forehead", "CHARACTERISED"), ("Chest", "PASS"),
                          ("Abdomen", "PASS"), ("Pelvis", "PASS")):
        assert f"Contact point: {name}" in contents
        assert sum(f"Contact point: {name} {verdict}" in p for p in pages) == 1
    # the skull's cap says the tested speed and the speed really driven (issue 22 point 5)
    skull = next(p for p in pages if "Contact point: Skull and forehead CHARACTERISED" in p)
    assert "capped at the tested speed 400 rpm, driven at 392 rpm" in skull
    assert "Appendix: inputs and their SHA-256" in pages[-1] or any(
        "Appendix: inputs and their SHA-256" in p for p in pages)


def test_engineering_report_carries_what_the_certificate_dropped(sample: dict) -> None:
    text = " ".join(str(sample["engineering"]).split())
    assert "Torque-sensorless control of a high-ratio, backdrivable Wolfrom-gearbox for safe " \
           "human-centered robotics" in text
    for words in ("Observer comparison", "(Eq. 26)", "Levant", "Bandwidth (Eq. 12-15)",
                  "Next tests", "Settings of campaign.toml"):
        assert words in text, words


def _html_text(path: Path) -> str:
    """The text a reader sees in an HTML report (tags, style and script left out)."""
    from html.parser import HTMLParser

    class _Text(HTMLParser):
        def __init__(self) -> None:
            super().__init__()
            self.parts: list[str] = []
            self._skip = 0

        def handle_starttag(self, tag: str, attrs: object) -> None:
            self._skip += tag in ("style", "script")

        def handle_endtag(self, tag: str) -> None:
            self._skip -= tag in ("style", "script")

        def handle_data(self, data: str) -> None:
            if not self._skip:
                self.parts.append(data)

    parser = _Text()
    parser.feed(path.read_text(encoding="utf-8"))
    return " ".join(" ".join(parser.parts).split())


def test_blockers_are_printed_in_the_standards_words(tmp_path: Path) -> None:
    # Six abdomen trials of the CSV campaign with six reasons not to pass, each of whose lab
    # messages names a campaign.toml key or a model equation: no operating speed, a listed
    # trial absent, no measurement uncertainty, a measured-to-model force tolerance of 1e-6
    # (the twin's forces agree with its model within 0.2 %, not 1e-6), an unreadable trial
    # file, and a speed not determined. The certificate names each in words; the engineering
    # report keeps the lab's message with its key.
    from campaign_fuzz import BASE_TRIALS, copy_trial, sample_config  # tests/ (pyproject)

    folder = tmp_path / "c"
    folder.mkdir()
    config = sample_config()
    for name in BASE_TRIALS:
        copy_trial(folder, name, config)
    gone = BASE_TRIALS[3]
    (folder / gone).unlink()
    (folder / gone.replace(".csv", ".force.csv")).unlink()
    (folder / "abdomen_05000rpm_r1.mcap").write_bytes(b"not an MCAP file")
    toml = folder / "campaign.toml"
    text = toml.read_text(encoding="utf-8")
    text = re.sub(r"force_uncertainty_N = [\d.]+\n", "", text)
    text = text.replace("force_model_tolerance = 0.08", "force_model_tolerance = 1e-06")
    toml.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        main(["analyze", str(folder), "-o", str(out), "--format", "html", "-q"])
    certificate = _html_text(out / "report.html")
    engineering = _html_text(out / "engineering.html")
    assert f"Trial missing: {gone} is listed in the test plan but its recording is absent" \
        in certificate
    assert "No operating speed of the application was given" in certificate
    assert "The measurement uncertainty of the force measuring device is not stated" \
        in certificate
    assert "The measured forces do not agree with the forces expected from the robot's drive" \
        in certificate
    assert "File not accepted: abdomen_05000rpm_r1.mcap could not be assessed" in certificate
    found = sorted(k for k in toml_keys()
                   if re.search(rf"(?<![\w-]){re.escape(k)}(?![\w-])", certificate))
    assert found == []
    assert re.findall(r"\[(?:%s)[\].]" % "|".join(SECTIONS), certificate) == []
    assert "campaign.toml" not in certificate.replace("campaign.toml campaign file", "")
    assert [w for w in RESEARCH if w.lower() in certificate.lower()] == []
    # the lab's own messages, keys and all, are the engineering report's
    assert "[trials] of campaign.toml" in engineering
    assert "operating_speed_rpm" in engineering
    assert "(Eq. 16" in engineering
