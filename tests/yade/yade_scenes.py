"""Scenes shared by the YADE test scripts of this folder (imported inside YADE)."""
from yade import O, utils
from yade.wrapper import *  # noqa: F401,F403


def periodic_fixed_bed(n, dx, centres, radius, dt, rho, eta, accel, **engine):
    """A fully periodic cube of n^3 lattice nodes (spacing dx) with fixed spheres of `radius`
    [m] at `centres` (in units of dx), a fluid driven along x by `accel` [m/s^2], one fluid step
    per DEM step of `dt`; extra LBMFluidEngine attributes in `engine`. Returns the engine."""
    O.reset()
    O.periodic = True
    O.cell.setBox(n * dx, n * dx, n * dx)
    mat = FrictMat(density=2600)  # noqa: F405
    for c in centres:
        O.bodies.append(utils.sphere(tuple(ci * dx for ci in c), radius, fixed=True, material=mat))
    e = LBMFluidEngine(label="fluid", dx=dx, zBottom=0, zTop=n * dx, top="periodic",  # noqa: F405
                       bottom="periodic", rho=rho, eta=eta, substeps=1, fluidAccel=(accel, 0, 0),
                       **{"interpolated": True, **engine})
    O.engines = [ForceResetter(), e, NewtonIntegrator(damping=0, gravity=(0, 0, 0))]  # noqa: F405
    O.dt = dt
    return e
