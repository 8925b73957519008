#!/usr/bin/python3
"""The batch closed loop of dive-sim (sim::run_scenario) written plainly in Python + numpy.

Why: bench/run puts the C++ step beside what the same loop costs in the obvious numpy form, in the
same run on the same machine. Same equations as the C++ (common/model/dive_plane_model.cpp, the L1
law common/control/l1_autopilot.cpp, the generator common/control/command_generator.cpp, the chain
common/control/depth_autopilot.cpp), the paper's parameters (the struct defaults the config repeats),
no disturbance, perfect sensor, no rate limit: the undisturbed paper cases. tests/tooling checks it
against `dive-sim run` on Table 3's h* = 10 ft.

  bench/numpy_loop.py [--depth-ft 10] [--duration-s 300] [--dt-s 0.001] [--au 1.6] [--json]
"""
import argparse
import json
import math
import sys
import time

import numpy as np

RAD_PER_DEG = math.pi / 180.0
DEG_PER_RAD = 180.0 / math.pi

# PlantParams / HydroCoefficients defaults (Lee & Singh 2014, Appendix 1), model units (ft, slug, s).
PLANT = dict(length_ft=286.0, speed_ftps=8.43, mass_slug=1.52e5, rho_slugpft3=2.0, gravity_ftps2=32.2,
             zg_minus_zb_ft=-1.5, iy_nd=5.6867e-4, plane_limit_deg=30.0)
COEFF = dict(z_w=-0.0110, z_wdot=-0.0075, z_qdot=-0.0045, z_q=-0.0002, z_bow=-0.0025, z_stern=-0.0050,
             m_w=0.0030, m_wdot=-0.0002, m_qdot=-0.0025, m_q=-0.0004, m_bow=0.0005, m_stern=-0.0025)
# L1Params / CommandGeneratorParams (config/autopilot.yaml).
LAW = dict(omega=0.1, zeta=1.0, gamma=1000.0, lyapunov_q=500.0, kf=5.0, omega_initial=1e-4,
           omega_bounds=(1e-4, 20.0), mu_bounds=(-20.0, 20.0), sigma_bounds=(-20.0, 20.0), epsilon=1e-4)


class Plant:
    """Eqs (1)-(2) and h' = w cos(theta) - U sin(theta); state (w, theta, Q, h)."""

    def __init__(self):
        p, c = PLANT, COEFF
        L, U = p["length_ft"], p["speed_ftps"]
        m_nd = 2.0 * p["mass_slug"] / (p["rho_slugpft3"] * L ** 3)
        m3 = m_nd - c["z_wdot"]
        i2 = p["iy_nd"] - c["m_qdot"]
        mass = np.array([[1.0, -c["z_qdot"] * L / m3], [-c["m_wdot"] / (L * i2), 1.0]])
        self.mass_inverse = np.linalg.inv(mass)
        self.free = np.array([[c["z_w"] * U / (L * m3), 0.0, (c["z_q"] + m_nd) * U / m3],
                              [c["m_w"] * U / (L * L * i2),
                               2.0 * p["mass_slug"] * p["gravity_ftps2"] * p["zg_minus_zb_ft"]
                               / (p["rho_slugpft3"] * L ** 5 * i2),
                               c["m_q"] * U / (L * i2)]])
        self.rhs_input = np.array([[c["z_bow"] * U * U / (L * m3), c["z_stern"] * U * U / (L * m3)],
                                   [c["m_bow"] * U * U / (L * L * i2), c["m_stern"] * U * U / (L * L * i2)]])
        self.input_matrix_rad = self.mass_inverse @ self.rhs_input
        self.speed = U

    def derivative(self, s, planes):
        w, theta, q, _ = s
        accel = self.mass_inverse @ (self.free @ s[:3] + self.rhs_input @ planes)
        return np.array([accel[0], q, accel[1], w * math.cos(theta) - self.speed * math.sin(theta)])

    def step_rk4(self, s, planes, dt):
        k1 = self.derivative(s, planes)
        k2 = self.derivative(s + 0.5 * dt * k1, planes)
        k3 = self.derivative(s + 0.5 * dt * k2, planes)
        k4 = self.derivative(s + dt * k3, planes)
        return s + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def solve_lyapunov(a, q):
    """P A + A^T P = -Q via the Kronecker form (as control/lyapunov.cpp)."""
    n = a.shape[0]
    eye = np.eye(n)
    lhs = np.kron(eye, a.T) + np.kron(a.T, eye)
    return np.linalg.solve(lhs, -q.reshape(-1, order="F")).reshape(n, n, order="F")


