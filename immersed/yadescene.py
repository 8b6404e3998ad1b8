"""The YADE scene shared by the YADE scripts (cases/yade/avalanche.py, immersed run;
cases/yade/repose.py, dry tilting test): the periodic cell with its grains, the contact
law and the relaxation of a loaded bed. Needs YADE (imported inside the functions).

Contact law (docs/physics.md, section 2): linear spring-dashpot, Coulomb friction mu_s.
YADE's ViscElMat combines the per-material kn, cn, ks, cs in series, so each material gets
twice the per-contact values of the run profile.
"""


WALL_TILES = 3    # the flat base: 3 x 3 thin fixed boxes (a periodic cell refuses bodies > L / 2)


def build_scene(bed, meta, P, height):
    """Reset O: periodic cell L_x x L_y x height (z never wraps for contacts) holding the
    bed's grains (fixed ones fixed) of one ViscElMat material from the profile P.

    With the run-profile key base: wall, the bed's fixed grains (its rough base) are left
    out and the mobile grains stand on a flat frictional floor of the same material (the
    contact law and mu_s of the grains) whose top is at the lowest mobile grain's bottom,
    z_wall = min(z - r): WALL_TILES x WALL_TILES thin fixed boxes appended after the
    spheres. Returns z_wall, or None for the bed's own base."""
    import math
    from yade import O, utils
    from yade.wrapper import ViscElMat

    O.reset()
    O.periodic = True
    O.cell.setBox(meta["L_x"], meta["L_y"], height)
    mat = O.materials.append(ViscElMat(
        density=P["rho_s"], kn=2 * P["kn"], cn=2 * P["gamma_n"], ks=2 * P["kt_over_kn"] * P["kn"],
        cs=2 * P["gamma_t"], frictionAngle=math.atan(P["mu_s"]), label="grains"))
    wall = P.get("base", "grains") == "wall"
    for row in bed.itertuples():
        if not (wall and row.fixed):
            O.bodies.append(utils.sphere((row.x, row.y, row.z), row.r, material=mat, fixed=bool(row.fixed)))
    if not wall:
        return None
    mob = bed[~bed.fixed]
    z_wall = float((mob.z - mob.r).min())
    n, t = WALL_TILES, 0.05 * meta["d_mean"]
    Lx, Ly = meta["L_x"], meta["L_y"]
    for a in range(n):
        for b in range(n):
            O.bodies.append(utils.box(((a + 0.5) * Lx / n, (b + 0.5) * Ly / n, z_wall - t),
                                      (0.4999 * Lx / n, 0.4999 * Ly / n, t), fixed=True, material=mat))
    return z_wall


def sphere_ids():
    """Body ids of the scene's spheres (the grains; not the boxes of a flat base)."""
    from yade import O
    from yade.wrapper import Sphere
    return [b.id for b in O.bodies if isinstance(b.shape, Sphere)]


def contact_engines(base="grains"):
    """Collider and interaction loop of the linear spring-dashpot law (with base wall: also
    the sphere-box contacts of the flat base)."""
    from yade.wrapper import (Bo1_Box_Aabb, Bo1_Sphere_Aabb, Ig2_Box_Sphere_ScGeom, Ig2_Sphere_Sphere_ScGeom,
                              InsertionSortCollider, InteractionLoop, Ip2_ViscElMat_ViscElMat_ViscElPhys,
                              Law2_ScGeom_ViscElPhys_Basic)
    wall = base == "wall"
    return [InsertionSortCollider([Bo1_Sphere_Aabb(), *([Bo1_Box_Aabb()] if wall else [])], label="collider"),
            InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), *([Ig2_Box_Sphere_ScGeom()] if wall else [])],
                            [Ip2_ViscElMat_ViscElMat_ViscElPhys()], [Law2_ScGeom_ViscElPhys_Basic()])]


def functor_names(collider, loop):
    """The class names of a collider's bound functors and of an interaction loop's geometry,
    physics and law functors: a scene's contact set-up, as a checkpoint's load compares it
    with contact_engines'."""
    return tuple([type(f).__name__ for f in d.functors]
                 for d in (collider.boundDispatcher, loop.geomDispatcher, loop.physDispatcher, loop.lawDispatcher))


def relax_stages(kn_from, kn_to, factor=10.0):
    """Normal stiffnesses [N/m] of the pre-relaxation's stages: kn_from x factor, x factor^2,
    ... while below kn_to, then kn_to. One stage (kn_to) when the bed's preparation
    stiffness kn_from is unknown (None) or within a factor `factor` of kn_to."""
    if not kn_from or kn_from * factor >= kn_to:
        return [float(kn_to)]
    stages, k = [], float(kn_from) * factor
    while k < kn_to:
        stages.append(k)
        k *= factor
    return stages + [float(kn_to)]


def set_contact_stiffness(P, kn):
    """Give the material and every existing contact the contact law of P at normal stiffness
    kn [N/m] (tangential kn x kt_over_kn; both dampings scaled by sqrt(kn / P kn), which keeps
    the restitution). Per-contact values; the material holds twice each (in series)."""
    import math
    from yade import O

    s = math.sqrt(kn / P["kn"])
    kn_c, ks_c, cn_c, cs_c = kn, P["kt_over_kn"] * kn, P["gamma_n"] * s, P["gamma_t"] * s
    mat = O.materials[0]
    mat.kn, mat.ks, mat.cn, mat.cs = 2 * kn_c, 2 * ks_c, 2 * cn_c, 2 * cs_c
    for i in O.interactions:
        if i.isReal:
            i.phys.kn, i.phys.ks, i.phys.cn, i.phys.cs = kn_c, ks_c, cn_c, cs_c


