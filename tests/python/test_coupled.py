"""Cone.fmu and Dog.fmu coupled in one master run (scripts/cosim.py), against closed forms, a
single FMU with the merged inertia, and the same coupling run in libcosim; and a shift, where
the Dog starts disengaged and its engagement logic decides when it engages (SHIFT, at the end).

The master (fmpy FMU2Slave, Jacobi) connects the Cone's driven shaft F to the Dog's ring R by a
torsional spring-damper it computes from the exchanged outputs, tau = K (phi_F - phi_R) +
D (w_F - w_R), applied as tau_F = -tau and tau_R = +tau and held over each step. The Dog starts
engaged at the Cone's w_F, so R and H move as one: in the rigid limit the run is the Cone's
default engagement with J_F replaced by J_eq = J_F + J_R + J_H.

Why the results are exact where they are compared with EXACT (1e-9 relative, as in the
acceptance tests) and how large the shaft's effect is:
- The master applies equal and opposite torques over the same intervals, so the momentum of
  F + R + H is exactly that of the rigid line; with the friction torque constant while the
  Cone slips, the slip is linear apart from the shaft's oscillation. That oscillation decays
  as exp(-t (D - K H / 2) / (2 mu)) (the hold takes K H / 2 off D, scripts/cosim.py): 475 1/s
  before the lock, 305 1/s after it (K = 1e4, D = 10, H = 1e-4), so 50 ms after the start or
  100 ms after the lock it is below 1e-10 of its start (e^-24, e^-30). There, and at the lock
  time (0.25 s after the start), the coupled run equals the rigid one up to round-off and the
  FMUs' located event times.
- The shaft twists by tau_s / K under tau_s = tau_K J_D / (J_F + J_D) while the Cone slips,
  which takes exactly tau_s^2 / K from the Cone's friction work (scripts/cosim.py
  closed_form); the shaft takes that energy (W_c) instead, and E_cone + W_c + E_dog is the
  rigid line's loss 0.5 J_B J_eq / (J_B + J_eq) dw0^2.
- During the transients (a step of tau_K on F at t = 0, the lock) the speeds leave the rigid
  solution by at most the undamped peak relative speed tau_s / sqrt(K mu) (0.46 rad/s here,
  observed 0.18), mu = J_F J_D / (J_F + J_D) the smaller reduced inertia of the two phases.

Convergence (test_convergence), K up by 100 and H down by 10 at omega H = 0.1, zeta = 0.5,
D = 20 K H / 2, against the single Cone with J_F = J_eq (max over the run, rad/s):

    K [N.m/rad]  D     H [s]   w_B     w_F     w_R = w_H   W_c [J]    t_lock - closed form [s]
    1e2          1     1e-3    0.506   1.297   1.770       0.2088     1.5e-8
    1e4          10    1e-4    0.0506  0.1297  0.1771      2.088e-3   -2e-14
    1e6          100   1e-5    0.0051  0.0130  0.0177      2.088e-5   -1e-13

The deviation falls as 1/sqrt(K) (10 per level), the shaft's energy as 1/K (100 per level);
the lock time and the final speeds are exact once the oscillation has decayed. At fixed K = 1e4
the coupled result converges in H: its largest speed difference to the H = 1e-5 run is 0.106
rad/s at H = 1e-3 and 0.0055 at 1e-4.
"""

import math

import fmpy
import numpy as np
import pytest
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

from conftest import cone_lock, fmu_defaults, slip_zero_time
import cosim  # scripts/cosim.py (conftest.py puts scripts/ on sys.path)
from units import RAD_S_PER_RPM

EXACT = 1e-9
EVENT_TIME_TOL = 1e-9  # s
SPEEDS = ("w_B", "w_F", "w_R", "w_H")

log_output_level(CosimLogLevel.WARNING)  # libcosimpy's default, TRACE, logs every FMU step


@pytest.fixture(scope="module")
def line(cone_fmu_path, dog_fmu_path):
    """The drive line's closed form from the model descriptions' defaults: the Cone's engagement
    (conftest.cone_lock) with J_F replaced by J_eq = J_F + J_R + J_H."""
    c, g = fmu_defaults(cone_fmu_path), fmu_defaults(dog_fmu_path)
    j_d = g["J_R"] + g["J_H"]
    j_eq = c["J_F"] + j_d
    rigid = cone_lock({**c, "J_F": j_eq})
    return dict(
        J_eq=j_eq,
        mu=c["J_F"] * j_d / j_eq,  # reduced inertia across the shaft while the Cone slips
        tau_s=rigid["tau_K"] * j_d / j_eq,  # shaft torque while the Cone slips
        t_lock=rigid["t_slip"],
        w_final=rigid["w_lock"],
        E_total=rigid["E_loss"],
    )


