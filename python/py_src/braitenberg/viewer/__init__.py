"""The interactive viewer: the thesis's simulation GUI (section 5.3), live in a browser.

``braitenberg view SCENARIO`` (or :func:`serve`) starts a local web server and prints its
address; the page draws the world (walls, obstacles, goals), the robot's footprint with its
four wheel angles, the sonar cones with their current ranges, the goal and the trail, while
the simulation runs in the Rust core (:class:`braitenberg.sim.Simulation`) in a thread of
the server and streams its state to the page (Server-Sent Events, at most ~30 frames/s).

On the page: start, stop (back to the initial posture), pause, step one or N ticks, speed
(real time, x10, as fast as possible), show and clear trails; when the simulation is not
running, drag the robot to a new initial posture and rotate it (drag its heading handle, or
shift-drag); drag obstacles and goals at any time; a slider per behaviour gain; small live
plots of the emotions, the gains and the behaviours' outputs. ``braitenberg view --replay
RUN.npz`` plays a saved :class:`braitenberg.sim.Recording` back with a time slider.

Nothing is installed or fetched: the page is plain HTML, CSS and JavaScript shipped in this
package (``static/``) and the server is the standard library's ``http.server``. It serves
loopback addresses only unless told otherwise, validates every message
(:mod:`braitenberg.viewer.protocol`) and survives closed tabs and malformed requests.

Example::

    from braitenberg.viewer import ViewerServer

    with ViewerServer("scenarios/goal_loop.toml") as viewer:
        print(viewer.url)          # open it in a browser
        viewer.inspect(lambda s: s.posture)
"""

from braitenberg.viewer.protocol import COMMANDS, SPEEDS, ProtocolError
from braitenberg.viewer.server import DEFAULT_SCENARIO, ViewerServer, serve

__all__ = [
    "COMMANDS",
    "DEFAULT_SCENARIO",
    "SPEEDS",
    "ProtocolError",
    "ViewerServer",
    "serve",
]
