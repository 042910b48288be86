"""Rerun recordings of a run: the writer (an observer of the runner's events), and a reader.

:class:`~hero_sim.recording.writer.RerunRecorder` receives the events of
:mod:`hero_sim.events` and writes them to an ``.rrd`` file that ``rerun
runs/quickstart-0.rrd`` replays. Physics and learning code never call Rerun; only this
package does. :func:`~hero_sim.recording.reader.read_recording` summarises a file for
tests and checks; :mod:`~hero_sim.recording.table` records the table-driven runs.

What goes where (entity paths):

* ``world/robot/<body>`` -- the transform of each robot body on the ``sim_time`` timeline;
  its meshes under ``world/robot/<body>/<part>`` (static, from ``RunStarted.meshes``).
* ``world/object`` -- the object under study (its transform; its mesh under
  ``world/object/mesh``, logged when the object starts, from ``ObjectStarted.meshes``).
* ``world/scene/<name>`` -- static scenery (meshes whose first name part is not a body).
* ``world/sonar/rays`` (one line strip per ray of a ping, green hit / red miss) and
  ``world/sonar/echo`` (the echo point labelled with its range in inches; the range in
  metres, the procedure and the ray count as extra columns ``echo_range_m``,
  ``procedure``, ``n_rays``).
* ``vision/image``, ``vision/center``, ``vision/axis`` -- the overhead image with the detected
  centre and 0-deg axis, in pixel coordinates.
* ``tree/graph`` (rr.GraphNodes + rr.GraphEdges) and ``tree/text`` (rr.TextDocument) -- the
  decision tree in use for each object. Rerun's graph edges carry no labels, so each
  child node's label starts with its branch label (value range, moving cost).
* ``log`` -- one rr.TextLog line per move, measurement, prediction and grasp attempt.
* ``plots/cumulative_errors``, ``plots/cost_per_object``, ``plots/library_size`` --
  rr.Scalars once per finished object.

Two timelines: ``sim_time`` (the run's simulated clock, seconds) and ``object`` (the
object's index in the run). Everything temporal is stamped on both.

Why it is cheap: the high-rate events (body frames, pings, log lines) are buffered and
sent as columns (``send_columns``, :mod:`~hero_sim.recording.columns`), one chunk per
entity, instead of one ``log`` call per event: a ping of 30 rays costs ~13 us that way
against ~330 us logged on its own, and a full object (800 pings, 1 200 frames of 12
bodies) records in ~40 ms (``tools/bench_recording.py``). Buffers are sent and pushed to
the file when an object ends, at most once a second of wall time, so a run killed
mid-object loses its current object and at most the last second before it: the file
(without its footer) still reads back up to there.
"""
