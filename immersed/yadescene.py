"""The YADE scene shared by the YADE scripts (cases/yade/avalanche.py, immersed run;
cases/yade/repose.py, dry tilting test): the periodic cell with its grains, the contact
law and the relaxation of a loaded bed. Needs YADE (imported inside the functions).

Contact law (docs/physics.md, section 2): linear spring-dashpot, Coulomb friction mu_s.
YADE's ViscElMat combines the per-material kn, cn, ks, cs in series, so each material gets
twice the per-contact values of the run profile.
"""


def build_scene(bed, meta, P, height):
    """Reset O: periodic cell L_x x L_y x height (z never wraps for contacts) holding the
    bed's grains (fixed ones fixed) of one ViscElMat material from the profile P."""
    import math
    from yade import O, utils
    from yade.wrapper import ViscElMat

    O.reset()
    O.periodic = True
    O.cell.setBox(meta["L_x"], meta["L_y"], height)
    mat = O.materials.append(ViscElMat(
        density=P["rho_s"], kn=2 * P["kn"], cn=2 * P["gamma_n"], ks=2 * P["kt_over_kn"] * P["kn"],
        cs=2 * P["gamma_t"], frictionAngle=math.atan(P["mu_s"]), label="grains"))
    for row in bed.itertuples():
        O.bodies.append(utils.sphere((row.x, row.y, row.z), row.r, material=mat, fixed=bool(row.fixed)))


def contact_engines():
    """Collider and interaction loop of the linear spring-dashpot law."""
    from yade.wrapper import (Bo1_Sphere_Aabb, Ig2_Sphere_Sphere_ScGeom, InsertionSortCollider, InteractionLoop,
                              Ip2_ViscElMat_ViscElMat_ViscElPhys, Law2_ScGeom_ViscElPhys_Basic)
    return [InsertionSortCollider([Bo1_Sphere_Aabb()], label="collider"),
            InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_ViscElMat_ViscElMat_ViscElPhys()],
                            [Law2_ScGeom_ViscElPhys_Basic()])]


def relax(g_mag, P, tol=0.01, damping=0.4, max_steps=200000, check_every=200):
    """Bring the loaded bed to rest under the run's own contact law before t = 0.

    A bed is prepared with the preparation profile's (softer) contacts and without
    buoyancy; its overlaps therefore hold forces that do not balance the run's contact
    law, and would kick every grain when the run starts (measured on the quick loose bed:
    mean grain speed ~1e-2 m/s in the first 25 ms of a dry tilt). This relaxes the bed,
    untilted, under the vertical gravity g_mag [m/s^2] (the run's effective weight) with
    local damping until the unbalanced-force ratio < tol, then zeroes all velocities and
    resets the clock. Positions move by ~ the overlaps (~ d / kappa). Returns
    (steps, unbalanced ratio)."""
    from yade import O, utils
    from yade.wrapper import ForceResetter, NewtonIntegrator

    engines, dt = O.engines, O.dt
    O.engines = [ForceResetter(), *contact_engines(), NewtonIntegrator(damping=damping, gravity=(0, 0, -g_mag))]
    O.dt = P["dt_dem"]
    steps, ub = 0, float("inf")
    while steps < max_steps:
        O.run(check_every, True)
        steps += check_every
        ub = utils.unbalancedForce()
        if ub < tol:
            break
    for b in O.bodies:
        b.state.vel = (0, 0, 0)
        b.state.angVel = (0, 0, 0)
    O.engines, O.dt = engines, dt
    O.resetTime()
    return steps, ub