@pytest.fixture(scope="module")
def coupled(cone_fmu_path, dog_fmu_path):
    return cosim.couple()


def rigid(cone, line, step_ns):
    """The Cone alone with J_F = J_eq, on the same grid (fmpy.simulate_fmu)."""
    return cone.simulate({"J_F": line["J_eq"]}, None, step_ns / 1e9, cosim.STOP_NS / 1e9)


def deviation(rows, single):
    """Largest difference of each coupled speed from the rigid run (F, R and H against its w_F)."""
    assert np.allclose(rows["time"], single["time"], rtol=0, atol=1e-15)
    return {n: float(np.max(np.abs(rows[n] - single["w_B" if n == "w_B" else "w_F"]))) for n in SPEEDS}


def test_the_dog_stays_engaged(coupled):
    assert np.array_equal(coupled["w_R"], coupled["w_H"]), "ring and hub turn as one"
    assert np.all(coupled["E_dog"] == 0.0), "engaged at equal speeds: no impact"


def test_lock_time_final_speed_and_energies_against_the_closed_form(coupled, line):
    assert slip_zero_time(coupled["time"], coupled["w"]) == pytest.approx(line["t_lock"], abs=EVENT_TIME_TOL)
    for name in SPEEDS:
        assert coupled[name][-1] == pytest.approx(line["w_final"], rel=EXACT), name
    e_shaft = line["tau_s"] ** 2 / cosim.K
    assert coupled["W_c"][-1] == pytest.approx(e_shaft, rel=EXACT)
    assert coupled["E_cone"][-1] == pytest.approx(line["E_total"] - e_shaft, rel=EXACT)
    total = coupled["E_cone"][-1] + coupled["E_dog"][-1] + coupled["W_c"][-1]
    assert total == pytest.approx(line["E_total"], rel=EXACT), "energy balance of the whole line"


def test_against_a_single_cone_with_the_merged_inertia(coupled, cone, line):
    single = rigid(cone, line, cosim.STEP_NS)
    t = coupled["time"]
    scale = float(np.max(single["w_B"]))
    # Where the shaft's oscillation has decayed (module docstring) the runs are the same motion.
    for lo, hi in ((0.05, line["t_lock"] - 0.01), (line["t_lock"] + 0.1, t[-1])):
        window = (t >= lo) & (t <= hi)
        for name in SPEEDS:
            ref = single["w_B" if name == "w_B" else "w_F"][window]
            assert np.max(np.abs(coupled[name][window] - ref)) <= EXACT * scale, (name, lo, hi)
    # During the transients by no more than the shaft's undamped peak relative speed.
    bound = line["tau_s"] / math.sqrt(cosim.K * line["mu"])
    for name, dev in deviation(coupled, single).items():
        assert dev <= bound, f"{name}: {dev:.3g} rad/s from the rigid run (bound {bound:.3g})"


def test_convergence(cone, line):
    """The figures of the module docstring: K up by 100, H down by 10 at omega H = 0.1."""
    levels = [(1e2, 1.0, 1_000_000), (1e4, 10.0, 100_000), (1e6, 100.0, 10_000)]
    devs, shaft = [], []
    for k, d, step_ns in levels:
        rows = cosim.couple(k, d, step_ns)
        devs.append(deviation(rows, rigid(cone, line, step_ns)))
        shaft.append(rows["W_c"][-1])
        if k >= cosim.K:
            assert slip_zero_time(rows["time"], rows["w"]) == pytest.approx(line["t_lock"], abs=EVENT_TIME_TOL), k
            assert rows["w_H"][-1] == pytest.approx(line["w_final"], rel=EXACT), k
    for coarse, fine in zip(devs, devs[1:]):
        for name in SPEEDS:
            assert coarse[name] / fine[name] == pytest.approx(10.0, rel=0.05), (name, coarse, fine)
    for coarse, fine in zip(shaft, shaft[1:]):
        assert coarse / fine == pytest.approx(100.0, rel=0.01)

    # At fixed K the coupled run converges as H falls.
    runs = {h: cosim.couple(step_ns=h) for h in (1_000_000, 100_000, 10_000)}
    finest = runs[10_000]

    def gap(step_ns):
        thin = step_ns // 10_000
        return max(float(np.max(np.abs(runs[step_ns][n] - finest[n][::thin]))) for n in SPEEDS)

    assert gap(1_000_000) > 10 * gap(100_000)


