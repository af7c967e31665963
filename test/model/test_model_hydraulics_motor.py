"""The swing's motor circuit (hydraulics.motor_rates, issue 20) on a bare inertia.

The swing drive is the boom's valve and supply with a motor for the cylinder. Each test drives
the shipped machine's swing circuit against a rotating inertia alone and checks a number a
reader can compute by hand: the no-load speed (pump flow over displacement), the direction of a
positive spool, the braking at the crossover reliefs when the spool is closed, and the period
of the hydraulic spring of the closed motor (2 beta D^2 / V).
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from loglo_ros.model.hydraulics import motor_rates, motor_torque

J = 1.5e5  # kg m^2 about the swing axis: a loaded upper structure (the machine file's figure)


def _run(machine, command, y0, t_end, inertia=J):
    h = machine.hydraulics.supply()
    circ = machine.swing.circuit()

    def f(t, y):
        _, w, pa, pb, s = y
        dpa, dpb, ds, tau, _ = motor_rates(h, circ, w, s, pa, pb, command(t))
        return [w, tau / inertia, dpa, dpb, ds]

    return solve_ivp(f, (0.0, t_end), y0, method="Radau", rtol=1e-8, atol=[1e-9, 1e-9, 1.0,
                                                                             1.0, 1e-9],
                     max_step=0.01, dense_output=True)


def _rest(machine):
    pt = machine.hydraulics.P_tank
    return [0.0, 0.0, pt, pt, 0.0]


def test_a_full_positive_spool_turns_the_swing_positive_at_pump_flow_over_displacement(machine):
    sol = _run(machine, lambda t: 1.0, _rest(machine), 12.0)
    w_end = sol.y[1, -1]
    d = machine.swing.drive.displacement_at_axis
    no_load = machine.hydraulics.Q_pump / d                       # 1.09 rad/s
    assert w_end > 0.0
    # leakage across the motor at the small pressure an inertia at speed needs: < 2 %
    assert w_end == pytest.approx(no_load, rel=0.02)
    assert np.all(sol.y[1] >= -1e-6)                              # never the wrong way


def test_a_negative_spool_turns_it_the_other_way_at_the_same_speed(machine):
    up = _run(machine, lambda t: 1.0, _rest(machine), 12.0).y[1, -1]
    down = _run(machine, lambda t: -1.0, _rest(machine), 12.0).y[1, -1]
    assert down == pytest.approx(-up, rel=1e-3)


def test_closing_the_spool_brakes_the_swing_at_the_crossover_relief(machine):
    """Spool to neutral at speed: the outlet side rises to the relief, the swing decelerates.

    The torque is efficiency * D * (P_relief - P_make-up side), so the stop takes about
    J w0 / (eta D (P_relief - P_tank)); the relief's flow gain adds a little pressure above
    P_relief and the spool's closing takes tau_spool plus its overlap: within 15 %.
    """
    hyd, drive = machine.hydraulics, machine.swing.drive
    t_off = 10.0
    sol = _run(machine, lambda t: 1.0 if t < t_off else 0.0, _rest(machine), 14.0)
    w0 = float(sol.sol(t_off)[1])
    ts = np.linspace(t_off, 14.0, 4001)
    w = sol.sol(ts)[1]
    stop = ts[np.argmax(w <= 0.0)]
    torque = motor_torque(drive.record(), hyd.P_relief, hyd.P_tank)
    expected = J * w0 / torque
    assert stop - t_off == pytest.approx(expected, rel=0.15)
    # the outlet side (B for a positive swing) is what holds the pressure while braking
    mid = sol.sol(t_off + 0.5 * expected)
    assert mid[3] > 0.9 * hyd.P_relief and mid[2] < mid[3]


def test_the_closed_motor_is_a_hydraulic_spring_of_2_beta_d2_over_v(machine):
    """A small push with the ports closed: the swing oscillates at sqrt(2 beta D^2 / (V J))."""
    hyd, drive = machine.hydraulics, machine.swing.drive
    p0 = 5.0e6
    y0 = [0.0, 0.01, p0, p0, 0.0]                                  # 0.01 rad/s, spool closed
    # a light inertia keeps the motion inside the linear range and the reliefs closed
    sol = _run(machine, lambda t: 0.0, y0, 3.0, inertia=2.0e4)
    d, v = drive.displacement_at_axis, drive.line_volume
    k = 2.0 * hyd.beta * d * d / v
    # the torque stiffness is eta * D * dP / dq; the swept flow is D per rad
    omega = math.sqrt(drive.efficiency * k / 2.0e4)
    ts = np.linspace(0.0, 3.0, 30001)
    w = sol.sol(ts)[1]
    ups = ts[1:][(w[:-1] < 0.0) & (w[1:] >= 0.0)]                 # upward zero crossings
    period = float(np.mean(np.diff(ups)))
    assert period == pytest.approx(2.0 * math.pi / omega, rel=0.02)
