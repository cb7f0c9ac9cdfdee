"""Turn an :class:`~iso15066_report.assessment.record.Analysis` into the certificate's view.

The certificate is what a lab hands its customer (``report.html`` / ``report.pdf``): page 1
the verdict, the maximum permissible speed with its basis in one sentence, the contact points,
the blockers, the standards; then one page per contact point, the device and its calibration,
the method in short, the approval block and the inputs with their SHA-256. It speaks the
standard's words: no observer, actuator-bandwidth or settings content (that is the
engineering report's, :mod:`.assemble`). Selects and formats; never recomputes.
"""

from __future__ import annotations

import base64
from pathlib import Path, PurePosixPath

from markupsafe import Markup

from ..assessment.impacts.uncertainty import guard_band_words
from ..assessment.record import Analysis
from .assemble import application_rows, utc_time
from .certificate_blockers import certificate_blockers, plain_words
from .certificate_types import ApprovalRow, CertificateView, Photo
from .contact_page import basis_words, contact_page, contact_row
from .max_speed_view import holds_at_words, max_speed_notes, not_determined_words
from .method_view import RULES, STANDARD, VALIDATION_RULES, device_rows, filter_text
from ..core.standard.limits_compare import deviation_words
from ..core.standard import speed_axis
from .speed_words import (ENERGY_MODEL_NOT_AVAILABLE, EXTRAPOLATED_MARK, PROVISIONAL_WORDS,
                          region_name, tolerance_level)
from .view import MISSING, Row, number, speed_number

TITLE = "Collision test report: power and force limiting"
SIMULATED = "SIMULATED DATA, not a measurement"
#: ISO 10218-2:2025 and ISO/TS 15066:2016, as the certificate names them (conservative: the
#: report applies the 2016 values and claims nothing else of the 2025 edition).
STANDARDS: tuple[Row, ...] = (
    ("ISO/TS 15066:2016", "Robots and robotic devices: Collaborative robots. The body regions "
                          "and the force and pressure limits (Annex A) applied in this report."),
    ("ISO 10218-2:2025", "Robotics: Safety requirements, Part 2: Industrial robot applications "
                         "and robot cells. This edition took in the collaborative-operation "
                         "content of ISO/TS 15066:2016, its body-region limits among it; this "
                         "report applies the limits table named under Method and claims no "
                         "other conformity with ISO 10218-2:2025."),
    ("ILAC-G8:2019", "Guidelines on decision rules and statements of conformity: the decision "
                     "rule applied to each measured value."),
)


def _date(analysis: Analysis) -> str:
    """One date of testing, with its source (the recordings); the campaign file's own date
    only when it differs from them, said so."""
    campaign = analysis.campaign
    stated = dict(campaign.fields).get("date", "")
    if campaign.start_time_ns is None:
        return f"{stated} (as stated by the lab; the recordings carry no time)" if stated \
            else "not recorded"
    first, last = utc_time(campaign.start_time_ns), utc_time(campaign.end_time_ns)
    text = (f"{campaign.date} (from the recordings: first trial {first[11:]}, last "
            f"{last[11:] if last[:10] == first[:10] else last})")
    if stated and stated != campaign.date:
        text += f"; the campaign file states {stated}, which differs from the recordings"
    return text


def _identification(analysis: Analysis) -> tuple[Row, ...]:
    campaign = analysis.campaign
    fields = dict(campaign.fields)
    device = analysis.parameters.device
    rows: list[Row] = [("Campaign", campaign.id)]
    rows += [(label, value) for label, value in application_rows(analysis)
             if label == "Application"]
    if fields.get("site"):
        rows.append(("Test site", fields["site"]))
    rows.append(("Measuring device", ", ".join(filter(None, (
        device.name or campaign.device, f"serial {device.serial}" if device.serial else ""))) or
        MISSING))
    rows.append(("Date of testing", _date(analysis)))
    if fields.get("operator"):
        rows.append(("Operator", fields["operator"]))
    return tuple(rows)


def max_speed_sentence(analysis: Analysis) -> str:
    """The maximum permissible speed and its basis, in one sentence."""
    overall = analysis.overall
    if analysis.actuators:
        text = " ".join(
            f"Actuator {a.name}: " + _sentence(analysis, a.overall.motor_speed_rpm,
                                               a.overall.load_speed_rpm,
                                               a.overall.contact_speed,
                                               a.overall.limiting_region, a.name)
            for a in analysis.actuators)
        found = any(a.overall.motor_speed_rpm is not None for a in analysis.actuators)
    else:
        text = _sentence(analysis, overall.motor_speed_rpm, overall.load_speed_rpm,
                         overall.contact_speed, overall.limiting_region, None)
        found = overall.motor_speed_rpm is not None
    # where it holds: the tested contact radius and direction, nowhere else
    return text + (f" It holds {holds_at_words(analysis)}." if found else "")