def project(p, f, lower, upper, eps):
    p = min(max(p, lower), upper)
    centre, half = 0.5 * (upper + lower), 0.5 * (upper - lower)
    r = (p - centre) / half
    c = ((1.0 + eps) * r * r - 1.0) / eps
    if c <= 0.0 or (p - centre) * f <= 0.0:
        return f
    return f * (1.0 - c)


class L1Law:
    """Eqs (16)-(32); law state z = (x_hat[4], omega[2], mu[2], sigma[2], uc[2]) in one vector."""

    def __init__(self, nominal_input_deg, limit_deg):
        w, zeta = LAW["omega"], LAW["zeta"]
        am = np.zeros((4, 4))
        am[0:2, 2:4] = np.eye(2)
        am[2, 0] = am[3, 1] = -w * w
        am[2, 2] = am[3, 3] = -2.0 * zeta * w
        bm = np.zeros((4, 2))
        bm[2:4, :] = nominal_input_deg
        p = solve_lyapunov(am, LAW["lyapunov_q"] * np.eye(4))
        c0 = np.zeros((2, 4))
        c0[0:2, 0:2] = np.eye(2)
        self.am, self.bm, self.bmt_p = am, bm, bm.T @ p
        self.kg = -np.linalg.inv(c0 @ np.linalg.inv(am) @ bm)
        self.limit = limit_deg
        self.lower = np.array([LAW["omega_bounds"][0]] * 2 + [LAW["mu_bounds"][0]] * 2 + [LAW["sigma_bounds"][0]] * 2)
        self.upper = np.array([LAW["omega_bounds"][1]] * 2 + [LAW["mu_bounds"][1]] * 2 + [LAW["sigma_bounds"][1]] * 2)
        self.z = np.zeros(12)

    def reset(self, x):
        self.z = np.zeros(12)
        self.z[0:4] = x
        self.z[4:6] = LAW["omega_initial"]

    def clamp(self, z):
        z = z.copy()
        z[4:10] = np.clip(z[4:10], self.lower, self.upper)
        return z

    def derivative(self, stage, x, x_norm, yr):
        z = self.clamp(stage)
        x_hat, omega, mu, sigma, uc = z[0:4], z[4:6], z[6:8], z[8:10], z[10:12]
        u_pred = np.clip(uc, -self.limit, self.limit)
        estimated = omega * u_pred + mu * x_norm + sigma
        grad = -(self.bmt_p @ (x_hat - x))
        d = np.empty(12)
        d[0:4] = self.am @ x_hat + self.bm @ estimated
        g, eps = LAW["gamma"], LAW["epsilon"]
        for i in range(2):
            d[4 + i] = g * project(omega[i], grad[i] * u_pred[i], *LAW["omega_bounds"], eps)
            d[6 + i] = g * project(mu[i], grad[i] * x_norm, *LAW["mu_bounds"], eps)
            d[8 + i] = g * project(sigma[i], grad[i], *LAW["sigma_bounds"], eps)
        d[10:12] = -LAW["kf"] * (omega * uc + mu * x_norm + sigma - self.kg @ yr)
        return d

    def update(self, x, yr, dt):
        x_norm = float(np.linalg.norm(x))
        z = self.z
        k1 = self.derivative(z, x, x_norm, yr)
        k2 = self.derivative(z + 0.5 * dt * k1, x, x_norm, yr)
        k3 = self.derivative(z + 0.5 * dt * k2, x, x_norm, yr)
        k4 = self.derivative(z + dt * k3, x, x_norm, yr)
        self.z = self.clamp(z + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4))

    def command_deg(self):
        return np.clip(self.z[10:12], -self.limit, self.limit)


class CommandGenerator:
    """Eq (33), companion form, RK4 with the target held."""

    def __init__(self):
        w, zeta = LAW["omega"], LAW["zeta"]
        a1 = a2 = 2 * zeta * w
        b1 = b2 = w * w
        c3, c2, c1, c0 = a1 + a2, b1 + b2 + a1 * a2, a1 * b2 + a2 * b1, b1 * b2
        self.a = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [-c0, -c1, -c2, -c3]], dtype=float)
        self.gain = c0
        self.state = np.zeros(4)

    def step(self, target, dt):
        u = np.array([0.0, 0.0, 0.0, self.gain * target])
        s = self.state
        k1 = self.a @ s + u
        k2 = self.a @ (s + 0.5 * dt * k1) + u
        k3 = self.a @ (s + 0.5 * dt * k2) + u
        k4 = self.a @ (s + dt * k3) + u
        self.state = s + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def controller_state(s, speed):
    w, theta, q, h = s
    return np.array([h, theta * DEG_PER_RAD, w * math.cos(theta) - speed * math.sin(theta), q * DEG_PER_RAD])