@pytest.mark.parametrize("factor", [0.8, 1.2])
def test_the_held_torque_is_a_negative_damper_of_k_h_over_2(factor, line):
    """At omega H = 1 (K = 1e4, H = 1e-3) and D = factor x K H / 2 the shaft's oscillation
    grows (0.8) or decays (1.2) per step by |lambda| = sqrt(1 - (D - K H / 2) H / mu), as the
    stability comment of scripts/cosim.py derives; measured on the envelope of the shaft torque
    around tau_s, 30 steps apart, while the Cone slips."""
    k, h = 1e4, 1e-3
    d = factor * k * h / 2
    rows = cosim.couple(k, d, 1_000_000, 60_000_000)
    excess = np.abs(rows["tau_c"] - line["tau_s"])
    measured = (np.max(excess[40:50]) / np.max(excess[10:20])) ** (1 / 30)
    predicted = math.sqrt(1 - (d - k * h / 2) * h / line["mu"])
    assert measured == pytest.approx(predicted, rel=0.01)
    assert (measured > 1) == (factor < 1)


def test_libcosim_runs_the_same_coupling(coupled, cone_fmu_path, dog_fmu_path):
    """The same Jacobi coupling in libcosim, bit for bit.

    libcosim cannot compute the shaft by itself: its connections copy an output to an input, and
    its functions (LinearTransformation: offset + factor x one input; Sum and VectorSum: an
    unweighted sum) exist only in OspSystemStructure.xml, take their inputs from simulators only
    (libcosim 0.11 has no function-to-function connection) and so cannot form
    K (phi_F - phi_R) + D (w_F - w_R); nor can the ECCO power bonds join two torque-in,
    speed-out models. So Python is the shaft: after each execution.step() it reads the outputs
    with a last-value observer, and sets tau_F, tau_R with an override manipulator, which
    libcosim applies at the start of the next step. libcosim steps both FMUs on its integer-ns
    grid, the same as scripts/cosim.py, so the results are identical.
    """
    md = {p.stem: {v.name: v.valueReference for v in fmpy.read_model_description(str(p)).modelVariables}
          for p in (cone_fmu_path, dog_fmu_path)}
    cone_vr, dog_vr = md["Cone"], md["Dog"]
    execution = CosimExecution.from_step_size(cosim.STEP_NS)
    slaves = [CosimLocalSlave(str(p), p.stem.lower()) for p in (cone_fmu_path, dog_fmu_path)]
    cone, dog = (execution.add_local_slave(s) for s in slaves)
    w0 = coupled["w_F"][0]
    assert execution.real_initial_value(dog, dog_vr["w_R_start"], w0)
    assert execution.real_initial_value(dog, dog_vr["w_H_start"], w0)
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer)
    manipulator = CosimManipulator.create_override()
    assert execution.add_manipulator(manipulator)

    # The initial outputs exist only after the first step initializes the execution; at t = 0
    # the shaft is relaxed (zero twist, equal speeds), so its first torque is 0.
    tau = 0.0
    rows = []
    for _ in range(cosim.STOP_NS // cosim.STEP_NS):
        manipulator.slave_real_values(cone, [cone_vr["tau_F"]], [-tau])
        manipulator.slave_real_values(dog, [dog_vr["tau_R"]], [tau])
        assert execution.step()
        w_B, w_F, phi_F = observer.last_real_values(cone, [cone_vr[n] for n in ("w_B", "w_F", "phi_F")])
        w_R, w_H, phi_R = observer.last_real_values(dog, [dog_vr[n] for n in ("w_R", "w_H", "phi_R")])
        tau = cosim.K * (phi_F - phi_R) + cosim.D * (w_F - w_R)
        rows.append((execution.status().current_time, w_B, w_F, w_R, w_H, tau))
    rows = np.array(rows)
    assert np.array_equal(rows[:, 0], np.arange(1, len(rows) + 1) * cosim.STEP_NS)
    for j, name in enumerate(("w_B", "w_F", "w_R", "w_H", "tau_c"), start=1):
        assert np.array_equal(rows[:, j], coupled[name][1:]), name


def test_the_script_writes_the_csv_and_the_plot(coupled, tmp_path, capsys):
    rows = cosim.main(["--out", str(tmp_path)])
    assert np.array_equal(rows, coupled)
    header = (tmp_path / "coupled.csv").read_text().splitlines()[0]
    assert header.split(",") == [f'"{n}"' for n in ("time",) + cosim.RECORDED]
    assert (tmp_path / "coupled.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "lock" in capsys.readouterr().out


# A shift: the Dog's engagement logic in the coupled run.
#
# The Dog starts with the command on (S = 1, its start value) but far from the ring's speed: its
# hub H carries a load J_H = 0.02 kg.m2 at 1400 rpm, braked by tau_H = -2 N.m (an input held
# for the whole run, set before initialization through couple's dog_values); the ring R starts
# at the Cone's w_F_start (shaft relaxed). So:
# - 0 .. t_lock: the Cone engages the line F + R alone (cone_lock with J_F + J_R); the shaft
#   carries tau_s = tau_K J_R / (J_F + J_R) and takes tau_s^2 / K from the Cone's friction work
#   (scripts/cosim.py closed_form with J_D = J_R). The hub is free: w_H = w_H0 + tau_H t / J_H.
# - t_lock .. t_e: B + F + R turn at w_L with no external torque, the shaft relaxes (its
#   oscillation decays at (D - K H / 2) / (2 mu), mu = (J_B + J_F) J_R / (J_B + J_F + J_R):
#   543 1/s, e^-37 by t_e), and the hub's speed falls linearly onto the line's.
# - t_e = (w_L + w_threshold - w_H0) J_H / tau_H: |w_H - w_R| falls to w_threshold; the Dog
#   engages at this located instant. It merges only its own R and H: the shaft's torque is
#   finite (here the relaxed shaft's, below 1e-12 N.m), so it carries no impulse through the
#   instantaneous merge, and R + H jump to w_L + J_H / (J_R + J_H) w_threshold (momentum of R and
#   H) with the impact loss 0.5 J_R J_H / (J_R + J_H) w_threshold^2, not the rigid line's
#   0.5 (J_B + J_F + J_R) J_H / J_tot w_threshold^2 (2.4 times as much).
# - after t_e: B + F (J_A) and R + H (J_C) are joined by the shaft only; their relative speed
#   starts at dv = J_H / J_C w_threshold and rings out at 226 1/s (mu_e = J_A J_C / J_tot),
#   dissipating 0.5 mu_e dv^2 in the shaft (with the Dog's loss, exactly the rigid line's merge
#   loss), while tau_H accelerates the whole line at tau_H / J_tot through a steady shaft torque
#   tau_end = -tau_H J_A / J_tot. The master's torques are equal and opposite, so the momentum of
#   B + F + R + H is exactly L0 + tau_H t at every communication point, before and after.
# t_lock and t_e lie 0.60 and 0.43 of a step past a communication point and 68 ms apart, and the
# run ends 117 ms after t_e (e^-26 of the engagement's oscillation).
SHIFT = {"J_H": 0.02, "w_H_start": 1400.0 * RAD_S_PER_RPM, "tau_H": -2.0}


@pytest.fixture(scope="module")
def shift_form(cone_fmu_path, dog_fmu_path):
    """The shift's closed form from the model descriptions' defaults and SHIFT."""
    c, g = fmu_defaults(cone_fmu_path), fmu_defaults(dog_fmu_path)
    j_r, j_h, w_h0, tau_h = g["J_R"], SHIFT["J_H"], SHIFT["w_H_start"], SHIFT["tau_H"]
    w_th = g["w_threshold"]
    slip = cone_lock({**c, "J_F": c["J_F"] + j_r})  # the Cone drives F + R
    w_l = slip["w_lock"]
    side = 1.0 if w_h0 > w_l else -1.0  # the sign of w_H - w_R while the hub approaches
    j_a, j_c = c["J_B"] + c["J_F"], j_r + j_h
    j_tot = j_a + j_c
    tau_s = slip["tau_K"] * j_r / (c["J_F"] + j_r)
    dv = j_h / j_c * w_th  # R + H against F just after the merge
    mu_e = j_a * j_c / j_tot
    tau_end = -tau_h * j_a / j_tot
    return dict(
        j_b=c["J_B"], j_f=c["J_F"], j_r=j_r, j_h=j_h, j_a=j_a, j_c=j_c, j_tot=j_tot, w_h0=w_h0, tau_h=tau_h, w_th=w_th, side=side,
        t_lock=slip["t_slip"], w_line=w_l, tau_s=tau_s,
        E_cone=slip["E_loss"] - tau_s**2 / cosim.K,
        t_engage=(w_l + side * w_th - w_h0) * j_h / tau_h,
        w_merge=w_l + side * dv,
        L0=c["J_B"] * c["w_B_start"] + (c["J_F"] + j_r) * c["w_F_start"] + j_h * w_h0,
        mu_e=mu_e, dv=dv, tau_end=tau_end,
        E_dog=0.5 * j_r * j_h / j_c * w_th**2,
        E_rigid_merge=0.5 * (j_a + j_r) * j_h / j_tot * w_th**2,
        W_shaft=tau_s**2 / cosim.K + 0.5 * mu_e * dv**2 + tau_end**2 / cosim.K,
        # Largest relative speed of the shaft after the merge: the decaying oscillator about
        # its loaded twist tau_end / K starts with 0.5 mu_e dv^2 + tau_end^2 / (2 K).
        v_max=math.sqrt(dv**2 + tau_end**2 / (cosim.K * mu_e)),
    )


@pytest.fixture(scope="module")
def shifted(cone_fmu_path, dog_fmu_path):
    return cosim.couple(dog_values=SHIFT, dog_flags=("engaged",))


def test_the_shift_events_are_apart_from_the_grid_and_each_other(shift_form):
    """The parameters' choice (closed form only): each event at least 0.2 of a step from a
    communication point, so that "the first sample after it" is unambiguous, the shaft's
    oscillation after the lock decayed by t_e, and the engagement's by the end of the run."""
    h = cosim.STEP_NS / 1e9
    for name in ("t_lock", "t_engage"):
        frac = shift_form[name] / h % 1.0
        assert 0.2 < frac < 0.8, (name, frac)
    assert shift_form["t_engage"] - shift_form["t_lock"] > 0.05
    assert cosim.STOP_NS / 1e9 - shift_form["t_engage"] > 0.1
    # Disengaged until t_e: at the lock the hub is still well above the line (7.3 rad/s, against
    # w_threshold 0.52 and the lock's ringing < 0.5).
    w_h_lock = shift_form["w_h0"] + shift_form["tau_h"] / shift_form["j_h"] * shift_form["t_lock"]
    assert shift_form["side"] * (w_h_lock - shift_form["w_line"]) > 10 * shift_form["w_th"]


def test_the_dog_engages_when_the_speeds_come_within_the_threshold(shifted, shift_form):
    """Disengaged up to the closed-form t_e, engaged from the first communication point after
    it: the FMU locates the threshold crossing inside the step (to ~1e-13 s) but the master sees
    its outputs only at communication points, so the engaged output flips within one step, at
    ceil(t_e / H) H (t_e is 0.43 of a step past a grid point). The crossing itself, from the
    last two disengaged samples of the Dog's w (linear there: free hub, relaxed line), equals
    t_e to EVENT_TIME_TOL."""
    t, f = shifted["time"], shift_form
    before, after = t < f["t_engage"], t > f["t_engage"]
    assert np.all(shifted["engaged"][before] == 0.0) and np.all(shifted["engaged"][after] == 1.0)
    first = int(np.argmax(after))
    assert t[first] - f["t_engage"] < cosim.STEP_NS / 1e9
    assert np.all(shifted["E_dog"][before] == 0.0)
    # Before the merge tau_H acts on the hub only, and the Dog transmits nothing.
    free_hub = f["w_h0"] + f["tau_h"] / f["j_h"] * t[before]
    assert np.max(np.abs(shifted["w_H"][before] - free_hub)) <= EXACT * f["w_h0"]
    w_dog = shifted["w_H"] - shifted["w_R"]
    assert slip_zero_time(t, w_dog - f["side"] * f["w_th"], first) == pytest.approx(f["t_engage"], abs=EVENT_TIME_TOL)


def test_the_cone_locks_the_line_first(shifted, shift_form):
    """The Cone engages F + R (the Dog disengaged) and stays locked through the Dog's impact;
    once the lock's ringing has decayed the line turns at w_L and the shaft has taken
    tau_s^2 / K of the Cone's friction work (as in the engaged example, with J_D = J_R)."""
    t, f = shifted["time"], shift_form
    assert slip_zero_time(t, shifted["w"]) == pytest.approx(f["t_lock"], abs=EVENT_TIME_TOL)
    assert np.all(shifted["w"][t > f["t_lock"]] == 0.0), "the Cone stays locked"
    window = (t > f["t_lock"] + 0.05) & (t < f["t_engage"])
    for name in ("w_B", "w_F", "w_R"):
        assert np.max(np.abs(shifted[name][window] - f["w_line"])) <= EXACT * f["w_line"], name
    last = int(np.argmax(t > f["t_engage"])) - 1  # the last communication point before the merge
    assert shifted["W_c"][last] == pytest.approx(f["tau_s"] ** 2 / cosim.K, rel=EXACT)
    assert shifted["E_cone"][-1] == pytest.approx(f["E_cone"], rel=EXACT)


def test_the_merge_conserves_momentum(shifted, shift_form):
    """Momentum of B + F + R + H = L0 + tau_H t at every communication point (the master's
    torques cancel, the Dog's merge conserves momentum). Just after t_e the Dog has merged its
    own R and H only: at the first sample they turn at w_merge plus tau_H's acceleration of
    R + H over the rest of that step (the shaft's held torque is that of the relaxed shaft).
    Once the shaft's oscillation has decayed (0.1 s, e^-23) all four shafts turn at
    (L0 + tau_H t) / J_tot and the shaft carries tau_end; between, B + F and R + H leave that
    speed by at most J_C / J_tot and J_A / J_tot of the oscillator's largest relative speed."""
    t, f = shifted["time"], shift_form
    momentum = (f["j_b"] * shifted["w_B"] + f["j_f"] * shifted["w_F"]
                + f["j_r"] * shifted["w_R"] + f["j_h"] * shifted["w_H"])
    assert np.max(np.abs(momentum - (f["L0"] + f["tau_h"] * t))) <= EXACT * f["L0"]

    first = int(np.argmax(t > f["t_engage"]))
    expected = f["w_merge"] + f["tau_h"] / f["j_c"] * (t[first] - f["t_engage"])
    assert shifted["w_R"][first] == shifted["w_H"][first]
    assert shifted["w_H"][first] == pytest.approx(expected, rel=EXACT)
    for name in ("w_B", "w_F"):  # B + F not yet reached by the impact: the shaft has no twist yet
        assert shifted[name][first] == pytest.approx(f["w_line"], rel=EXACT), name

    w_common = (f["L0"] + f["tau_h"] * t) / f["j_tot"]
    settled = t > f["t_engage"] + 0.1
    for name in SPEEDS:
        assert np.max(np.abs(shifted[name][settled] - w_common[settled])) <= EXACT * f["w_h0"], name
    assert shifted["tau_c"][-1] == pytest.approx(f["tau_end"], rel=EXACT)

    engaged = t > f["t_engage"]
    for names, share in ((("w_B", "w_F"), f["j_c"]), (("w_R", "w_H"), f["j_a"])):
        bound = share / f["j_tot"] * f["v_max"]
        for name in names:
            dev = float(np.max(np.abs(shifted[name][engaged] - w_common[engaged])))
            assert dev <= bound, f"{name}: {dev:.4g} rad/s from the rigid line (bound {bound:.4g})"


def test_the_dog_loses_the_merge_of_its_own_two_sides(shifted, shift_form):
    """E_loss of the Dog is the merge loss of J_R against J_H at |w| = w_threshold (the located
    crossing), not the rigid line's J_H against J_B + J_F + J_R: through the compliant shaft the
    rest of the line takes part only later, by the shaft's oscillation, whose damper takes
    0.5 mu_e dv^2, the remainder of the rigid line's merge loss. The shaft's total, W_c, is that
    plus the slip phase's tau_s^2 / K plus tau_end^2 / K (the damper's share of loading the
    shaft with tau_end and the spring energy tau_end^2 / (2 K) it holds at the end)."""
    f = shift_form
    assert shifted["E_dog"][-1] == pytest.approx(f["E_dog"], rel=EXACT)
    assert shifted["E_dog"][-1] < 0.5 * f["E_rigid_merge"]
    assert f["E_dog"] + 0.5 * f["mu_e"] * f["dv"] ** 2 == pytest.approx(f["E_rigid_merge"], rel=1e-12)
    assert shifted["W_c"][-1] == pytest.approx(f["W_shaft"], rel=EXACT)
