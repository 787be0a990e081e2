"""Where a sampled signal crosses zero: the straight line through two of its samples.

The slip of a clutch that slips under a constant torque is linear in time, so the line through
its last two slipping samples crosses zero at the lock itself (exact, unlike the first locked
sample, which only bounds it); shifted by a threshold, the same line gives the instant a speed
difference enters a band. The demo, the coupled example and the sweep in scripts/ and the tests
in tests/python/ all read these instants with the one function here.
"""


def zero_crossing(t_a, w_a, t_b, w_b):
    """Time where the line through the samples (t_a, w_a) and (t_b, w_b) crosses w = 0, as a
    float; None when w_a == w_b (a flat line crosses nowhere). A NaN sample gives NaN."""
    if w_a == w_b:
        return None
    return float(t_b - w_b * (t_b - t_a) / (w_b - w_a))
