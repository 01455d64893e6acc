#!/usr/bin/env python3
"""Heave and pitch RAOs of the salvage barge (Zhang et al. 2023, Table 1) with Capytaine.

Box 140 m x 56 m at 3.6 m draft (wetted part only, two symmetry planes), head seas
(waves travelling towards +x), infinite depth, rho = 1025 kg/m3, g = 9.81 m/s2. Degrees of
freedom surge, heave and pitch about the CoG at (0, 0, KG - T) with KG = 5 m (not in the paper).
Inertia M = 26,159 t (Table 1 displacement), I55 = 4.3e10 kg m2 (Table 1); hydrostatics from the
geometry (Capytaine); a soft surge spring of 4.9e5 N/m stands in for the four-point mooring
(Table 1's 4.9e5 kN/m would give a surge period of 2 pi sqrt(M/k) = 1.5 s, not physical for a
catenary chain with 746.7 kN pretension). Potential flow only, no viscous damping.

Output: CSV with columns
    period_s,omega_rad_s,heave_amp_m_per_m,heave_phase_rad,pitch_amp_rad_per_m,pitch_phase_rad
in Capytaine's conventions: eta(t) = Re(a e^{-i w t}) at the barge centre, response
Re(RAO a e^{-i w t}); pitch right-handed about +y (positive = +x end DOWN; the paper's Eq. 3
pitch is the negative of this).

Usage:
    python3 -m venv .venv-capy && .venv-capy/bin/pip install capytaine
    .venv-capy/bin/python scripts/capytaine/barge_rao.py --resolution 72 28 4 \
        --out fmus/barge_motion/resources/barge_rao.csv

Pitfall: Capytaine may reorder omega in its result dataset, so omega is read
back from the result, never assumed to be in input order.
"""

import argparse
import sys
import time

import numpy as np
import xarray as xr
import capytaine as cpt

L, B, T = 140.0, 56.0, 3.6  # m (Table 1: 140 x 56 x 8.88 m hull, 3.6 m draft)
KG = 5.0  # m above keel (assumed)
MASS = 26_159e3  # kg (Table 1 displacement; inertial mass: the 3.6 m box displaces 28,930 t = this + the wreck's dead load)
I55 = 4.3e10  # kg m2 (Table 1 pitch inertia)
K_SURGE = 4.9e5  # N/m soft mooring (see the docstring)
RHO, G = 1025.0, 9.81


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--resolution", type=int, nargs=3, default=[72, 28, 4], metavar=("NX", "NY", "NZ"))
    ap.add_argument("--periods", type=float, nargs=3, default=[4.0, 30.0, 40], metavar=("TMIN", "TMAX", "N"))
    ap.add_argument("--out", default="barge_rao.csv")
    args = ap.parse_args()

    nx, ny, nz = args.resolution
    mesh = cpt.mesh_parallelepiped(
        size=(L, B, T), center=(0.0, 0.0, -T / 2), resolution=(nx, ny, nz),
        missing_sides={"top"}, reflection_symmetry=True,
    )
    cog = np.array([0.0, 0.0, KG - T])
    body = cpt.FloatingBody(
        mesh=mesh,
        dofs=cpt.rigid_body_dofs(only=["Surge", "Heave", "Pitch"], rotation_center=cog),
        center_of_mass=cog, mass=MASS, name="barge",
    )
    dofs = list(body.dofs)
    body.inertia_matrix = body.add_dofs_labels_to_matrix(np.diag([MASS, MASS, I55]))
    body.hydrostatic_stiffness = body.compute_hydrostatic_stiffness(rho=RHO, g=G)
    c = body.hydrostatic_stiffness
    print(f"mesh {nx}x{ny}x{nz}: {mesh.nb_faces} panels; displaced volume {body.volume:.1f} m3 "
          f"({body.volume * RHO / 1e3:.0f} t)", file=sys.stderr)
    print(f"C33 = {float(c.sel(influenced_dof='Heave', radiating_dof='Heave')):.4e} N/m, "
          f"C55 = {float(c.sel(influenced_dof='Pitch', radiating_dof='Pitch')):.4e} N m/rad", file=sys.stderr)

    tmin, tmax, n = args.periods
    periods = np.linspace(tmin, tmax, int(n))
    omegas = 2 * np.pi / periods
    test_matrix = xr.Dataset(coords={
        "omega": omegas, "wave_direction": [0.0], "radiating_dof": dofs,
        "water_depth": [np.inf], "rho": [RHO], "g": [G],
    })
    t0 = time.time()
    ds = cpt.BEMSolver().fill_dataset(test_matrix, body)
    print(f"solve: {time.time() - t0:.1f} s", file=sys.stderr)

    k = np.zeros((3, 3))
    k[0, 0] = K_SURGE
    stiff = xr.DataArray(k, dims=["influenced_dof", "radiating_dof"],
                         coords={"influenced_dof": dofs, "radiating_dof": dofs})
    rao = cpt.post_pro.rao(ds, wave_direction=0.0, stiffness=stiff)
    rao = rao.squeeze(drop=True)
    # Read omega back from the result (it may be reordered), then sort by period.
    w = np.asarray(rao.coords["omega"].values, dtype=float)
    order = np.argsort(2 * np.pi / w)
    heave = np.asarray(rao.sel(radiating_dof="Heave").values)[order]
    pitch = np.asarray(rao.sel(radiating_dof="Pitch").values)[order]
    w = w[order]

    # Natural periods from the added mass: w^2 (M + A(w)) = C, solved on the grid.
    for dof, m in (("Heave", MASS), ("Pitch", I55)):
        a = ds["added_mass"].sel(influenced_dof=dof, radiating_dof=dof).values
        bb = ds["radiation_damping"].sel(influenced_dof=dof, radiating_dof=dof).values
        cc = float(c.sel(influenced_dof=dof, radiating_dof=dof))
        ww = ds.coords["omega"].values
        f = ww ** 2 * (m + a) - cc
        idx = np.where(np.diff(np.sign(f[np.argsort(ww)])) != 0)[0]
        if len(idx):
            s = np.argsort(ww)
            i = idx[0]
            w0 = ww[s][i] - f[s][i] * (ww[s][i + 1] - ww[s][i]) / (f[s][i + 1] - f[s][i])
            a0 = np.interp(w0, ww[s], a[s])
            b0 = np.interp(w0, ww[s], bb[s])
            zeta = b0 / (2 * np.sqrt(cc * (m + a0)))
            print(f"{dof}: natural period {2 * np.pi / w0:.2f} s, A/M = {a0 / m:.2f}, zeta = {zeta:.3f}",
                  file=sys.stderr)

    with open(args.out, "w") as fh:
        fh.write("period_s,omega_rad_s,heave_amp_m_per_m,heave_phase_rad,pitch_amp_rad_per_m,pitch_phase_rad\n")
        for wi, h, p in zip(w, heave, pitch):
            fh.write(f"{2 * np.pi / wi:.4f},{wi:.6f},{abs(h):.6f},{np.angle(h):.6f},"
                     f"{abs(p):.8f},{np.angle(p):.6f}\n")
    print(f"wrote {args.out} ({len(w)} periods)", file=sys.stderr)


if __name__ == "__main__":
    main()
