"""A method written in Python, run beside the paper's on the same observations.

Recency-weighted: the trajectory approaches the target, so its later samples were taken nearer the
target, where the orthographic model (3) has to be right. Each camera's fit (4)-(5) weighs sample i
of n by 2^-((n - 1 - i) / half_life): the last sample 1, one half_life earlier 1/2. The fit and the
joint estimate (6)-(7) are the project's (sm7.Context.fit_camera, sm7.Context.estimate).

    PYTHONPATH=build/python python3 examples/python_method.py [SCENARIO] [--trials N] [--jobs J]
"""
import argparse

import numpy as np

import sm7


class RecencyWeighted(sm7.Method):
    """recency-weighted fit: sample i of n weighs 2^-((n-1-i)/half_life)"""

    name = "recency"

    def __init__(self, half_life=5.0):
        self.half_life = float(half_life)

    def weights(self, n):
        age = np.arange(n - 1, -1, -1, dtype=float)  # 0 for the latest sample
        return np.exp2(-age / self.half_life)

    def estimate(self, samples, target_px, initial, context):
        fits = [context.fit_camera(s["F_mm"], s["pixel_px"], self.weights(len(s["F_mm"])))
                for s in samples]
        return context.estimate(fits, target_px, initial)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?",
                        default=f"{sm7.data_dir()}/scenes/paper/no_obstacle.yaml")
    parser.add_argument("--trials", type=int, default=3)
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("-o", "--out", default=None,
                        help="write the folder `sm7sim compare -o` writes")
    args = parser.parse_args()
    result = sm7.compare(args.scenario, methods=["paper", RecencyWeighted()], trials=args.trials,
                         jobs=args.jobs, out=args.out, figures="none")
    for condition in result["conditions"]:
        for m in condition["methods"]:
            e = m["placement_error_rms_mm"]
            print(f"{condition['condition']:<16} {m['method']:<10} placed "
                  f"{m['trials_placed']}/{m['trials']}  (9) mean {e['mean']!r} mm")


if __name__ == "__main__":
    main()
