"""Set-up photos of ``[campaign] photos`` (issue 23): image files in the campaign folder,
embedded in the certificate with their SHA-256 in its appendix; anything that is not a PNG
or JPEG regular file inside the folder is a one-line error naming the file, before any trial
is read."""

from __future__ import annotations

import base64
import hashlib
import io
import os
import shutil
from pathlib import Path

import pytest
from PIL import Image

from iso15066_report.assessment.impacts.photos import checked_photos, media_type
from iso15066_report.errors import CampaignConfigError
from iso15066_report.io.ranges import MAX_PHOTO_BYTES

REPO = Path(__file__).resolve().parents[2]
CSV_CAMPAIGN = REPO / "tests" / "csv_campaign"


def _png(path: Path, colour: tuple[int, int, int] = (200, 30, 30)) -> bytes:
    buffer = io.BytesIO()
    Image.new("RGB", (8, 6), colour).save(buffer, format="PNG")
    path.write_bytes(buffer.getvalue())
    return buffer.getvalue()


def test_a_photo_in_the_folder_is_hashed_and_the_others_are_refused(tmp_path: Path) -> None:
    folder = tmp_path / "campaign"
    (folder / "photos").mkdir(parents=True)
    data = _png(folder / "photos" / "rig.png")
    toml = folder / "campaign.toml"
    assert checked_photos(["photos/rig.png"], folder, toml) == [
        ("photos/rig.png", hashlib.sha256(data).hexdigest())]
    _png(tmp_path / "outside.png")
    (folder / "link.png").symlink_to(tmp_path / "outside.png")
    (folder / "notes.txt").write_text("not an image")
    (folder / "huge.png").write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(MAX_PHOTO_BYTES))
    cases = {
        "../outside.png": "give a path relative to the campaign folder",
        str(tmp_path / "outside.png"): "give a path relative to the campaign folder",
        "link.png": "leads outside the campaign folder",
        "missing.png": "no such file in the campaign folder",
        "photos": "not a regular file",
        "notes.txt": "not a PNG or JPEG image",
        "huge.png": f"more than the {MAX_PHOTO_BYTES} a photo may have",
    }
    for name, problem in cases.items():
        with pytest.raises(CampaignConfigError) as error:
            checked_photos([name], folder, toml)
        message = str(error.value)
        assert message.startswith(f"{toml}: [campaign] photos: {name!r}: ") and problem in message
        assert "\n" not in message
    with pytest.raises(CampaignConfigError, match="listed twice"):
        checked_photos(["photos/rig.png", "./photos/rig.png"], folder, toml)
    assert media_type(b"\xff\xd8\xff\xe0") == "image/jpeg"


def test_the_certificate_embeds_the_photo_and_lists_its_sha256(tmp_path: Path) -> None:
    import contextlib

    from iso15066_report.cli import main

    folder = tmp_path / "campaign"
    shutil.copytree(CSV_CAMPAIGN, folder)
    data = _png(folder / "setup.png")
    toml = folder / "campaign.toml"
    toml.write_text(toml.read_text(encoding="utf-8").replace(
        "simulated = true\n", 'simulated = true\nphotos = ["setup.png"]\n', 1), encoding="utf-8")
    out = tmp_path / "out"
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        main(["analyze", str(folder), "-o", str(out), "--format", "html", "--report",
              "certificate", "-q"])
    html = (out / "report.html").read_text(encoding="utf-8")
    assert f'src="data:image/png;base64,{base64.b64encode(data).decode()}"' in html
    sha = hashlib.sha256(data).hexdigest()
    assert f'<td class="trial">setup.png</td><td>photo</td><td class="hash">{sha}</td>' in html
    assert not (out / "engineering.html").exists()  # --report certificate: that one only
    # A photo changed after the analysis is never embedded under the old hash.
    from iso15066_report.assessment.record import Analysis
    from iso15066_report.report.certificate_view import build_certificate

    analysis = Analysis.from_json((out / "metrics.json").read_text(encoding="utf-8"))
    _png(folder / "setup.png", (0, 0, 0))
    (photo,) = build_certificate(analysis, folder).photos
    assert photo.data_uri == "" and photo.sha256 == sha
    os.remove(folder / "setup.png")
