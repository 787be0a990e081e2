"""Unit conversions shared by the Python scripts and tests, one name per direction.

A constant X_PER_Y is one Y in X: multiply a value in Y by it to get the value in X, e.g.
`1500 * RAD_S_PER_RPM` is 1500 rpm in rad/s and `w * RPM_PER_RAD_S` a speed w in rpm. The FMUs
work in SI (rad/s, rad); rpm and degrees are for people (start values, plots, printed lines).
The Rust code names its conversions the same way.
"""

import math

RAD_S_PER_RPM = math.pi / 30  # rpm -> rad/s
RPM_PER_RAD_S = 30 / math.pi  # rad/s -> rpm
RAD_PER_DEG = math.pi / 180  # degree -> rad
