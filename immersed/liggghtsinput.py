"""Pieces of LIGGGHTS input shared by the LIGGGHTS avalanche driver (cases/liggghts/avalanche.py)
and the DEM comparisons in bench/: the session set-up, a bed as a data file, and the linear
spring-dashpot contact law (docs/physics.md section 2) as LIGGGHTS writes it.

    SETUP                                   units, atom style, no Newton's third law across ranks
    READ_BED                                periodic x, y and fixed z boundaries, read bed.data
    data_file(bed, meta, rho_s, z_hi, title)  text of a data file: type 1 mobile, type 2 fixed
    groups_and_neighbour(d_mean)            groups mobile / base, neighbour skin 0.2 d_mean
    contact_law(P)                          property/global fixes + pair gran hooke/stiffness

SI units throughout; the data file's atom ids are the bed's ids + 1."""
from __future__ import annotations

__all__ = ["SETUP", "READ_BED", "data_file", "groups_and_neighbour", "contact_law"]

SETUP = """units si
atom_style granular
atom_modify map array sort 0 0.0
communicate single vel yes
newton off
"""

READ_BED = """boundary p p f
read_data bed.data
"""


def data_file(bed, meta: dict, rho_s: float, z_hi: float, title: str) -> str:
    """A LIGGGHTS data file of the bed (common bed format, immersed/bedio.py): box [0, L_x] x
    [0, L_y] x [-d_mean, z_hi] m, each grain `id+1 type diameter density x y z` with type 2
    for the fixed grains, density rho_s [kg/m^3]."""
    lines = [title, "", f"{len(bed)} atoms", "2 atom types", "",
             f"0 {meta['L_x']!r} xlo xhi", f"0 {meta['L_y']!r} ylo yhi",
             f"{-meta['d_mean']!r} {z_hi!r} zlo zhi", "", "Atoms", ""]
    for row in bed.itertuples():
        lines.append(f"{int(row.id) + 1} {2 if row.fixed else 1} {2 * row.r!r} {rho_s!r} {row.x!r} {row.y!r} {row.z!r}")
    return "\n".join(lines) + "\n"


def groups_and_neighbour(d_mean: float) -> str:
    """Groups `mobile` (type 1) and `base` (type 2, the fixed grains), a neighbour skin of
    0.2 d_mean [m] rebuilt every step as needed, no neighbour pairs between fixed grains."""
    return f"""group mobile type 1
group base type 2
neighbor {0.2 * d_mean!r} bin
neigh_modify delay 0 exclude type 2 2
"""


def contact_law(P: dict) -> str:
    """The contact law of run parameters P (kn, kt_over_kn, gamma_n, gamma_t, mu_s): per-contact
    values for both atom types, absolute damping, tangential history, Coulomb friction,
    limitForce on (no attractive normal force, as YADE's ViscEl law)."""
    def pairs(v):
        return 4 * (repr(float(v)) + " ")
    return f"""fix m1 all property/global kn peratomtypepair 2 {pairs(P['kn'])}
fix m2 all property/global kt peratomtypepair 2 {pairs(P['kt_over_kn'] * P['kn'])}
fix m3 all property/global gamman_abs peratomtypepair 2 {pairs(P['gamma_n'])}
fix m4 all property/global gammat_abs peratomtypepair 2 {pairs(P['gamma_t'])}
fix m5 all property/global coefficientFriction peratomtypepair 2 {pairs(P['mu_s'])}
pair_style gran model hooke/stiffness tangential history absolute_damping on limitForce on
pair_coeff * *
"""
