"""The campaign as the lab describes it: :mod:`.campaign` (``campaign.toml`` loaded and checked,
``CampaignConfig``) with :mod:`.campaign_sections` (the section models), :mod:`.campaign_params`
(the actuator, controller and observer sections), :mod:`.campaign_trials` (the trial list),
:mod:`.application` (the application's contact points), :mod:`.config_messages` (pydantic's
errors in the lab's words) and :mod:`.campaign_text` (the file written back);
:mod:`.ranges` (every key's range), :mod:`.units` and :mod:`.mapping` (which field is which
signal, conversion to SI), :mod:`.simulation` (the twin's ``[simulation]`` record),
:mod:`.discover` (the campaign folder's files).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io.recordings`.
"""
