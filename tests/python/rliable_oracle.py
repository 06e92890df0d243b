"""Writes the fixtures that check our field statistics against rliable itself.

For seeded score sets shaped like a comparison's (5 or 10 runs, success rates with ties,
average scores, episode counts), rliable (Agarwal et al. 2021, PyPI `rliable`) computes the IQM
and the mean with 95 % percentile stratified-bootstrap intervals, and the probability of
improvement P(X > Y) with its interval (independent resampling of X's and Y's runs), each from
10,000 resamples. `tests/stats.rs` computes the same with `src/experiments/stats.rs`: the point
estimates must agree to rounding, the intervals within the bootstrap's own Monte Carlo spread.

Usage: python rliable_oracle.py OUT.json   (in the venv `make test` makes)
"""
import json
import sys
import warnings

import numpy as np
from rliable import library, metrics

REPS = 10_000


def cases():
    rng = np.random.default_rng(7)
    out = []
    for name, n_x, n_y, draw in [
        ("success-10", 10, 10, lambda n: np.round(rng.uniform(0.5, 0.8, n), 3)),
        ("success-ties-10", 10, 10, lambda n: rng.choice([0.0, 0.5, 1.0], n)),
        ("score-5", 5, 5, lambda n: rng.normal(2.5, 0.6, n)),
        ("episodes-10-vs-5", 10, 5, lambda n: rng.choice([100.0, 600.0, 1200.0, 3000.0], n)),
    ]:
        out.append((name, draw(n_x), draw(n_y)))
    return out


def interval(point, ci):
    return {"point": float(point), "lo": float(ci[0]), "hi": float(ci[1])}


def main(path):
    # arch warns that rliable passes a RandomState; the numbers are the same.
    warnings.simplefilter("ignore", FutureWarning)
    docs = []
    for name, x, y in cases():
        sx = {"x": x.reshape(-1, 1)}
        res = {}
        for label, func in [("iqm", metrics.aggregate_iqm), ("mean", metrics.aggregate_mean)]:
            # rliable's bootstrap draws from numpy's global generator (`np.random.choice`),
            # whatever random_state says: seed it, so that the fixtures are the same each time.
            np.random.seed(1)
            point, ci = library.get_interval_estimates(
                sx, lambda s, f=func: np.array([f(s)]), reps=REPS,
                random_state=np.random.RandomState(1))
            res[label] = interval(point["x"][0], ci["x"][:, 0])
        pairs = {"x,y": [x.reshape(-1, 1), y.reshape(-1, 1)]}
        np.random.seed(1)
        point, ci = library.get_interval_estimates(
            pairs, metrics.probability_of_improvement, reps=REPS,
            random_state=np.random.RandomState(1))
        res["poi"] = interval(np.ravel(point["x,y"])[0], np.ravel(ci["x,y"]))
        docs.append({"name": name, "x": x.tolist(), "y": y.tolist(), **res})
    with open(path, "w") as f:
        json.dump({"source": "rliable 1.2.0, reps %d" % REPS, "cases": docs}, f, indent=1)
    print("rliable oracle: wrote %d cases to %s" % (len(docs), path))


if __name__ == "__main__":
    main(sys.argv[1])
