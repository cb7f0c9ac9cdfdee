"""The recordings, whatever campaign they belong to: :mod:`.trial` (the one ``Trial`` type),
:mod:`.mapping` and :mod:`.units` (which field is which signal, conversion to SI),
:mod:`.decoded` and :mod:`.metadata` (a decoded file and its ``iso15066`` record), the formats:
:mod:`.mcap_io` (one pass over an MCAP file) with :mod:`.mcap_limits`, :mod:`.mcap_ros2`,
:mod:`.cdr`, :mod:`.cdr_field` and :mod:`.cdr_stream` (ROS 2 CDR messages), :mod:`.mcap_json`,
:mod:`.rosbag2_bag` with :mod:`.bag_limits`, :mod:`.csv_format`, :mod:`.columns` and
:mod:`.field_path` (where a signal is in a message); :mod:`.align` (device clock offset),
:mod:`.writer` and :mod:`.writer_common` (``write_trial``), :mod:`.pressure_map` (a trial's
pressure-film or sensor-matrix map: reader and writer).

May import: :mod:`iso15066_report.core`, :mod:`iso15066_report.io.ranges`.
"""
