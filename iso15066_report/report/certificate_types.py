"""What the certificate's template prints (``report/templates/certificate.html.j2``): flat rows of
formatted text, built by :mod:`.certificate_view` and :mod:`.contact_page`.

The certificate is the customer's report: the verdict and its basis on page 1, one page per
contact point, the device, the method in short, the approval block and the inputs. Everything
else (observers, actuator, every setting) is in the engineering report (:class:`.view.ReportView`).
"""

from __future__ import annotations

from dataclasses import dataclass

from markupsafe import Markup

from .view import Row


@dataclass(frozen=True)
class ContactRow:
    """Page 1's row of one contact point (until contact points exist: one body region)."""

    anchor: str
    name: str
    location: str
    operating_speed: str
    worst_peak: str  # the force the verdict is about, with U
    force_limit: str
    pressure: str
    pressure_limit: str
    verdict: str


@dataclass(frozen=True)
class RepetitionRow:
    """One trial (repetition) of a contact point's page."""

    trial: str
    speed: str
    repetition: str
    first_impact: str
    reimpact: str
    quasi_static_force: str
    pressure: str
    verdict: str
    role: str


@dataclass(frozen=True)
class ContactPage:
    """The page of one contact point."""

    anchor: str
    name: str
    verdict: str
    reason: str
    notes: tuple[str, ...]
    setup_rows: tuple[Row, ...]
    limit_rows: tuple[Row, ...]
    speed_rows: tuple[Row, ...]
    basis: str  # the permissible speed's basis in one sentence
    repetitions: tuple[RepetitionRow, ...]
    repetitions_note: str
    figure: Markup | None
    figure_caption: str
    pressure_figure: Markup | None
    pressure_caption: str


@dataclass(frozen=True)
class ApprovalRow:
    role: str
    name: str  # empty: a blank line to fill in
    date: str


@dataclass(frozen=True)
class Photo:
    name: str
    data_uri: str  # empty when the campaign folder was not at hand
    sha256: str


@dataclass(frozen=True)
class CertificateView:
    title: str
    campaign_id: str
    simulated: str  # the mark's words, empty for measured data
    identification: tuple[Row, ...]
    verdict: str
    statement: str
    blockers: tuple[str, ...]
    max_speed: str  # one sentence: the speed and its basis
    max_speed_notes: tuple[str, ...]
    contact_rows: tuple[ContactRow, ...]
    contact_note: str
    not_assessed: str
    standards: tuple[Row, ...]
    decision_rule: str
    guard_band: str
    contents: tuple[Row, ...]  # (anchor, title)
    contacts: tuple[ContactPage, ...]
    photos: tuple[Photo, ...]
    device_rows: tuple[Row, ...]
    method_rows: tuple[Row, ...]
    approvals: tuple[ApprovalRow, ...]
    inputs: tuple[tuple[str, str, str], ...]  # file, what it is, SHA-256
    rejected: tuple[Row, ...]
    skipped: tuple[Row, ...]  # files that look like trials but were not read
    software: str
    #: A lab's limits table laxer than the standard: every laxer value, on page 1 (empty: none)
    laxer_limits: str = ""
