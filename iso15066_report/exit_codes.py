"""Exit codes of the ``iso15066-report`` command line, one place for all sub-commands.

A campaign that cannot be signed is not a success: only a validated PASS exits 0.
"""

from __future__ import annotations

#: Every assessed region validated at the operating speed, every check made.
EXIT_PASS = 0
#: A region fails (a limit exceeded, or the operating speed above the permissible speed), or
#: NOT PERMISSIBLE (an operating speed on a head contact point without prevention by design).
EXIT_FAIL = 1
#: An input file rejected or a listed trial missing, nothing assessed, or a usage or
#: campaign.toml error.
EXIT_INPUT = 2
#: An internal error (a bug): rerun with --debug and report the traceback.
EXIT_INTERNAL = 3
#: INCOMPLETE: nothing fails, but something a PASS needs is missing or not trustworthy.
EXIT_INCOMPLETE = 4
#: CHARACTERISED: complete and nothing fails, but no operating speed was given to validate.
EXIT_CHARACTERISED = 5

#: The text ``--help`` prints (the README repeats it).
EXIT_CODES_HELP = """\
exit codes:
  0  PASS: every assessed region validated at the operating speed, every check made
  1  FAIL: a region fails (a limit exceeded, or the operating speed above the permissible speed);
     or NOT PERMISSIBLE: an operating speed on a head contact point (skull, forehead, face:
     transient contact not permissible, ISO/TS 15066 A.3.2) without [application]
     head_contact_prevented_by_design stating why head contact cannot happen
  2  an input file was rejected or a listed trial is missing (the report is still written and
     names it), no region could be assessed, or a usage or campaign.toml error
  3  internal error (rerun with --debug)
  4  INCOMPLETE: nothing fails, but something a PASS needs is missing (a check not made, an
     implausible measurement, the maximum permissible speed not determined)
  5  CHARACTERISED: nothing fails, but campaign.toml gives no operating speed to validate
"""