def _sentence(analysis: Analysis, motor: float | None, load: float | None,
              contact: float | None, limiting: str | None, actuator: str | None) -> str:
    overall = analysis.overall
    if motor is None:
        return f"Maximum permissible speed {not_determined_words(analysis)}."
    region = next((r for r in analysis.regions if r.key == limiting
                   and (actuator is None or r.actuator == actuator)), None)
    mark = EXTRAPOLATED_MARK if overall.extrapolated else ""
    if speed_axis.is_contact():  # the robot's contact speed: no actuator, nothing converted
        head = (f"Maximum permissible speed {speed_number(motor)}{mark} at the contact point"
                f"{PROVISIONAL_WORDS if overall.provisional else ''}, set by "
                f"{region_name(limiting) if limiting else MISSING}")
        return head + "." if region is None else plain_words(
            f"{head}: {basis_words(analysis, region).rstrip('.')}.")
    head = (f"Maximum permissible speed {number(motor, 0, 'rpm')}{mark} motor speed"
            f"{PROVISIONAL_WORDS if overall.provisional else ''} "
            f"({number(load, 2, 'rpm')} at the joint, {number(contact, 3, 'm/s')} at the "
            f"contact point), set by {region_name(limiting) if limiting else MISSING}")
    if region is None:
        return head + "."
    return plain_words(f"{head}: {basis_words(analysis, region).rstrip('.')}.")


def _statement(analysis: Analysis) -> str:
    # a head contact point the application keeps out of reach by design is for information:
    # not counted as passing, named as such
    information = [r.name for r in analysis.regions if r.information_only]
    also = (f" For information only (head contact prevented by design): "
            f"{', '.join(information)}." if information else "")
    assessed = [r for r in analysis.regions if r.verdict != "NOT ASSESSED"
                and not r.information_only]
    # FAIL, and any failing verdict a rule adds (e.g. head contact NOT PERMISSIBLE)
    failing = [r.name for r in assessed
               if r.verdict not in ("PASS", "NOT ASSESSED", "CHARACTERISED")]
    verdict = analysis.overall.verdict
    if not assessed:
        return "No contact point was assessed." + also
    if failing:
        return f"{len(failing)} of {len(assessed)} contact points do not pass: " \
               f"{', '.join(failing)}." + also
    if verdict == "PASS":
        return f"All {len(assessed)} assessed contact points pass." + also
    if verdict == "CHARACTERISED":
        return ("No contact point fails; without an operating speed the campaign "
                "characterises the permissible speeds, it validates no application." + also)
    return "No contact point fails, but the campaign cannot pass for the reasons below." + also


def _method_rows(analysis: Analysis) -> tuple[Row, ...]:
    settings = analysis.parameters.settings
    edition = settings.limits_edition or STANDARD
    return (
        ("Limits", f"{edition} ({settings.limits_file or 'built in'}"
                   f"{', SHA-256 ' + settings.limits_sha256 if settings.limits_sha256 else ''})"),
        ("Peak force", "the highest sample of the measuring device within each impact; "
                       f"force filter: {filter_text(settings)}"),
        ("Transient and quasi-static", f"up to {settings.quasi_static_delay:g} s after the "
                                       "onset of a contact the transient limit applies, after "
                                       "it the quasi-static limit"),
        ("Pressure", f"the peak over {1e4 * settings.pressure_smoothing_area:g} cm² of the "
                     "pressure map, against the limit of the body location"),
        ("Decision rule", RULES.get(settings.decision_rule, settings.decision_rule)),
        ("Verdict of a contact point", "every impact (first impact and re-impacts) of every "
                                       "trial the verdict is about, for force and pressure, "
                                       "each against its limit with the decision rule; the "
                                       "force after 0.5 s against the quasi-static limit; "
                                       "trials above the operating speed (or all trials "
                                       "without one) are characterisation: shown, used for "
                                       "the permissible speed only, not failing the verdict"),
        ("Speed of a trial", "the speed of the robot at the contact point in mm/s, as set "
                             "for the trial (no motor signals are recorded)"
         if speed_axis.is_contact() else
         "the lower of the commanded motor speed and the speed measured "
         "before contact (conservative); more than 3 % apart is noted, "
         "more than 10 % apart the trial is not assessed"),
        ("Maximum permissible speed",
         f"from a speed sweep: where the one-sided upper tolerance bound "
         f"({tolerance_level(analysis)}) of the peak forces reaches the limit, for each "
         "trial's first impact and for its highest peak, the lower of the two; each from the "
         "lower of two straight-line models that fit the data. Where the data do not support "
         "a line, a tested speed where every trial passes and the one-sample tolerance bound "
         "of the highest peaks is under the limit, at the lowest speed its trials were "
         "driven at; never at or above a tested speed where a trial fails. It holds "
         f"{holds_at_words(analysis)}"),
        *((("Validation at the operating speed",
             VALIDATION_RULES.get(settings.validation_rule, settings.validation_rule)),)
          if any(r.campaign_kind == "validation" for r in analysis.regions) else ()),
        ("Energy model", ENERGY_MODEL_NOT_AVAILABLE + "; the measured speed governs"
         if speed_axis.is_contact() else
         "the speed of the energy model of ISO/TS 15066 Annex A, for "
         "information: it assumes a free body, not one backed by a rigid "
         "surface, so it lies above the speed measured against the test's "
         "grounded pad; the measured speed governs"),
    )