def run(depth_ft=10.0, duration_s=300.0, dt_s=0.001, au=1.6, settling_band=0.02, hold_s=20.0, trace_every=0):
    """One manoeuvre from rest at the surface; returns metrics (as sim::MetricsAccumulator), the
    number of steps, the wall and CPU time of the loop and, if trace_every > 0, (t, h, theta deg, bow, stern)
    every trace_every steps."""
    plant = Plant()
    limit_deg = PLANT["plane_limit_deg"]
    b0m = au * plant.input_matrix_rad.copy()
    b0m[0, :] *= RAD_PER_DEG
    law = L1Law(b0m, limit_deg)
    generator = CommandGenerator()
    s = np.zeros(4)
    command_rad = np.zeros(2)
    band = settling_band * abs(depth_ft)
    last_outside = 0.0
    max_bow = max_stern = max_pitch = 0.0
    trace = []
    steps = int(round(duration_s / dt_s))
    last_t = None
    t0, cpu0 = time.perf_counter(), time.process_time()
    for k in range(steps):
        t = k * dt_s
        x = controller_state(s, plant.speed)
        if last_t is None:  # the sample clock's First: initialise at the measurement, planes as applied
            law.reset(x)
            generator.state = np.array([x[0], 0.0, 0.0, 0.0])
        else:
            dt = t - last_t
            law.update(x, np.array([generator.state[0], 0.0]), dt)
            generator.step(depth_ft, dt)
        last_t = t
        command_deg = law.command_deg()
        command_rad = command_deg * RAD_PER_DEG
        pitch_deg = s[1] * DEG_PER_RAD
        if abs(s[3] - depth_ft) > band:
            last_outside = t
        max_bow, max_stern = max(max_bow, abs(command_deg[0])), max(max_stern, abs(command_deg[1]))
        max_pitch = max(max_pitch, abs(pitch_deg))
        if trace_every and k % trace_every == 0:
            trace.append((t, s[3], pitch_deg, command_deg[0], command_deg[1]))
        applied = np.clip(command_rad, -limit_deg * RAD_PER_DEG, limit_deg * RAD_PER_DEG)
        s = plant.step_rk4(s, applied, dt_s)
    wall, cpu = time.perf_counter() - t0, time.process_time() - cpu0
    # The final state after the last step counts too (run_scenario adds it at duration_s).
    command_deg = law.command_deg()
    if abs(s[3] - depth_ft) > band:
        last_outside = duration_s
    max_bow, max_stern = max(max_bow, abs(command_deg[0])), max(max_stern, abs(command_deg[1]))
    max_pitch = max(max_pitch, abs(s[1] * DEG_PER_RAD))
    metrics = dict(settling_time_s=last_outside, max_bow_deg=max_bow, max_stern_deg=max_stern,
                   max_pitch_deg=max_pitch, final_depth_ft=float(s[3]),
                   converged=last_outside <= duration_s - hold_s)
    return dict(metrics=metrics, steps=steps, wall_time_s=wall, ns_per_step=1e9 * wall / steps,
                cpu_ns_per_step=1e9 * cpu / steps, trace=trace)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--depth-ft", type=float, default=10.0)
    ap.add_argument("--duration-s", type=float, default=300.0)
    ap.add_argument("--dt-s", type=float, default=0.001)
    ap.add_argument("--au", type=float, default=1.6)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    r = run(a.depth_ft, a.duration_s, a.dt_s, a.au)
    del r["trace"]
    if a.json:
        print(json.dumps(r))
    else:
        m = r["metrics"]
        print(f"settling {m['settling_time_s']:.4f} s  bow {m['max_bow_deg']:.4f}  stern {m['max_stern_deg']:.4f}"
              f"  pitch {m['max_pitch_deg']:.5f} deg  {r['steps']} steps  {r['ns_per_step']:.0f} ns/step")
    return 0


if __name__ == "__main__":
    sys.exit(main())
