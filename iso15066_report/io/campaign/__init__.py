"""The campaign as the lab describes it: :mod:`.campaign` (``campaign.toml`` loaded and checked,
``CampaignConfig``) with :mod:`.campaign_sections` (the section models), :mod:`.campaign_params`
(the actuator, controller and observer sections), :mod:`.campaign_trials` (the trial list),
:mod:`.application` (the application's contact points), :mod:`.config_messages` (pydantic's
errors in the lab's words), :mod:`.campaign_text` (the file written back) and
:mod:`.simulation` (the twin's ``[simulation]`` record); the campaign's files:
:mod:`.discover` (the folder), :mod:`.reader` (``read_trial``: one file read as campaign.toml
says; its signals by format :mod:`.file_signals`, its parameters :mod:`.trial_params`, its
metadata :mod:`.trial_meta`) and :mod:`.validate` (a recording fit to be analysed).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io.ranges`,
:mod:`iso15066_report.io.recordings`.
"""
