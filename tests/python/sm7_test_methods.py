# Methods of tests/python/test_methods.py at the top level of a module, so that worker processes
# (jobs > 1) import them by name.
import numpy as np

import sm7


class PaperAgain(sm7.Method):
    """the paper's method in Python: W = I, the project's fit and estimator"""

    name = "paper_again"

    def estimate(self, samples, target_px, initial, context):
        fits = [context.fit_camera(s["F_mm"], s["pixel_px"]) for s in samples]
        return context.estimate(fits, target_px, initial)


class Broken(sm7.Method):
    """raises at its third estimate"""

    def __init__(self):
        self.calls = 0

    def estimate(self, samples, target_px, initial, context):
        self.calls += 1
        if self.calls == 3:
            raise ZeroDivisionError("broken on purpose")
        return sm7.Estimate()


class Interrupting(sm7.Method):
    """Ctrl-C arrives during its second estimate"""

    def __init__(self):
        self.calls = 0

    def estimate(self, samples, target_px, initial, context):
        self.calls += 1
        if self.calls == 2:
            raise KeyboardInterrupt
        return sm7.Estimate()


class Recorder(sm7.Method):
    """the paper's estimate; records what it was given (one trial: each trial has its own copy)"""

    name = "recorder"
    seen = []  # class-level: what every copy saw, in this process

    def estimate(self, samples, target_px, initial, context):
        Recorder.seen.append({
            "counts": [len(s["F_mm"]) for s in samples],
            "kinds": [list(s["look_kind"]) for s in samples],
            "shapes": [(s["F_mm"].shape, s["pixel_px"].shape) for s in samples],
            "target_px": [None if t is None else np.array(t) for t in target_px],
            "cameras": context.cameras,
            "initial": dict(initial),
        })
        fits = [context.fit_camera(s["F_mm"], s["pixel_px"]) for s in samples]
        return context.estimate(fits, target_px, initial)

    def refinement_move(self, estimate, last_command, round, context):
        Recorder.seen.append({"round": round, "ok": estimate.target is not None and
                              estimate.target.ok})
        return None


class LooksMore(sm7.Method):
    """two calibration looks (the plan's first two steps) and one refinement look (the last
    command again); records the looks its samples came from"""

    name = "looks_more"
    seen = []
    times = []  # per call, per camera: (frame_time_s, encoders_time_s) as lists

    def calibration_moves(self, plan, context):
        return plan[:2]

    def estimate(self, samples, target_px, initial, context):
        LooksMore.seen.append([list(zip(s["look_kind"], s["look_index"].tolist()))
                               for s in samples])
        LooksMore.times.append([(s["frame_time_s"].tolist(), s["encoders_time_s"].tolist())
                                for s in samples])
        fits = [context.fit_camera(s["F_mm"], s["pixel_px"]) for s in samples]
        return context.estimate(fits, target_px, initial)

    def refinement_move(self, estimate, last_command, round, context):
        return last_command if round == 0 else None