def _not_assessed(analysis: Analysis) -> str:
    """The body regions not assessed, each with the force limit of the limits table used
    that its contacts would be judged against."""
    limits = dict(analysis.overall.not_assessed_limits)
    return ", ".join(region_name(k) + (f" ({number(limits[k], 0, 'N')})" if k in limits else "")
                     for k in analysis.overall.regions_not_assessed) or "none"


def _photos(analysis: Analysis, campaign_folder: Path | None) -> tuple[Photo, ...]:
    from ..assessment.impacts.photos import media_type

    sha = {f.path: f.sha256 for f in analysis.inputs if f.status == "photo"}
    photos = []
    for name in analysis.campaign.photos:
        uri: str = ""
        if campaign_folder is not None:
            path = campaign_folder / PurePosixPath(name)
            data = path.read_bytes() if path.is_file() else b""
            import hashlib

            if data and hashlib.sha256(data).hexdigest() == sha.get(name):
                # Markup: base64 text made here, never cut by the templates' long-word breaks
                uri = Markup(f"data:{media_type(data[:16])};base64,"
                             + base64.b64encode(data).decode("ascii"))
        photos.append(Photo(name, uri, sha.get(name, MISSING)))
    return tuple(photos)


_WHAT = {"analysed": "trial", "rejected": "rejected", "configuration": "campaign file",
         "limits": "limits table", "photo": "photo"}


def build_certificate(analysis: Analysis, campaign_folder: Path | None = None
                      ) -> CertificateView:
    """Everything the certificate prints, as formatted text."""
    regions = [(i, r) for i, r in enumerate(analysis.regions)]
    contacts = tuple(contact_page(analysis, r, i) for i, r in regions)
    version = next((v.version for v in analysis.versions if v.name == "iso15066-report"), "")
    settings = analysis.parameters.settings
    contents: list[Row] = [("verdict", "Verdict and maximum permissible speed"),
                           ("device", "Measuring device and calibration")]
    contents += [(c.anchor, f"Contact point: {c.name}") for c in contacts]
    contents += [("method", "Method"),
                 ("approval", "Approval"), ("inputs", "Appendix: inputs and their SHA-256")]
    return CertificateView(
        title=TITLE,
        campaign_id=analysis.campaign.id,
        simulated=SIMULATED if analysis.campaign.simulated else "",
        identification=_identification(analysis),
        verdict=analysis.overall.verdict,
        statement=_statement(analysis),
        blockers=certificate_blockers(analysis.overall.blockers),
        max_speed=max_speed_sentence(analysis),
        max_speed_notes=tuple(plain_words(n) for n in max_speed_notes(analysis, point=False)),
        contact_rows=tuple(contact_row(analysis, r, i) for i, r in regions),
        contact_note=("Worst peak: the highest peak force (first impact or re-impact) of the "
                      "trials the verdict is about, with the expanded uncertainty U (k = 2) of "
                      "the measuring device."),
        not_assessed=_not_assessed(analysis),
        standards=STANDARDS,
        decision_rule=RULES.get(settings.decision_rule, settings.decision_rule),
        guard_band=guard_band_words(settings, analysis.parameters.device),
        contents=tuple(contents),
        contacts=contacts,
        photos=_photos(analysis, campaign_folder),
        device_rows=device_rows(analysis.parameters.device),
        method_rows=_method_rows(analysis),
        approvals=tuple(ApprovalRow(role, name, date)
                        for role, name, date in analysis.campaign.approvals)
        or tuple(ApprovalRow(role, "", "") for role in ("Tested by", "Reviewed by",
                                                          "Approved by")),
        inputs=tuple((f.path, _WHAT.get(f.status, f.status), f.sha256 or MISSING)
                     for f in analysis.inputs),
        rejected=tuple((r.path, plain_words(r.reason)) for r in analysis.rejected),
        skipped=tuple((f.path, plain_words(f.reason)) for f in analysis.skipped),
        software=f"iso15066-report {version}".strip(),
        laxer_limits="; ".join(deviation_words(d) for d in settings.limits_laxer),
    )
