"""sm7.Method: an estimation method written in Python (docs/python.md, "Methods").

A subclass implements estimate() and, when it wants them, calibration_moves() and
refinement_move(): the calls of the C++ interface (docs/methods.md, "Writing a method in Python").
sm7.run and sm7.compare add it to the method registry under its `name` with the source
"python:module.QualName" and drive it through the same vision control loop as the built-in methods.
"""


class Method:
    """Base class of a method written in Python.

    `name` (class or object attribute; default: the class's name in lower case) is what the
    method is called in results, as --methods names a built-in one. Every trial works on its own
    copy of the object (copy.deepcopy), so state kept on self lasts one trial. With jobs > 1 the
    object is pickled to worker processes: its class must be importable by name (defined at the top
    level of a module or of the script run, not in a function or an interactive session).
    """

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if "name" not in cls.__dict__:
            cls.name = cls.__name__.lower()

    name = "method"

    def calibration_moves(self, plan, context):
        """The joint sets of calibration looks to make before the target look (a list of dicts
        theta1_deg, theta2_deg, d3_mm, theta4_deg), or []; `plan` is the commanded trajectory.
        Asked once per trial."""
        return []

    def estimate(self, samples, target_px, initial, context):
        """The estimate from the samples so far, after every trajectory step and refinement look.

        samples: per camera a dict of F_mm (N x 3, mm), pixel_px (N x 2), look_kind (N strings:
        calibration, target, trajectory, refinement), look_index (N ints), frame_time_s and
        encoders_time_s (N floats, s: a look while moving's frame stamp and encoders' time; NaN for
        a settled look), in the order taken.
        target_px: per camera the target's pixel (2,) or None. initial: the joint set (6)-(7) start
        from (its theta4_deg is held). context: an sm7.Context. Returns an sm7.Estimate."""
        raise NotImplementedError(f"{type(self).__qualname__}.estimate is not implemented")

    def refinement_move(self, estimate, last_command, round, context):
        """After the trajectory (round 0, 1, ...): the joint set of another look, or None to place.
        estimate: the latest sm7.Estimate; last_command: the last commanded joint set."""
        return None