def relax(g_mag, P, die, kn_from=None, tol=0.01, damping=0.4, stage_time=0.2, check_every=200):
    """Bring the loaded bed to rest under the run's own contact law before t = 0.

    A bed is prepared with the preparation profile's (softer) contacts and without
    buoyancy; its overlaps therefore hold forces that do not balance the run's contact
    law, and would kick every grain when the run starts (measured on the quick loose bed:
    mean grain speed ~1e-2 m/s in the first 25 ms of a dry tilt). This relaxes the bed,
    untilted, under the vertical gravity g_mag [m/s^2] (the run's effective weight) with
    local damping until the unbalanced-force ratio < tol, then zeroes all velocities and
    resets the clock. Positions move by ~ the overlaps (~ d / kappa).

    A law much stiffer than the preparation's (kn_from [N/m], the bed's preparation kn)
    turns the stored overlaps into forces hundreds of times the weight, which throw the
    grains apart (the paper's kn = 1e6 on a bed prepared at 3e3). The stiffness is then
    raised in stages (relax_stages: x10 each), each relaxed below tol, the last one the
    run's law.
    Each stage may take up to stage_time [s] of simulated time; a stage that does not
    reach tol calls die(one line) and nothing is handed on. Returns (steps, unbalanced
    ratio, stages [N/m])."""
    from yade import O, utils
    from yade.wrapper import ForceResetter, NewtonIntegrator

    stages = relax_stages(kn_from, P["kn"])
    engines, dt = O.engines, O.dt
    O.engines = [ForceResetter(), *contact_engines(P.get("base", "grains")),
                 NewtonIntegrator(damping=damping, gravity=(0, 0, -g_mag))]
    O.dt = P["dt_dem"]
    max_steps = int(round(stage_time / O.dt))
    steps, ub = 0, float("inf")
    for n, kn in enumerate(stages):
        set_contact_stiffness(P, kn)   # the last stage: exactly the material build_scene made from P
        done, ub = 0, float("inf")
        while done < max_steps:
            O.run(check_every, True)
            done += check_every
            ub = utils.unbalancedForce()
            if ub < tol:
                break
        steps += done
        if not ub < tol:
            die(f"pre-relaxation did not reach rest: unbalanced force ratio {ub:.3g} (tol {tol}) after "
                f"{done * O.dt:.3g} s at kn = {kn:.3g} N/m (stage {n + 1} of {len(stages)}, from the bed's "
                f"preparation kn = {kn_from} N/m to the run's {P['kn']:.3g} N/m)")
    for b in O.bodies:
        b.state.vel = (0, 0, 0)
        b.state.angVel = (0, 0, 0)
    O.engines, O.dt = engines, dt
    O.resetTime()
    return steps, ub, stages


def bed_drag_viscosity(nu0, eta, factor=1.0):
    """The viscosity [Pa s] that YADE's LinearDragEngine (F = -6 pi nu r v per sphere) needs
    to put on each grain the mean drag a fluid of viscosity eta puts on a grain moving
    through a bed of packing fraction nu0 while the fluid stays at rest, times `factor`.

    A grain in a random packing moving at v relative to the fluid feels
    F_d = 3 pi eta d F(nu0) U_s with U_s = (1 - nu0) v the superficial velocity of that
    relative motion and F(nu0) the normalised drag of van der Hoef, Beetstra & Kuipers
    (2005; immersed.permeability.F_van_der_hoef, which the project's lattice reproduces
    within 2.5-9 %: records/paper/checks/permeability); so nu = eta (1 - nu0) F(nu0).
    At nu0 = 0.60 that is 15.1 eta: the drag response time rho_s d^2 / (18 nu) of a grain
    is ~1.8 ms at eta = 0.0025 Pa s. Applied to the grains' absolute velocity it is the most
    damping the fluid can give (the pore fluid is taken at rest, whereas in the bed it is
    dragged along with the grains): a bed that avalanches under it is not stopped by the
    fluid's damping alone."""
    from immersed.permeability import F_van_der_hoef
    return factor * eta * (1.0 - nu0) * F_van_der_hoef(nu0)


class NoFluid:
    """The fluid of a dry control run (run-profile key ``fluid: none``, cases/yade/avalanche.py):
    no lattice and no hydrodynamic force, so the grains feel only their contacts and their
    buoyant weight (Newton's gravity scaled by (rho_s - rho_f) / rho_s): the immersed run
    without the fluid's drag and pore pressure. It answers the few questions the driver asks
    of its fluid (sub-steps per DEM step, timers, the run.json numbers) with what a dry run
    has: one DEM step per segment unit, no lattice, no Mach number."""
    substeps = 1
    dtLBM = None
    tau = None
    latticeSize = ()
    maxMach = 0.0
    timeFluid = 0.0
    timeCoupling = 0.0
    threads = 1
    version = "none (dry control)"

    def build(self):
        pass

    def startupLog(self):
        return "fluid: none (dry control: buoyant weight, no pore pressure)"
