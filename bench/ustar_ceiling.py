#!/usr/bin/env python3
"""How close can the FFT-fast U* family come to F*? A research probe on a small run (dense n x n
matrices: the demo's 651 cells, not the paper's 11,557), not part of the pipeline or the tests.

U = sum_m diag(alpha_m) G_m diag(beta_m) + u v^T (docs/reconstruction.md) is refitted, starting
from the run's ustar.h5, to three objectives, and each U is scored by PSNR on 70 synthetic scenes
(smooth random fields and edges in [0, 1]) imaged through F with the run's noise sigma:
  frobenius+flat  the stage's own fit (ustar.h5 as it is)
  prior-weighted  E|U y - F* y|^2 over y = F x + noise, x from a scene prior (400 training
                  scenes of the same kind, another seed): |(U - F*) F L|^2 + sigma^2 |U - F*|^2
  task            E|U y - x|^2 under that prior: the best U of the family for these scenes,
                  i.e. the family's ceiling
  white-prior     J(U) - J(F*) of Tikhonov's own objective (white scenes): |(U - F*)(F F^T +
                  mu I)^1/2|^2
and, for reference, the unconstrained Wiener decoder of that prior.
Needs Debian's python3-numpy, python3-scipy and python3-h5py.
usage: bench/ustar_ceiling.py RUN_DIR [L-BFGS iterations]
"""
import sys
import time

import h5py
import numpy as np
import scipy.ndimage as ndimage
import scipy.optimize as optimize

run = sys.argv[1]
iterations = int(sys.argv[2]) if len(sys.argv) > 2 else 1500
F = h5py.File(run + "/F.h5", "r")["F"][...].astype(np.float64)
fstar_file = h5py.File(run + "/Fstar.h5", "r")
Fs = fstar_file["Fstar"][...].astype(np.float64)
sigma = fstar_file.attrs["noise_sigma"]
ustar = h5py.File(run + "/ustar.h5", "r")
K = ustar["alpha"].shape[0]
s, r = ustar["decoder"].shape[1:]
n = r * s
iy, ix = np.divmod(np.arange(n), r)
# G_m[i][p] = g_m[k(i, p)], k = ((py - iy) mod s, (px - ix) mod r)
kidx = ((iy[None, :] - iy[:, None]) % s) * r + ((ix[None, :] - ix[:, None]) % r)


def unpack(t):
    a = t[: K * n].reshape(K, n)
    b = t[K * n : 2 * K * n].reshape(K, n)
    u = t[2 * K * n : 2 * K * n + n]
    v = t[2 * K * n + n : 2 * K * n + 2 * n]
    g = t[2 * K * n + 2 * n :].reshape(K, n)
    return a, b, u, v, g


def dense(t):
    a, b, u, v, g = unpack(t)
    U = np.outer(u, v)
    for m in range(K):
        U += a[m][:, None] * g[m][kidx] * b[m][None, :]
    return U


def gradient(t, D):  # chain rule from dJ/dU = D to the parameters
    a, b, u, v, g = unpack(t)
    ga, gb, gg = np.zeros((K, n)), np.zeros((K, n)), np.zeros((K, n))
    for m in range(K):
        DG = D * g[m][kidx]
        ga[m], gb[m] = DG @ b[m], DG.T @ a[m]
        gg[m] = np.bincount(kidx.ravel(), (D * np.outer(a[m], b[m])).ravel(), minlength=n)
    return np.concatenate([ga.ravel(), gb.ravel(), D @ v, D.T @ u, gg.ravel()])


def scenes(seed, count_smooth, count_edges):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count_smooth):
        z = ndimage.gaussian_filter(rng.standard_normal((s, r)), rng.uniform(0.7, 4), mode="wrap")
        out.append(((z - z.min()) / (z.max() - z.min() + 1e-12)).ravel())
    for _ in range(count_edges):
        z = np.zeros((s, r))
        c = rng.integers(3, r - 3)
        z[:, :c], z[:, c:] = rng.uniform(0.2, 1), rng.uniform(0, 0.3)
        out.append(z.ravel())
    return np.array(out).T


X = scenes(5, 60, 10)
Y = F @ X + sigma * np.random.default_rng(6).standard_normal(X.shape)
L = scenes(11, 400, 0) / np.sqrt(400.0)
FL = F @ L


def report(name, U):
    psnr = np.mean(10 * np.log10(1 / np.mean((U @ Y - X) ** 2, axis=0)))
    print(f"| {name} | {psnr:.2f} | {np.linalg.norm(U - Fs) / np.linalg.norm(Fs):.3f} |", flush=True)


def prior_weighted(t):
    E = dense(t) - Fs
    EFL = E @ FL
    value = (EFL**2).sum() + sigma**2 * (E**2).sum()
    return value, gradient(t, 2 * EFL @ FL.T + 2 * sigma**2 * E)


def task(t):
    U = dense(t)
    R = U @ FL - L
    value = (R**2).sum() + sigma**2 * (U**2).sum()
    return value, gradient(t, 2 * R @ FL.T + 2 * sigma**2 * U)


P = F @ F.T + fstar_file.attrs["mu"] * np.eye(n)


def white_prior(t):
    E = dense(t) - Fs
    EP = E @ P
    return (EP * E).sum(), gradient(t, 2 * EP)


t0 = np.concatenate([ustar["alpha"][...].ravel(), ustar["beta"][...].ravel(), ustar["u"][...],
                     ustar["v"][...], ustar["decoder"][...].reshape(K, n).ravel()])
print(f"{run}: {r} x {s} cells, K = {K}, sigma = {sigma:.4g}; PSNR over {X.shape[1]} scenes")
print("| decoder | PSNR (dB) | \\|U - F*\\| / \\|F*\\| |\n|---|---|---|")
report("F* (Tikhonov)", Fs)
report("U*, Frobenius + flat field (ustar.h5)", dense(t0))
for name, objective in [("prior-weighted distance to F*", prior_weighted),
                        ("fitted to the task (the family's ceiling)", task),
                        ("white-prior distance to F*", white_prior)]:
    start = time.time()
    result = optimize.minimize(objective, t0, jac=True, method="L-BFGS-B",
                               options={"maxiter": iterations, "maxcor": 10})
    report(f"U*, {name} ({result.nit} iterations, {time.time() - start:.0f} s)", dense(result.x))
report("Wiener decoder of the prior (unconstrained)",
       L @ FL.T @ np.linalg.inv(FL @ FL.T + sigma**2 * np.eye(n)))
