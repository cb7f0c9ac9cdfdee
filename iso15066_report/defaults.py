"""The analysis defaults: each number or choice the analysis takes when neither campaign.toml
nor the command line gives one, defined here once with its unit and its reason.

The campaign.toml sections (:mod:`iso15066_report.io.campaign.campaign_sections`), the settings
recorded in metrics.json (:mod:`iso15066_report.assessment.record.campaign`), the analysis functions'
keyword defaults and the command line all import them from here, so a default changed here is
changed everywhere. The allowed ranges of the campaign.toml keys are in
:mod:`iso15066_report.io.ranges`.

Imports nothing of the package: every layer may import it.
"""

from __future__ import annotations

# --- Impacts: what counts as one contact in a force record ---------------------------------

#: [-] an impact begins and ends where the force crosses this fraction of the trial's peak
#: force (``[analysis] force_threshold_fraction``): low enough that the onset is the start of
#: the rise, high enough that the pad's rebound and the baseline's drift stay below it.
THRESHOLD_FRACTION = 0.05
#: [-] ... and the threshold is at least this many standard deviations of the device's noise
#: before contact (``[analysis] noise_multiple``): three sigmas, so that noise alone crosses it
#: about once in a thousand samples.
NOISE_FACTOR = 3.0
#: [s] spans above the threshold closer than this are one impact: a bounce that dips below the
#: threshold and re-crosses it within a tenth of a second is the same contact.
MERGE_GAP = 0.1
#: [s] spans above the threshold shorter than this are noise spikes, not impacts: a contact of
#: a robot with a pad lasts tens of milliseconds at least.
MIN_IMPACT_DURATION = 0.01
#: [s] force this long after an impact's onset is quasi-static: ISO/TS 15066 Annex A applies
#: the transient limits only to contacts up to 0.5 s.
QUASI_STATIC_DELAY = 0.5
#: [s] an observer estimate's baseline is its median over this long before onset (long enough
#: to average the estimate's chatter, short enough to stay in the free motion before contact).
BASELINE_WINDOW = 0.2
#: [s] an impact's window extends this far past the impact's end, for the observer estimate's
#: lag and decay.
TAIL_WINDOW = 0.3

# --- Bands, bounds and decisions -------------------------------------------------------------

#: [-] 1 - alpha is the level of the two-sided confidence and prediction bands and of the
#: lack-of-fit test (``[analysis] alpha``, ``--alpha``): 0.1, 90 %, the source paper's.
ALPHA = 0.1
#: [-] p of the upper tolerance bound the permissible speed stands on, the fraction of contacts
#: it lies above (``[analysis] coverage``, ``--coverage``): 95 %.
DEFAULT_COVERAGE = 0.95
#: [-] 1 - alpha of that bound (``[analysis] confidence``; campaign.toml and the command line
#: default it to 1 - ``alpha``): 90 %.
DEFAULT_CONFIDENCE = 0.90
#: [-] how far the campaign's mean measured-to-model force ratio (Eq. 16) may lie from 1
#: (``[analysis] force_model_tolerance``): the seed paper's twin agrees with its rig within 8 %.
FORCE_MODEL_TOLERANCE = 0.08
#: ILAC-G8:2019 decision rule (``[analysis] decision_rule``): guarded acceptance, a value passes
#: when value + U <= limit, the conservative rule for a safety limit.
DECISION_RULE = "guarded acceptance"
#: Which force limit the permissible speed of skull, forehead and face is derived against
#: (``[analysis] head_transient_limit``): the quasi-static one, since the standard does not
#: permit transient contact with the head.
HEAD_TRANSIENT_LIMIT = "quasi-static"
#: What decides a validation at the operating speed (``[analysis] validation_rule``): every
#: repetition under the decision rule, the measuring labs' practice.
VALIDATION_RULE = "each repetition"
#: The measured force's low-pass (``[analysis] force_filter``): none, the device's samples as
#: recorded, as a measuring lab reports them.
FORCE_FILTER = "none"
#: The force filter's order when ``force_filter = "butterworth"`` names none (``[analysis]
#: force_filter_order``): 2 poles forward and backward, the SAE J211/1 / ISO 6487 CFC filter
#: structure.
FORCE_FILTER_ORDER = 2
#: Correct measured forces to the body's K, F sqrt(K / k_device) (``[analysis]
#: energy_model_correction``): off, the forces as measured.
ENERGY_MODEL_CORRECTION = False

# --- Pressure maps ---------------------------------------------------------------------------

#: [m^2] window of a pressure map's smoothed peak: 1 cm^2, about the 1.4 cm x 1.4 cm flat probe
#: the pressure limits of ISO/TS 15066 come from (a single small cell is not what they describe).
PRESSURE_SMOOTHING_AREA = 1.0e-4

# --- Clock alignment of the force device and the controller ---------------------------------

#: [s] half-width of the clock alignment's search window (``[validation] max_clock_offset``):
#: wide enough for two clocks set by hand or by network time, narrow enough that the force
#: record is not matched to another impact of the same record.
MAX_CLOCK_OFFSET = 0.5
#: [-] smallest normalised cross-correlation the clock alignment accepts (``[validation]
#: min_alignment_correlation``); the twin's records score 0.996 or more.
MIN_ALIGNMENT_CORRELATION = 0.5
#: [-] an offset at which the two records overlap less than this fraction of the force record
#: scores 0: below half, a correlation stands on too few samples to be trusted.
MIN_ALIGNMENT_OVERLAP = 0.5

# --- The plan of the next tests -----------------------------------------------------------

#: Design trials per region beyond the bracket and the confirmation (``plan --budget``): six,
#: two design points of three repetitions.
DEFAULT_BUDGET = 6
#: Trials per bracket and design point (``plan --repetitions``): three per point, what labs do
#: and the fewest a measuring point is assessed on without a flag.
DEFAULT_REPETITIONS = 3
#: Trials of the confirmation set (``plan --confirmation-repetitions``), the default and the
#: least: a validation at the operating speed needs three assessed repetitions.
MIN_CONFIRMATION = 3

# --- Cross-validation (tune, calibrate) -----------------------------------------------------

#: Folds of the cross-validation by trial of ``tune`` and ``calibrate``: five, so that each fold
#: holds out a fifth of a campaign's trials.
FOLDS = 5
