"""The recordings: :mod:`.trial` (the one ``Trial`` type), :mod:`.reader` (``read_trial``; a
file's signals by format :mod:`.file_signals`, :mod:`.decoded`, its parameters
:mod:`.trial_params`, its metadata :mod:`.trial_meta` and :mod:`.metadata`), the formats:
:mod:`.mcap_io` (one pass over an MCAP file) with :mod:`.mcap_limits`, :mod:`.mcap_ros2`,
:mod:`.cdr`, :mod:`.cdr_field` and :mod:`.cdr_stream` (ROS 2 CDR messages), :mod:`.mcap_json`,
:mod:`.rosbag2_bag` with :mod:`.bag_limits`, :mod:`.csv_format`, :mod:`.columns` and
:mod:`.field_path` (where a signal is in a message); :mod:`.validate` (a recording fit to be
analysed), :mod:`.align` (device clock offset), :mod:`.writer` and :mod:`.writer_common`
(``write_trial``), :mod:`.pressure_map` (a trial's pressure-film or sensor-matrix map: reader
and writer).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io.campaign`.
"""
